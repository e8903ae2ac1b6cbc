#include "oba/scene/obj_file.h"

#include <charconv>
#include <system_error>

namespace oba::scene {
namespace {

bool parse_long(std::string_view word, long long& out) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), out);
  return ec == std::errc() && end == word.data() + word.size();
}

struct Group {
  std::string name;
  int line = 0;
  MeshFaces faces;                 // indices into the file's vertices
  std::vector<int> own_vertices;   // `v` lines written while current
};

}  // namespace

Result<std::vector<MeshPart>> parse_obj(std::string_view text, const std::string& display_name) {
  std::vector<Vec3> vertices;
  std::vector<Group> groups(1);
  groups[0].name = "(unnamed)";
  groups[0].line = 1;
  std::vector<int> face;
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
        if (const std::optional<std::string> bad = parse_coordinate(word, p[i])) return fail(*bad);
      }
      // An optional fourth (homogeneous weight) or colour values follow; they are not geometry.
      groups.back().own_vertices.push_back(static_cast<int>(vertices.size()));
      vertices.push_back(p);
    } else if (keyword == "f") {
      face.clear();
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
        face.push_back(static_cast<int>(resolved));
      }
      if (face.size() < 3) return fail("a face needs at least 3 vertices, got " + std::to_string(face.size()));
      groups.back().faces.add(face);
      any_face = true;
    } else if (keyword == "o" || keyword == "g") {
      Group g;
      const std::string_view name = trim(line);
      g.name = name.empty() ? "(unnamed)" : std::string(name);
      g.line = line_number;
      groups.push_back(std::move(g));
    }
  }

  std::vector<MeshPart> parts;
  for (Group& g : groups) {
    if (any_face && !g.faces.empty()) {
      parts.push_back(make_mesh_part(std::move(g.name), g.line, vertices, g.faces));
    } else if (!any_face && !g.own_vertices.empty()) {
      std::vector<Vec3> points;
      points.reserve(g.own_vertices.size());
      for (int i : g.own_vertices) points.push_back(vertices[static_cast<size_t>(i)]);
      parts.push_back(make_point_cloud_part(std::move(g.name), g.line, points));
    }
  }
  if (parts.empty()) return Error{display_name + ": no vertices: an OBJ file needs at least one part"};
  return parts;
}

Result<std::vector<MeshPart>> read_obj_file(const std::filesystem::path& path, const std::string& display_name) {
  Result<std::string> text = read_mesh_file(path, display_name, "OBJ");
  if (!text) return Error{text.error()};
  return parse_obj(text.value(), display_name);
}

}  // namespace oba::scene
