#include "oba/world/animated_path.h"

#include <algorithm>

#include "oba/geometry/rotation.h"

namespace oba {

AnimatedPath::AnimatedPath(std::vector<Keyframe> keys, Interpolation interpolation)
    : keys_(std::move(keys)), interpolation_(interpolation) {}

Pose AnimatedPath::pose_at(double t) const {
  if (t <= keys_.front().time) return keys_.front().pose;
  if (t >= keys_.back().time) return keys_.back().pose;
  const auto next = std::upper_bound(keys_.begin(), keys_.end(), t,
                                     [](double time, const Keyframe& k) { return time < k.time; });
  const size_t i = static_cast<size_t>(next - keys_.begin()) - 1;
  const Keyframe& k0 = keys_[i];
  const Keyframe& k1 = keys_[i + 1];
  const double s = (t - k0.time) / (k1.time - k0.time);
  Pose pose;
  pose.orientation = k0.pose.orientation.slerp(s, k1.pose.orientation).normalized();
  const Vec3& p1 = k0.pose.position;
  const Vec3& p2 = k1.pose.position;
  if (interpolation_ == Interpolation::kLinear) {
    pose.position = p1 + s * (p2 - p1);
    return pose;
  }
  // Uniform Catmull-Rom through the neighbouring keys, ends repeated.
  const Vec3& p0 = i > 0 ? keys_[i - 1].pose.position : p1;
  const Vec3& p3 = i + 2 < keys_.size() ? keys_[i + 2].pose.position : p2;
  const double s2 = s * s, s3 = s2 * s;
  pose.position = 0.5 * ((2.0 * p1) + (-p0 + p2) * s + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * s2 +
                         (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * s3);
  return pose;
}

PathSample AnimatedPath::sample(double t) const {
  PathSample out;
  out.pose = pose_at(t);
  if (keys_.size() < 2 || t < keys_.front().time || t >= keys_.back().time) return out;
  // Velocities by a central difference small against any key interval; the
  // position update needs only the pose, the contact stages these rates.
  // One-sided at the first key, where the path holds still before it.
  const double h = 1e-6 * std::max(1.0, keys_.back().time - keys_.front().time);
  const double t0 = std::max(keys_.front().time, t - h), t1 = t + h;
  const Pose before = pose_at(t0), after = pose_at(t1);
  out.velocity = (after.position - before.position) / (t1 - t0);
  out.angular_velocity = rotation_vector_from_quat(after.orientation * before.orientation.conjugate()) / (t1 - t0);
  return out;
}

}  // namespace oba
