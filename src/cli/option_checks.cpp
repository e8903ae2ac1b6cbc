#include "option_checks.h"

#include <charconv>
#include <cmath>
#include <string>

namespace oba::cli {
namespace {

// `text` read as a T, all of it: no space, suffix or "+" left over.
template <typename T>
bool parse_exact(const std::string& text, T& value) {
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && stop == end;
}

}  // namespace

CLI::Validator whole_number(int min, int max, const std::string& why) {
  const std::string bounds = max == INT_MAX
                                 ? "a whole number, " + std::to_string(min) + " or more"
                                 : "a whole number from " + std::to_string(min) + " to " + std::to_string(max);
  const std::string wanted = why.empty() ? bounds : bounds + " (" + why + ")";
  const std::string description =
      min == 0 && max == INT_MAX ? "NONNEGATIVE" : "in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  return CLI::Validator(
      [min, max, wanted](std::string& text) -> std::string {
        long long v = 0;
        if (parse_exact(text, v) && v >= min && v <= max) return {};
        return "expected " + wanted + "; got '" + text + "'";
      },
      description);
}

CLI::Validator non_negative_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double v = 0;
        if (parse_exact(text, v) && std::isfinite(v) && v >= 0) return {};
        return "expected a number, 0 or more; got '" + text + "'";
      },
      "NONNEGATIVE");
}

}  // namespace oba::cli
