#include "oba/scene/stl_file.h"

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <system_error>

namespace oba::scene {
namespace {

constexpr size_t kHeaderBytes = 84;     // 80 free bytes, then the triangle count
constexpr size_t kTriangleBytes = 50;   // normal, 3 corners (12 float32), a 16-bit attribute

std::uint32_t little_endian_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

// A float32 as its shortest round-trip decimal ("nan", "inf", "2e+07").
std::string shortest(float x) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, x);
  return ec == std::errc() ? std::string(text, end) : std::string("?");
}

std::string part_name_of_file(const std::string& display_name) {
  const std::string stem = std::filesystem::path(display_name).stem().string();
  return stem.empty() ? "(unnamed)" : stem;
}

Result<std::vector<MeshPart>> parse_binary(std::string_view bytes, const std::string& display_name) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint32_t count = little_endian_u32(data + 80);
  if (count == 0) return Error{display_name + ": binary STL with no triangles: there is nothing to simulate"};
  std::vector<Vec3> vertices;
  vertices.reserve(3 * static_cast<size_t>(count));
  MeshFaces faces;
  for (std::uint32_t t = 0; t < count; ++t) {
    const unsigned char* triangle = data + kHeaderBytes + kTriangleBytes * t;
    for (int corner = 0; corner < 3; ++corner) {
      Vec3 p;
      for (int i = 0; i < 3; ++i) {
        const float x = std::bit_cast<float>(little_endian_u32(triangle + 12 * (corner + 1) + 4 * i));
        p[i] = static_cast<double>(x);
        if (!std::isfinite(p[i]) || std::abs(p[i]) > 1e6) {
          return Error{display_name + ": triangle " + std::to_string(t + 1) + ", corner " + std::to_string(corner + 1) +
                       ": coordinate " + shortest(x) + " is not a finite number within ±1e6 m"};
        }
      }
      vertices.push_back(p);
    }
    const int first = static_cast<int>(3 * t);
    faces.add({first, first + 1, first + 2});
  }
  std::vector<MeshPart> parts;
  parts.push_back(make_mesh_part(part_name_of_file(display_name), 0, vertices, faces));
  return parts;
}

Result<std::vector<MeshPart>> parse_ascii(std::string_view text, const std::string& display_name) {
  // Where in the grammar the reader is: solid ( facet normal n n n / outer loop /
  // vertex ×3 / endloop / endfacet )* endsolid.
  enum class Expect { kSolid, kFacetOrEnd, kOuterLoop, kVertex, kEndfacet };
  Expect expect = Expect::kSolid;
  std::vector<MeshPart> parts;
  std::vector<Vec3> vertices;
  MeshFaces faces;
  std::vector<int> triangle;
  std::string name;
  int solid_line = 0;
  int line_number = 0;
  const auto fail = [&](const std::string& reason) {
    return Error{display_name + ":" + std::to_string(line_number) + ": " + reason};
  };
  const auto expected = [&](std::string_view what, std::string_view got) {
    std::string reason = "expected ";
    reason.append(what).append(", got '").append(got).append("'");
    return fail(reason);
  };

  while (!text.empty()) {
    ++line_number;
    const size_t newline = text.find('\n');
    std::string_view line = text.substr(0, newline);
    text.remove_prefix(newline == std::string_view::npos ? text.size() : newline + 1);
    const std::string_view keyword = next_word(line);
    if (keyword.empty()) continue;
    switch (expect) {
      case Expect::kSolid: {
        if (keyword != "solid") return expected("'solid NAME'", keyword);
        const std::string_view written = trim(line);
        name = written.empty() ? "(unnamed)" : std::string(written);
        solid_line = line_number;
        vertices.clear();
        faces = MeshFaces{};
        expect = Expect::kFacetOrEnd;
        break;
      }
      case Expect::kFacetOrEnd:
        if (keyword == "endsolid") {
          if (!faces.empty()) parts.push_back(make_mesh_part(name, solid_line, vertices, faces));
          expect = Expect::kSolid;
        } else if (keyword == "facet") {
          expect = Expect::kOuterLoop;
        } else {
          return expected("'facet normal X Y Z' or 'endsolid'", keyword);
        }
        break;
      case Expect::kOuterLoop:
        if (keyword != "outer" || next_word(line) != "loop") return expected("'outer loop'", keyword);
        triangle.clear();
        expect = Expect::kVertex;
        break;
      case Expect::kVertex:
        if (keyword == "endloop") {
          if (triangle.size() != 3) {
            return fail("a facet needs 3 vertices, got " + std::to_string(triangle.size()));
          }
          faces.add(triangle);
          expect = Expect::kEndfacet;
        } else if (keyword == "vertex") {
          if (triangle.size() == 3) return fail("a facet needs 3 vertices, got more");
          Vec3 p;
          for (int i = 0; i < 3; ++i) {
            const std::string_view word = next_word(line);
            if (word.empty()) return fail("a vertex needs 3 coordinates, got " + std::to_string(i));
            if (const std::optional<std::string> bad = parse_coordinate(word, p[i])) return fail(*bad);
          }
          triangle.push_back(static_cast<int>(vertices.size()));
          vertices.push_back(p);
        } else {
          return expected("'vertex X Y Z' or 'endloop'", keyword);
        }
        break;
      case Expect::kEndfacet:
        if (keyword != "endfacet") return expected("'endfacet'", keyword);
        expect = Expect::kFacetOrEnd;
        break;
    }
  }
  if (expect != Expect::kSolid) {
    return Error{display_name + ":" + std::to_string(line_number) + ": the file ends inside solid '" + name +
                 "' (line " + std::to_string(solid_line) + "): 'endsolid' is missing"};
  }
  if (parts.empty()) return Error{display_name + ": no facets: an STL file needs at least one triangle"};
  return parts;
}

// ASCII STL starts with "solid" and is text; binary files, even those whose
// header starts with "solid", hold NUL bytes (in the triangle count and in
// any coordinate 0).
bool is_ascii(std::string_view bytes) {
  std::string_view rest = bytes.substr(0, 512);
  return next_word(rest) == "solid" && bytes.find('\0') == std::string_view::npos;
}

}  // namespace

Result<std::vector<MeshPart>> parse_stl(std::string_view bytes, const std::string& display_name) {
  if (bytes.size() >= kHeaderBytes) {
    const std::uint64_t count = little_endian_u32(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
    const std::uint64_t expected = kHeaderBytes + kTriangleBytes * count;
    if (bytes.size() == expected) return parse_binary(bytes, display_name);
    if (!is_ascii(bytes)) {
      const std::string size = std::to_string(bytes.size());
      if (bytes.size() < expected) {
        return Error{display_name + ": binary STL cut short: its header says " + std::to_string(count) +
                     " triangles, " + std::to_string(expected) + " bytes, but the file has " + size +
                     " (it ends in triangle " + std::to_string((bytes.size() - kHeaderBytes) / kTriangleBytes + 1) + ")"};
      }
      return Error{display_name + ": binary STL of the wrong length: its header says " + std::to_string(count) +
                   " triangles, " + std::to_string(expected) + " bytes, but the file has " + size};
    }
  } else if (!is_ascii(bytes)) {
    return Error{display_name + ": not an STL file: it is not text starting with 'solid' (ASCII) and has " +
                 std::to_string(bytes.size()) + " bytes, fewer than the 84 of a binary header"};
  }
  return parse_ascii(bytes, display_name);
}

Result<std::vector<MeshPart>> read_stl_file(const std::filesystem::path& path, const std::string& display_name) {
  Result<std::string> bytes = read_mesh_file(path, display_name, "STL");
  if (!bytes) return Error{bytes.error()};
  return parse_stl(bytes.value(), display_name);
}

}  // namespace oba::scene
