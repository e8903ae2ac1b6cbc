#include "oba/scene/json_document.h"

#include <string>
#include <vector>

namespace oba::scene {
namespace {

// The message of a nlohmann exception without its "[json.exception.…] " tag
// and the "parse error at line L, column C: " prefix, which we rebuild from
// the position ourselves so that every error reads the same way.
std::string bare_message(const std::string& what) {
  std::string m = what;
  if (m.rfind("[json.exception.", 0) == 0) {
    const size_t close = m.find("] ");
    if (close != std::string::npos) m.erase(0, close + 2);
  }
  if (m.rfind("parse error", 0) == 0) {
    const size_t colon = m.find(": ");
    if (colon != std::string::npos) m.erase(0, colon + 2);
  }
  return m;
}

// Builds the DOM as nlohmann's own DOM parser does, keeping beside it the
// pointer of the value being filled so that a repeated key can be named.
class SceneSax : public nlohmann::json_sax<Json> {
 public:
  SceneSax(std::string_view text, Diagnostics& diagnostics) : text_(text), diagnostics_(diagnostics) {}

  bool null() override { return add(Json(nullptr)) != nullptr; }
  bool boolean(bool v) override { return add(Json(v)) != nullptr; }
  bool number_integer(number_integer_t v) override { return add(Json(v)) != nullptr; }
  bool number_unsigned(number_unsigned_t v) override { return add(Json(v)) != nullptr; }
  bool number_float(number_float_t v, const string_t&) override { return add(Json(v)) != nullptr; }
  bool string(string_t& v) override { return add(Json(std::move(v))) != nullptr; }
  bool binary(binary_t& v) override { return add(Json::binary(std::move(v))) != nullptr; }

  bool start_object(std::size_t) override { return open(Json::object()); }
  bool start_array(std::size_t) override { return open(Json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    Json& object = *stack_.back().value;
    if (object.contains(k)) {
      diagnostics_.error(child_pointer(pointer(), k),
                         "duplicate key '" + k + "' (JSON keeps only one of them; remove the other)");
      object.erase(k);
    }
    stack_.back().key = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& e) override {
    // A syntax error is placed at the character that broke it; a number that
    // overflows (out_of_range 406) at its first digit, which is more useful
    // than its last.
    const bool overflow = e.id == 406 && token.size() <= position;
    report_at(overflow ? position - token.size() + 1 : position, bare_message(e.what()));
    return false;
  }

  Json take() { return std::move(root_); }

 private:
  struct Open {
    Json* value;
    std::string key;  // objects: the key whose value comes next
  };

  // The pointer of the innermost open value.
  std::string pointer() const {
    std::string p;
    for (size_t i = 0; i + 1 < stack_.size(); ++i) {
      const Open& o = stack_[i];
      p = o.value->is_array() ? child_pointer(p, o.value->size() - 1) : child_pointer(p, o.key);
    }
    return p;
  }

  Json* add(Json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Open& top = stack_.back();
    if (top.value->is_array()) {
      top.value->push_back(std::move(v));
      return &top.value->back();
    }
    Json& slot = (*top.value)[top.key];
    slot = std::move(v);
    return &slot;
  }

  bool open(Json v) {
    if (stack_.size() >= static_cast<size_t>(kMaxJsonDepth)) {
      const Open& top = stack_.back();
      diagnostics_.error(top.value->is_array() ? child_pointer(pointer(), top.value->size())
                                               : child_pointer(pointer(), top.key),
                         "values nested deeper than " + std::to_string(kMaxJsonDepth) +
                             " levels (no scene needs that many)");
      return false;
    }
    stack_.push_back(Open{add(std::move(v)), {}});
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  // `position` counts the characters read, the offending one included.
  void report_at(std::size_t position, const std::string& message) {
    const size_t index = std::min(position == 0 ? 0 : position - 1, text_.size());
    size_t line = 1, line_start = 0;
    for (size_t i = 0; i < index; ++i) {
      if (text_[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    }
    diagnostics_.error_at(line, index - line_start + 1, message);
  }

  std::string_view text_;
  Diagnostics& diagnostics_;
  Json root_;
  std::vector<Open> stack_;
};

}  // namespace

std::optional<Json> parse_json(std::string_view text, Diagnostics& diagnostics) {
  SceneSax sax(text, diagnostics);
  const bool ok = Json::sax_parse(text.begin(), text.end(), &sax);
  if (!ok) return std::nullopt;
  return sax.take();
}

}  // namespace oba::scene
