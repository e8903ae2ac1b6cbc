// The loader never crashes or hangs, whatever it is given: mutations of the
// bundled scenes (byte flips, truncation, deleted and duplicated keys, values
// of the wrong type, huge and tiny numbers) must each load or fail with
// messages in the documented form. The mutations are seeded, so a failure
// repeats; the input being loaded is written to a file first, so that a
// crash leaves it behind to keep as a regression case in tests/scene/data/.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "scene_test_util.h"

namespace oba {
namespace {

using nlohmann::json;

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every value of a JSON document, by pointer.
void collect(const json& value, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  out.push_back(at);
  if (value.is_object()) {
    for (const auto& [key, member] : value.items()) collect(member, at / key, out);
  } else if (value.is_array()) {
    for (size_t i = 0; i < value.size(); ++i) collect(value[i], at / i, out);
  }
}

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::string mutate(const std::string& text) {
    const int kind = pick(8);
    if (kind < 2) return flip_bytes(text);
    if (kind == 2) return text.substr(0, pick(text.size() + 1));
    if (kind == 3) return duplicate_line(text);
    json doc = json::parse(text, nullptr, false);
    if (doc.is_discarded()) return flip_bytes(text);
    const int edits = 1 + pick(3);
    for (int i = 0; i < edits; ++i) edit(doc);
    std::string out = doc.dump(pick(2) == 0 ? -1 : 2);
    // Literals JSON cannot hold as numbers, spliced in as text.
    if (pick(4) == 0) out = splice_number(out);
    return out;
  }

 private:
  size_t pick(size_t n) { return n == 0 ? 0 : std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }

  std::string flip_bytes(std::string text) {
    static const char kBytes[] = "{}[]\":,.-+eE0123456789 \n\\tfnu\xff\x00";
    const int flips = 1 + static_cast<int>(pick(8));
    for (int i = 0; i < flips && !text.empty(); ++i) {
      const size_t at = pick(text.size());
      text[at] = pick(3) == 0 ? static_cast<char>(pick(256)) : kBytes[pick(sizeof(kBytes) - 1)];
    }
    return text;
  }

  // A textual duplicate: the JSON DOM cannot hold a repeated key.
  std::string duplicate_line(const std::string& text) {
    const size_t at = text.find('\n', pick(text.size()));
    if (at == std::string::npos) return text;
    const size_t end = text.find('\n', at + 1);
    return text.substr(0, end) + text.substr(at, end - at) + text.substr(end == std::string::npos ? text.size() : end);
  }

  std::string splice_number(const std::string& text) {
    static const char* kLiterals[] = {"1e400", "-1e400", "1e-400", "123456789012345678901234567890", "-0"};
    const size_t at = text.find_first_of("0123456789", pick(text.size()));
    if (at == std::string::npos) return text;
    return text.substr(0, at) + kLiterals[pick(std::size(kLiterals))] + text.substr(at + 1);
  }

  json random_value() {
    static const json kValues[] = {
        nullptr, true, "", "box", "compound", "animated", "static", "wood", "cube0", json::array(),
        json::object(), 0, -1, 1, 2147483648.0, -2147483649.0, 1e308, -1e308, 5e-324, 1e-300, 1e6, 1e7,
        0.5, 3, 1000000, json::array({0, 0, 0}), json::array({0, 0, 0, 0}), json::array({1, 2, 3}),
        json::array({1e308, 1e308, 1e308}), json::parse(R"({"axis": [0, 0, 1], "degrees": 1e308})"),
        json::parse(R"({"count": [100, 100, 100], "spacing": [0, 0, 0]})"),
        json::parse(R"({"type": "obj", "file": "/dev/zero"})"),
        json::parse(R"({"type": "obj", "file": "."})"),
        json::parse(R"({"type": "hull", "points": [[0,0,0],[1e-300,0,0],[0,1e-300,0],[0,0,1e-300]]})"),
        json::parse(R"({"type": "compound", "parts": [{"type": "sphere", "radius": 1}, {"type": "box", "half_extents": [1,1,1]}]})")};
    return kValues[pick(std::size(kValues))];
  }

  void edit(json& doc) {
    std::vector<json::json_pointer> pointers;
    collect(doc, json::json_pointer(), pointers);
    const json::json_pointer at = pointers[pick(pointers.size())];
    json& target = doc[at];
    switch (pick(5)) {
      case 0:  // delete the value from its parent
        if (!at.empty()) {
          json& parent = doc[at.parent_pointer()];
          if (parent.is_object()) {
            parent.erase(at.back());
          } else if (parent.is_array() && !parent.empty()) {
            parent.erase(parent.begin() + static_cast<std::ptrdiff_t>(pick(parent.size())));
          }
        }
        break;
      case 1:  // a value of another type, or a huge, tiny or boundary number
        target = random_value();
        break;
      case 2:  // duplicate an array element (duplicate names, more bodies)
        if (target.is_array() && !target.empty()) target.push_back(target[pick(target.size())]);
        break;
      case 3:  // an unknown or misplaced key
        if (target.is_object()) target[pick(2) == 0 ? "colour" : "radius"] = random_value();
        break;
      default:  // copy another value here
        target = doc[pointers[pick(pointers.size())]];
        break;
    }
  }

  std::mt19937_64 rng_;
};

// What the loader returned is in the documented form.
void expect_well_formed(const Result<World>& w, const std::string& input) {
  if (w.ok()) return;
  ASSERT_FALSE(w.error().empty()) << input;
  std::istringstream lines(w.error());
  for (std::string line; std::getline(lines, line);) {
    ASSERT_EQ(line.rfind("fuzz.json:", 0), 0u) << line << "\nfor input:\n" << input;
  }
}

std::vector<std::string> seeds() {
  std::vector<std::string> out = {read_text(OBA_SOURCE_DIR "/scenes/stack.json")};
  json s = test::minimal_scene();
  s["paths"] = json::parse(R"([{"name": "p", "interpolation": "catmull-rom", "keyframes": [
      {"time": 0, "position": [0, 0, 9]}, {"time": 1, "position": [1, 0, 9], "orientation": [1, 0, 0, 1]}]}])");
  s["shapes"].push_back(json::parse(R"({"name": "jack", "type": "compound", "parts": [
      {"type": "box", "half_extents": [1, 0.1, 0.1]}, {"type": "box", "half_extents": [0.1, 1, 0.1]},
      {"type": "box", "half_extents": [0.1, 0.1, 1]}]})"));
  s["shapes"].push_back(json::parse(R"({"name": "mesh", "type": "obj", "file": "two_cubes.obj"})"));
  s["bodies"].push_back(json::parse(R"({"name": "arm", "kind": "animated", "shape": "jack", "material": "wood",
      "path": "p"})"));
  s["bodies"].push_back(json::parse(R"({"name": "m", "shape": "mesh", "material": "wood", "position": [9, 0, 0],
      "array": {"count": [2, 1, 1], "spacing": [5, 0, 0], "jitter": {"position": 0.1, "degrees": 5}}})"));
  s["joints"] = json::parse(R"([{"bodies": ["a", "b"], "point": [0, 0, 2]}, {"bodies": ["a"], "point": [0, 0, 1]}])");
  s["events"] = json::parse(R"([{"type": "blast", "frame": 1, "center": [0, 0, 0], "radius": 2, "impulse": 1}])");
  s["solver"] = json::parse(R"({"objective": "mass", "hybrid": {"c_max": 1, "v_min": 1}})");
  out.push_back(s.dump(2));
  return out;
}

TEST(SceneFuzz, MutatedScenesNeverCrashTheLoader) {
  const std::vector<std::string> inputs = seeds();
  for (const std::string& input : inputs) ASSERT_TRUE(load_scene_text(input, test::kDataDir, "fuzz.json").ok());
  const std::filesystem::path last = std::filesystem::temp_directory_path() / "oba_scene_fuzz_last.json";
  Mutator mutator(20010812);  // fixed: the same inputs on every run
  const auto start = std::chrono::steady_clock::now();
  int loaded = 0, rejected = 0;
  // A fixed count keeps the run repeatable; the time limit keeps slow
  // (sanitizer) builds within a few seconds.
  for (int i = 0; i < 3000 && std::chrono::steady_clock::now() - start < std::chrono::seconds(4); ++i) {
    std::string input = inputs[static_cast<size_t>(i) % inputs.size()];
    const int rounds = 1 + i % 3;
    for (int r = 0; r < rounds; ++r) input = mutator.mutate(input);
    std::ofstream(last, std::ios::binary) << input;
    const auto t0 = std::chrono::steady_clock::now();
    const Result<World> w = load_scene_text(input, test::kDataDir, "fuzz.json");
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2)) << "slow input kept in " << last;
    expect_well_formed(w, input);
    (w.ok() ? loaded : rejected) += 1;
  }
  std::printf("%d mutated scenes loaded, %d rejected\n", loaded, rejected);
  // Both outcomes occur, or the mutations test nothing.
  EXPECT_GT(loaded, 0);
  EXPECT_GT(rejected, 0);
  std::filesystem::remove(last);
}

TEST(SceneFuzz, KeptCrashersStillLoadOrFail) {
  // Inputs that once crashed or hung the loader (found by the fuzzers).
  int kept = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::kDataDir)) {
    if (entry.path().filename().string().rfind("crash-", 0) != 0) continue;
    ++kept;
    const std::string input = read_text(entry.path());
    const auto t0 = std::chrono::steady_clock::now();
    const Result<World> w = load_scene_text(input, test::kDataDir, "fuzz.json");
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2)) << entry.path();
    expect_well_formed(w, input);
  }
  EXPECT_GT(kept, 0);
}

}  // namespace
}  // namespace oba
