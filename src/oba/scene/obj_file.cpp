#include "oba/scene/obj_file.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <system_error>
#include <unordered_map>

namespace oba::scene {
namespace {

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

// Splits off the next whitespace-separated word of `s`.
std::string_view next_word(std::string_view& s) {
  s = trim(s);
  size_t end = 0;
  while (end < s.size() && s[end] != ' ' && s[end] != '\t') ++end;
  const std::string_view word = s.substr(0, end);
  s.remove_prefix(end);
  return word;
}

bool parse_double(std::string_view word, double& out) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), out);
  return ec == std::errc() && end == word.data() + word.size() && std::isfinite(out);
}

bool parse_long(std::string_view word, long long& out) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), out);
  return ec == std::errc() && end == word.data() + word.size();
}

// Merges points closer than twice the hull's duplicate tolerance (which is
// 1e-9 of the cloud's size, as ConvexPolyhedron::from_points measures it),
// keeping the first of each cluster. A grid of cells as wide as the tolerance
// finds the neighbours in constant time: kept points are farther apart than a
// cell, so each cell holds a bounded few, whatever the cloud looks like.
std::vector<Vec3> merge_close_points(const std::vector<Vec3>& points) {
  if (points.empty()) return points;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double eps = 2e-9 * (hi - lo).norm();
  if (!(eps > 0.0)) return {points[0]};  // every point is the same
  struct CellHash {
    size_t operator()(const std::array<long long, 3>& c) const {
      size_t h = 0;
      for (long long v : c) h = h * 1000003u ^ std::hash<long long>()(v);
      return h;
    }
  };
  std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> grid;
  std::vector<Vec3> kept;
  for (const Vec3& p : points) {
    // Coordinates are within ±1e6 and eps is 2e-9 of the extent: cell
    // indices stay below 1e16, inside a long long.
    const std::array<long long, 3> cell = {static_cast<long long>(std::floor((p.x() - lo.x()) / eps)),
                                           static_cast<long long>(std::floor((p.y() - lo.y()) / eps)),
                                           static_cast<long long>(std::floor((p.z() - lo.z()) / eps))};
    bool duplicate = false;
    for (long long dx = -1; dx <= 1 && !duplicate; ++dx) {
      for (long long dy = -1; dy <= 1 && !duplicate; ++dy) {
        for (long long dz = -1; dz <= 1 && !duplicate; ++dz) {
          const auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == grid.end()) continue;
          for (int k : it->second) duplicate = duplicate || (kept[static_cast<size_t>(k)] - p).norm() <= eps;
        }
      }
    }
    if (duplicate) continue;
    grid[cell].push_back(static_cast<int>(kept.size()));
    kept.push_back(p);
  }
  return kept;
}

struct Group {
  ObjPart part;
  std::vector<int> face_vertices;  // indices into the file's vertices
  std::vector<int> own_vertices;   // `v` lines written while current
};

}  // namespace

Result<std::vector<ObjPart>> parse_obj(std::string_view text, const std::string& display_name) {
  std::vector<Vec3> vertices;
  std::vector<Group> groups(1);
  groups[0].part.name = "(unnamed)";
  groups[0].part.line = 1;
  bool any_face = false;
  int line_number = 0;
  const auto fail = [&](const std::string& reason) {
    return Error{display_name + ":" + std::to_string(line_number) + ": " + reason};
  };

  while (!text.empty()) {
    ++line_number;
    const size_t newline = text.find('\n');
    std::string_view line = text.substr(0, newline);
    text.remove_prefix(newline == std::string_view::npos ? text.size() : newline + 1);
    if (const size_t hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    const std::string_view keyword = next_word(line);

    if (keyword == "v") {
      Vec3 p;
      for (int i = 0; i < 3; ++i) {
        const std::string_view word = next_word(line);
        if (word.empty()) return fail("a vertex needs 3 coordinates, got " + std::to_string(i));
        if (!parse_double(word, p[i])) return fail("'" + std::string(word) + "' is not a finite number");
        if (std::abs(p[i]) > 1e6) return fail("coordinate " + std::string(word) + " is beyond ±1e6 m");
      }
      // An optional fourth (homogeneous weight) or colour values follow; they are not geometry.
      groups.back().own_vertices.push_back(static_cast<int>(vertices.size()));
      vertices.push_back(p);
    } else if (keyword == "f") {
      int corners = 0;
      for (std::string_view word = next_word(line); !word.empty(); word = next_word(line)) {
        long long index = 0;
        const std::string_view position = word.substr(0, word.find('/'));
        if (!parse_long(position, index) || index == 0) {
          return fail("'" + std::string(word) + "' is not a vertex reference (1-based, or negative from the end)");
        }
        const long long count = static_cast<long long>(vertices.size());
        const long long resolved = index > 0 ? index - 1 : count + index;
        if (resolved < 0 || resolved >= count) {
          return fail("face refers to vertex " + std::to_string(index) + " but " + std::to_string(count) +
                      " vertices are defined so far");
        }
        groups.back().face_vertices.push_back(static_cast<int>(resolved));
        ++corners;
      }
      if (corners < 3) return fail("a face needs at least 3 vertices, got " + std::to_string(corners));
      any_face = true;
    } else if (keyword == "o" || keyword == "g") {
      Group g;
      const std::string_view name = trim(line);
      g.part.name = name.empty() ? "(unnamed)" : std::string(name);
      g.part.line = line_number;
      groups.push_back(std::move(g));
    }
  }

  std::vector<ObjPart> parts;
  for (Group& g : groups) {
    std::vector<int>& indices = any_face ? g.face_vertices : g.own_vertices;
    if (indices.empty()) continue;
    std::sort(indices.begin(), indices.end());
    indices.erase(std::unique(indices.begin(), indices.end()), indices.end());
    std::vector<Vec3> points;
    points.reserve(indices.size());
    for (int i : indices) points.push_back(vertices[static_cast<size_t>(i)]);
    g.part.points = merge_close_points(points);
    parts.push_back(std::move(g.part));
  }
  if (parts.empty()) return Error{display_name + ": no vertices: an OBJ file needs at least one part"};
  return parts;
}

Result<std::vector<ObjPart>> read_obj_file(const std::filesystem::path& path, const std::string& display_name) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return Error{display_name + ": no such file"};
  if (!std::filesystem::is_regular_file(status)) return Error{display_name + ": not a regular file"};
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return Error{display_name + ": cannot read its size: " + ec.message()};
  if (size > kMaxObjBytes) {
    return Error{display_name + ": " + std::to_string(size) + " bytes is more than the " +
                 std::to_string(kMaxObjBytes >> 20) + " MiB an OBJ file may have"};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{display_name + ": cannot be opened"};
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Error{display_name + ": read error"};
  return parse_obj(text, display_name);
}

}  // namespace oba::scene
