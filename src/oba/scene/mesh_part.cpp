#include "oba/scene/mesh_part.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <system_error>
#include <tuple>
#include <unordered_map>

namespace oba::scene {
namespace {

// Merges points closer than twice the hull's duplicate tolerance (which is
// 1e-9 of the cloud's size, as ConvexPolyhedron::from_points measures it),
// keeping the first of each cluster: exporters repeat a corner once per face
// for split normals, and STL writes every corner of every triangle. Returns,
// for each point, the index of the kept point it was merged into. A grid of
// cells as wide as the tolerance finds the neighbours in constant time: kept
// points are farther apart than a cell, so each cell holds a bounded few,
// whatever the cloud looks like.
std::vector<int> merge_close_points(const std::vector<Vec3>& points, std::vector<Vec3>& kept) {
  kept.clear();
  std::vector<int> merged_into(points.size(), 0);
  if (points.empty()) return merged_into;
  Vec3 lo = points[0], hi = points[0];
  for (const Vec3& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double eps = 2e-9 * (hi - lo).norm();
  if (!(eps > 0.0)) {  // every point is the same
    kept.push_back(points[0]);
    return merged_into;
  }
  struct CellHash {
    size_t operator()(const std::array<long long, 3>& c) const {
      size_t h = 0;
      for (long long v : c) h = h * 1000003u ^ std::hash<long long>()(v);
      return h;
    }
  };
  std::unordered_map<std::array<long long, 3>, std::vector<int>, CellHash> grid;
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    // Coordinates are within ±1e6 and eps is 2e-9 of the extent: cell
    // indices stay below 1e16, inside a long long.
    const std::array<long long, 3> cell = {static_cast<long long>(std::floor((p.x() - lo.x()) / eps)),
                                           static_cast<long long>(std::floor((p.y() - lo.y()) / eps)),
                                           static_cast<long long>(std::floor((p.z() - lo.z()) / eps))};
    int found = -1;
    for (long long dx = -1; dx <= 1 && found < 0; ++dx) {
      for (long long dy = -1; dy <= 1 && found < 0; ++dy) {
        for (long long dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = grid.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == grid.end()) continue;
          for (int k : it->second) {
            if (found < 0 && (kept[static_cast<size_t>(k)] - p).norm() <= eps) found = k;
          }
        }
      }
    }
    if (found < 0) {
      found = static_cast<int>(kept.size());
      grid[cell].push_back(found);
      kept.push_back(p);
    }
    merged_into[i] = found;
  }
  return merged_into;
}

// The volume the faces enclose (`corners` index `points`), or none when they
// do not close a surface: then every directed edge a→b is matched by as many
// b→a, and the divergence theorem gives the volume as a sum of signed
// tetrahedra over a fan of each face. Its sign says only which way the faces
// wind, so the size is returned.
std::optional<double> enclosed_volume(const std::vector<Vec3>& points, const std::vector<int>& corners,
                                      const std::vector<int>& sizes) {
  std::vector<std::tuple<int, int, int>> edges;  // (low, high, +1 when written low→high)
  edges.reserve(corners.size());
  double six_volume = 0.0;
  const Vec3& origin = points[0];  // near the part, for fewer cancelling digits
  size_t start = 0;
  for (int size : sizes) {
    const int* face = corners.data() + start;
    start += static_cast<size_t>(size);
    for (int i = 0; i < size; ++i) {
      const int a = face[i], b = face[(i + 1) % size];
      if (a != b) edges.emplace_back(std::min(a, b), std::max(a, b), a < b ? 1 : -1);
    }
    const Vec3 p0 = points[static_cast<size_t>(face[0])] - origin;
    for (int i = 1; i + 1 < size; ++i) {
      const Vec3 p1 = points[static_cast<size_t>(face[i])] - origin;
      const Vec3 p2 = points[static_cast<size_t>(face[i + 1])] - origin;
      six_volume += p0.dot(p1.cross(p2));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    int balance = 0;
    size_t j = i;
    for (; j < edges.size() && std::get<0>(edges[j]) == std::get<0>(edges[i]) &&
           std::get<1>(edges[j]) == std::get<1>(edges[i]);
         ++j) {
      balance += std::get<2>(edges[j]);
    }
    if (balance != 0) return std::nullopt;
    i = j;
  }
  const double volume = std::abs(six_volume) / 6.0;
  if (!(volume > 0.0) || !std::isfinite(volume)) return std::nullopt;
  return volume;
}

}  // namespace

void MeshFaces::add(const std::vector<int>& face) {
  corners.insert(corners.end(), face.begin(), face.end());
  sizes.push_back(static_cast<int>(face.size()));
}

MeshPart make_mesh_part(std::string name, int line, const std::vector<Vec3>& vertices, const MeshFaces& faces) {
  // The vertices the faces use, in the file's order, each once.
  std::vector<int> used(faces.corners);
  std::sort(used.begin(), used.end());
  used.erase(std::unique(used.begin(), used.end()), used.end());
  std::vector<Vec3> cloud;
  cloud.reserve(used.size());
  for (int i : used) cloud.push_back(vertices[static_cast<size_t>(i)]);

  MeshPart part{std::move(name), line, {}, std::nullopt};
  const std::vector<int> merged_into = merge_close_points(cloud, part.points);
  std::vector<int> corners;
  corners.reserve(faces.corners.size());
  for (int v : faces.corners) {
    const auto position = std::lower_bound(used.begin(), used.end(), v) - used.begin();
    corners.push_back(merged_into[static_cast<size_t>(position)]);
  }
  part.enclosed_volume = enclosed_volume(part.points, corners, faces.sizes);
  return part;
}

MeshPart make_point_cloud_part(std::string name, int line, const std::vector<Vec3>& points) {
  MeshPart part{std::move(name), line, {}, std::nullopt};
  merge_close_points(points, part.points);
  return part;
}

std::string_view trim(std::string_view s) {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

std::string_view next_word(std::string_view& s) {
  s = trim(s);
  size_t end = 0;
  while (end < s.size() && s[end] != ' ' && s[end] != '\t') ++end;
  const std::string_view word = s.substr(0, end);
  s.remove_prefix(end);
  return word;
}

std::optional<std::string> parse_coordinate(std::string_view word, double& out) {
  const std::string written(word);
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), out);
  if (ec != std::errc() || end != word.data() + word.size() || !std::isfinite(out)) {
    return "'" + written + "' is not a finite number";
  }
  if (std::abs(out) > 1e6) return "coordinate " + written + " is beyond ±1e6 m";
  return std::nullopt;
}

Result<std::string> read_mesh_file(const std::filesystem::path& path, const std::string& display_name,
                                   std::string_view format) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) return Error{display_name + ": no such file"};
  if (!std::filesystem::is_regular_file(status)) return Error{display_name + ": not a regular file"};
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return Error{display_name + ": cannot read its size: " + ec.message()};
  if (size > kMaxMeshBytes) {
    return Error{display_name + ": " + std::to_string(size) + " bytes is more than the " +
                 std::to_string(kMaxMeshBytes >> 20) + " MiB an " + std::string(format) + " file may have"};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{display_name + ": cannot be opened"};
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Error{display_name + ": read error"};
  return bytes;
}

}  // namespace oba::scene
