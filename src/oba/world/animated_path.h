// The keyframed path of an animated body: poses given by the animator at
// given times. Between keys the position follows a Catmull-Rom spline (or
// straight lines) and the orientation spherical interpolation; before the
// first key and after the last the body holds still.
#pragma once

#include <vector>

#include "oba/geometry/pose.h"

namespace oba {

struct Keyframe {
  double time = 0.0;  // s, finite
  Pose pose;
};

enum class Interpolation { kLinear, kCatmullRom };

struct PathSample {
  Pose pose;
  Vec3 velocity = Vec3::Zero();
  Vec3 angular_velocity = Vec3::Zero();
};

class AnimatedPath {
 public:
  AnimatedPath() = default;
  // `keys` sorted by strictly increasing time, at least one.
  AnimatedPath(std::vector<Keyframe> keys, Interpolation interpolation);

  // The pose at time t, with its velocities (one-sided at keys for linear paths).
  PathSample sample(double t) const;

  const std::vector<Keyframe>& keys() const { return keys_; }
  Interpolation interpolation() const { return interpolation_; }

 private:
  Pose pose_at(double t) const;

  std::vector<Keyframe> keys_;
  Interpolation interpolation_ = Interpolation::kLinear;
};

}  // namespace oba
