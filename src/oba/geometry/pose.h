// A rigid placement: q_world = R q_local + x (paper section 2.1).
#pragma once

#include "oba/geometry/types.h"

namespace oba {

struct Pose {
  Vec3 position = Vec3::Zero();         // x, m
  Quat orientation = Quat::Identity();  // R, a unit quaternion

  Vec3 apply(const Vec3& local) const { return orientation * local + position; }
  Vec3 rotate(const Vec3& local) const { return orientation * local; }
  Vec3 apply_inverse(const Vec3& world) const { return orientation.conjugate() * (world - position); }
  Mat3 rotation() const { return orientation.toRotationMatrix(); }

  // This pose followed by `inner`: (this ∘ inner)(q) = this(inner(q)).
  Pose compose(const Pose& inner) const {
    return Pose{apply(inner.position), (orientation * inner.orientation).normalized()};
  }
};

}  // namespace oba
