#include "oba/sim/contact_warm_start.h"

#include <algorithm>
#include <limits>

namespace oba {
namespace {

collision::PartPair parts_of(const collision::Contact& c) { return {c.body_a, c.part_a, c.body_b, c.part_b}; }

// The body whose frame a contact point is remembered in: A, or B when A is the world.
int reference_body(const collision::Contact& c) { return c.body_a >= 0 ? c.body_a : c.body_b; }

Vec3 local_point(const World& world, const collision::Contact& c) {
  const Body& b = world.bodies[static_cast<size_t>(reference_body(c))];
  return b.q.conjugate() * (c.point - b.x);
}

double match_distance(const World& world, const collision::Contact& c) {
  double diameter = std::numeric_limits<double>::infinity();
  for (int body : {c.body_a, c.body_b}) {
    if (body >= 0) diameter = std::min(diameter, world.shape_of(world.bodies[static_cast<size_t>(body)]).diameter());
  }
  return ContactWarmStart::kMatchShare * diameter;
}

}  // namespace

void ContactWarmStart::remember(const World& world, std::span<const collision::Contact> contacts,
                                std::span<const ContactBlock> blocks, const qp::Result& result) {
  memory_.clear();
  if (result.status != qp::Status::Optimal) return;
  for (size_t i = 0; i < contacts.size() && i < blocks.size(); ++i) {
    const ContactBlock& b = blocks[i];
    Entry e;
    e.local = local_point(world, contacts[i]);
    e.shape = b;
    e.x.assign(result.x.data() + b.first_var, result.x.data() + b.first_var + b.vars);
    e.z.assign(result.z.data() + b.first_var, result.z.data() + b.first_var + b.vars);
    e.y.assign(result.y.data() + b.first_row, result.y.data() + b.first_row + b.rows);
    memory_[parts_of(contacts[i])].push_back(std::move(e));
  }
}

int ContactWarmStart::recall(const World& world, std::span<const collision::Contact> contacts,
                             std::span<const ContactBlock> blocks, int n, int m, Eigen::VectorXd& x,
                             Eigen::VectorXd& y, Eigen::VectorXd& z) const {
  if (memory_.empty()) return 0;
  Eigen::VectorXd gx = Eigen::VectorXd::Zero(n), gy = Eigen::VectorXd::Zero(m), gz = Eigen::VectorXd::Zero(n);
  int matched = 0;
  for (size_t i = 0; i < contacts.size() && i < blocks.size(); ++i) {
    const auto it = memory_.find(parts_of(contacts[i]));
    if (it == memory_.end()) continue;
    const Vec3 p = local_point(world, contacts[i]);
    const ContactBlock& b = blocks[i];
    const Entry* best = nullptr;
    double best_distance = match_distance(world, contacts[i]);
    for (const Entry& e : it->second) {
      const double d = (e.local - p).norm();
      if (d <= best_distance && e.shape.vars == b.vars && e.shape.rows == b.rows) {
        best = &e;
        best_distance = d;
      }
    }
    if (best == nullptr) continue;
    for (int k = 0; k < b.vars; ++k) {
      gx[b.first_var + k] = best->x[static_cast<size_t>(k)];
      gz[b.first_var + k] = best->z[static_cast<size_t>(k)];
    }
    for (int k = 0; k < b.rows; ++k) gy[b.first_row + k] = best->y[static_cast<size_t>(k)];
    ++matched;
  }
  if (matched == 0) return 0;
  x = std::move(gx);
  y = std::move(gy);
  z = std::move(gz);
  return matched;
}

}  // namespace oba
