#include "oba/sim/free_flight.h"

#include <algorithm>
#include <cmath>

#include "oba/geometry/rotation.h"

namespace oba {
namespace {

// dq/dt = ½ ω q with ω = R I⁻¹ Rᵀ l, as quaternion coefficients (x, y, z, w).
Eigen::Vector4d orientation_rate(const Eigen::Vector4d& c, const Vec3& l, const Mat3& inv_inertia) {
  const Quat q = Quat(c).normalized();
  const Mat3 r = q.toRotationMatrix();
  const Vec3 w = r * (inv_inertia * (r.transpose() * l));
  const Quat rate = Quat(0.0, w.x(), w.y(), w.z()) * q;
  return 0.5 * rate.coeffs();
}

// Turns the body by the smallest rotation that puts its body-frame angular
// momentum L_b = Rᵀ l back on the energy ellipsoid ½ L_bᵀ I⁻¹ L_b = energy,
// keeping |L_b| (a rotation cannot change it) and l (the body turns, not l).
Quat project_on_energy(const Quat& q, const Vec3& l, const Mat3& inv_inertia, double energy) {
  const Vec3 lb = q.conjugate() * l;
  Vec3 corrected = lb;
  for (int newton = 0; newton < 3; ++newton) {
    const Vec3 g = inv_inertia * corrected;  // ∂T/∂L_b
    const Vec3 tangent = g - (g.dot(corrected) / corrected.squaredNorm()) * corrected;
    const double slope = g.dot(tangent);
    const double deficit = energy - 0.5 * corrected.dot(g);
    if (slope <= 1e-300 || std::abs(deficit) <= 1e-17 * energy) break;
    corrected = (corrected + (deficit / slope) * tangent).normalized() * lb.norm();
  }
  // Q with Q L_b' = L_b, so that (R Q)ᵀ l = Qᵀ L_b = L_b'.
  return (q * Quat::FromTwoVectors(corrected, lb)).normalized();
}

}  // namespace

Quat torque_free_orientation(const Quat& q, const Vec3& l, const Mat3& inv_inertia, double dt) {
  if (l.squaredNorm() == 0.0) return q;
  // An isotropic body (a sphere, a cube) spins at constant ω: exact.
  const double iso = inv_inertia.trace() / 3.0;
  if ((inv_inertia - iso * Mat3::Identity()).norm() <= 1e-14 * iso) {
    return (quat_from_rotation_vector(iso * l * dt) * q).normalized();
  }
  const Vec3 lb = q.conjugate() * l;
  const double energy = 0.5 * lb.dot(inv_inertia * lb);
  // |ω|² = L_bᵀ I⁻² L_b ≤ λmax(I⁻¹) · 2T all along the motion, since T is
  // conserved; Gershgorin's row sums bound λmax.
  const double lambda_max = inv_inertia.cwiseAbs().rowwise().sum().maxCoeff();
  const double spin_bound = std::sqrt(2.0 * energy * lambda_max) * dt;
  const int steps = std::max(1, static_cast<int>(std::ceil(spin_bound / 0.01)));
  const double h = dt / steps;
  Eigen::Vector4d c = q.coeffs();
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector4d k1 = orientation_rate(c, l, inv_inertia);
    const Eigen::Vector4d k2 = orientation_rate(c + 0.5 * h * k1, l, inv_inertia);
    const Eigen::Vector4d k3 = orientation_rate(c + 0.5 * h * k2, l, inv_inertia);
    const Eigen::Vector4d k4 = orientation_rate(c + h * k3, l, inv_inertia);
    c += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    c.normalize();
  }
  return project_on_energy(Quat(c), l, inv_inertia, energy);
}

Pose free_flight_target(const Body& body, double dt) {
  Pose target;
  target.position = body.x + body.velocity() * dt + 0.5 * dt * dt * body.a;
  // Under an angular acceleration α the momentum changes linearly over the
  // frame; its midpoint value turns the body to second order in Δt.
  const Vec3 l_mid = body.l + 0.5 * dt * (body.inertia_world() * body.alpha);
  target.orientation = torque_free_orientation(body.q, l_mid, body.inv_inertia, dt);
  return target;
}

void advance_free_flight(Body& body, double dt) {
  const Pose target = free_flight_target(body, dt);
  const Mat3 inertia_now = body.inertia_world();
  body.x = target.position;
  body.q = target.orientation;
  body.p += body.mass * dt * body.a;
  body.l += dt * (inertia_now * body.alpha);
}

}  // namespace oba
