#include "oba/io/checkpoint.h"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <span>
#include <sstream>

#include "oba/io/atomic_file.h"

namespace oba {
namespace {

constexpr std::string_view kMagic = "oba-checkpoint 1";
constexpr int kNumbersPerBody = 25;  // x 3, q 4, p 3, l 3, a 3, alpha 3, v 3, omega 3

void put(std::string& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, " %a", v);
  out += buf;
}

void put(std::string& out, const Vec3& v) {
  for (int i = 0; i < 3; ++i) put(out, v[i]);
}

// Reads the text line by line, keeping the line number for errors.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const size_t end = text_.find('\n', pos_);
    const size_t stop = end == std::string_view::npos ? text_.size() : end;
    line = text_.substr(pos_, stop - pos_);
    pos_ = stop + 1;
    ++number_;
    return true;
  }
  Error error(const std::string& what) const { return Error{"checkpoint line " + std::to_string(number_) + ": " + what}; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
  int number_ = 0;
};

// Parses one double (decimal or hex) from `s` at `pos`; false if none.
bool number(const std::string& s, size_t& pos, double& v) {
  const char* begin = s.c_str() + pos;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(begin, &end);
  // Underflow to a subnormal also sets ERANGE, but reads back exactly.
  if (end == begin || (errno == ERANGE && std::isinf(v))) return false;
  pos += static_cast<size_t>(end - begin);
  return true;
}

// "key value" with an integer value.
bool keyed_int(std::string_view line, std::string_view key, int& v) {
  if (line.substr(0, key.size()) != key || line.size() <= key.size() + 1 || line[key.size()] != ' ') return false;
  const std::string rest(line.substr(key.size() + 1));
  char* end = nullptr;
  errno = 0;
  const long n = std::strtol(rest.c_str(), &end, 10);
  if (end == rest.c_str() || *end != '\0' || errno == ERANGE || n < 0 || n > 1'000'000'000) return false;
  v = static_cast<int>(n);
  return true;
}

}  // namespace

Checkpoint capture_checkpoint(const World& world) {
  Checkpoint c;
  c.frame = world.frame;
  c.time = world.time;
  c.bodies.reserve(world.bodies.size());
  for (const Body& b : world.bodies) {
    c.bodies.push_back(CheckpointBody{b.x, b.q, b.p, b.l, b.a, b.alpha, b.kinematic_v, b.kinematic_omega});
  }
  return c;
}

Result<int> restore_checkpoint(const Checkpoint& checkpoint, World& world) {
  if (checkpoint.bodies.size() != world.bodies.size()) {
    return Error{"the checkpoint has " + std::to_string(checkpoint.bodies.size()) + " bodies, the scene " +
                 std::to_string(world.bodies.size())};
  }
  world.frame = checkpoint.frame;
  world.time = checkpoint.time;
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    const CheckpointBody& s = checkpoint.bodies[i];
    Body& b = world.bodies[i];
    b.x = s.x;
    b.q = s.q;
    b.p = s.p;
    b.l = s.l;
    b.a = s.a;
    b.alpha = s.alpha;
    b.kinematic_v = s.kinematic_v;
    b.kinematic_omega = s.kinematic_omega;
  }
  return checkpoint.frame;
}

std::string format_checkpoint(const Checkpoint& c) {
  std::string out;
  out.reserve(64 + c.bodies.size() * kNumbersPerBody * 24);
  out += kMagic;
  out += "\nframes_total " + std::to_string(c.frames_total);
  out += "\ncheckpoint_every " + std::to_string(c.checkpoint_every);
  out += c.contacts ? "\ncontacts 1" : "\ncontacts 0";
  out += "\nframe " + std::to_string(c.frame);
  out += "\ntime";
  put(out, c.time);
  out += "\nbodies " + std::to_string(c.bodies.size()) + "\n";
  for (size_t i = 0; i < c.bodies.size(); ++i) {
    const CheckpointBody& b = c.bodies[i];
    out += std::to_string(i);
    put(out, b.x);
    put(out, b.q.w());
    put(out, b.q.x());
    put(out, b.q.y());
    put(out, b.q.z());
    put(out, b.p);
    put(out, b.l);
    put(out, b.a);
    put(out, b.alpha);
    put(out, b.kinematic_v);
    put(out, b.kinematic_omega);
    out += '\n';
  }
  out += "scene " + c.scene + "\n";
  return out;
}

Result<Checkpoint> parse_checkpoint(std::string_view text) {
  Lines lines(text);
  std::string_view line;
  Checkpoint c;
  if (!lines.next(line) || line != kMagic) return lines.error("not an oba checkpoint (expected '" + std::string(kMagic) + "')");
  int count = 0;
  if (!lines.next(line) || !keyed_int(line, "frames_total", c.frames_total)) return lines.error("expected 'frames_total N'");
  if (!lines.next(line) || !keyed_int(line, "checkpoint_every", c.checkpoint_every))
    return lines.error("expected 'checkpoint_every N'");
  int contacts = 0;
  if (!lines.next(line) || !keyed_int(line, "contacts", contacts) || contacts > 1)
    return lines.error("expected 'contacts 0' or 'contacts 1'");
  c.contacts = contacts == 1;
  if (!lines.next(line) || !keyed_int(line, "frame", c.frame)) return lines.error("expected 'frame N'");
  if (!lines.next(line) || line.substr(0, 5) != "time ") return lines.error("expected 'time T'");
  {
    const std::string s(line.substr(5));
    size_t pos = 0;
    if (!number(s, pos, c.time) || pos != s.size() || !std::isfinite(c.time))
      return lines.error("expected 'time T' with T finite");
  }
  if (!lines.next(line) || !keyed_int(line, "bodies", count) || count > 100000)
    return lines.error("expected 'bodies N' with N at most 100000");
  c.bodies.resize(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    if (!lines.next(line)) return lines.error("the file ends after " + std::to_string(i) + " of " + std::to_string(count) + " bodies");
    const std::string s(line);
    size_t pos = 0;
    double index = 0;
    if (!number(s, pos, index) || index != i) return lines.error("expected body " + std::to_string(i));
    std::array<double, kNumbersPerBody> v{};
    for (double& x : v) {
      if (!number(s, pos, x) || !std::isfinite(x)) return lines.error("expected " + std::to_string(kNumbersPerBody) + " finite numbers after the body's index");
    }
    if (pos != s.size()) return lines.error("more than " + std::to_string(kNumbersPerBody) + " numbers for a body");
    CheckpointBody& b = c.bodies[static_cast<size_t>(i)];
    b.x = Vec3(v[0], v[1], v[2]);
    b.q = Quat(v[3], v[4], v[5], v[6]);
    b.p = Vec3(v[7], v[8], v[9]);
    b.l = Vec3(v[10], v[11], v[12]);
    b.a = Vec3(v[13], v[14], v[15]);
    b.alpha = Vec3(v[16], v[17], v[18]);
    b.kinematic_v = Vec3(v[19], v[20], v[21]);
    b.kinematic_omega = Vec3(v[22], v[23], v[24]);
  }
  if (!lines.next(line) || line.substr(0, 6) != "scene ") return lines.error("expected 'scene PATH'");
  c.scene = std::string(line.substr(6));
  return c;
}

Result<size_t> write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint) {
  const std::string text = format_checkpoint(checkpoint);
  return write_file_atomically(path, std::as_bytes(std::span<const char>(text.data(), text.size())));
}

Result<Checkpoint> read_checkpoint(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Error{path.string() + ": cannot open"};
  std::ostringstream s;
  s << f.rdbuf();
  if (f.bad()) return Error{path.string() + ": cannot read"};
  Result<Checkpoint> c = parse_checkpoint(s.str());
  if (!c.ok()) return Error{path.string() + ": " + c.error()};
  return c;
}

}  // namespace oba
