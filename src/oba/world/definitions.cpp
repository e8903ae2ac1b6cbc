#include "oba/world/definitions.h"

#include <algorithm>
#include <cctype>

namespace oba {

PartDef PartDef::box(const Vec3& half_extents, const Pose& pose) {
  PartDef p;
  p.kind = Kind::kBox;
  p.half_extents = half_extents;
  p.pose = pose;
  return p;
}

PartDef PartDef::prism(int sides, double radius, double half_height, const Pose& pose) {
  PartDef p;
  p.kind = Kind::kPrism;
  p.sides = sides;
  p.radius = radius;
  p.half_height = half_height;
  p.pose = pose;
  return p;
}

PartDef PartDef::sphere(double radius, const Pose& pose) {
  PartDef p;
  p.kind = Kind::kSphere;
  p.radius = radius;
  p.pose = pose;
  return p;
}

PartDef PartDef::hull(std::vector<Vec3> points, const Pose& pose) {
  PartDef p;
  p.kind = Kind::kHull;
  p.points = std::move(points);
  p.pose = pose;
  return p;
}

PartDef PartDef::mesh(std::filesystem::path file, double scale, const Pose& pose) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  PartDef p;
  p.kind = extension == ".stl" ? Kind::kStl : Kind::kObj;
  p.file = std::move(file);
  p.scale = scale;
  p.pose = pose;
  return p;
}

}  // namespace oba
