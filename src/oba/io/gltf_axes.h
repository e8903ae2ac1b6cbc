// From the scene's axes (z up, section 4's gravity along -z) to glTF's (y up).
//
// glTF 2.0 fixes +y as up and +z as forward. Rather than one root node that
// rotates the whole scene, every value is written in glTF's axes: the change
// of basis C, a rotation by -90° about x, takes (x, y, z) to (x, z, -y), and
// an orientation q = (w, v) to C q C⁻¹ = (w, C v). C only permutes and negates
// coordinates, so the conversion is exact. Blender's importer applies C⁻¹ on
// the way in, so there each object's location, rotation and mesh data are the
// simulation's own numbers, with no extra parent object; three.js, y-up
// itself, shows the scene upright.
#pragma once

#include <array>

#include "oba/geometry/types.h"

namespace oba {

inline Vec3 to_gltf_axes(const Vec3& v) { return Vec3(v.x(), v.z(), -v.y()); }

// The rotation C q C⁻¹ as glTF stores it: (x, y, z, w).
inline std::array<double, 4> to_gltf_rotation(const Quat& q) { return {q.x(), q.z(), -q.y(), q.w()}; }

}  // namespace oba
