#include "oba/sim/contact_warm_start.h"

#include <algorithm>

#include "oba/sim/response_bodies.h"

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
  return ContactWarmStart::kMatchShare * smaller_diameter(world, c);
}

}  // namespace

void ContactWarmStart::remember(const World& world, std::span<const collision::Contact> contacts,
                                std::span<const ContactBlock> blocks, const qp::Result& result) {
  entries_.clear();
  values_.clear();
  if (result.status != qp::Status::Optimal) return;
  for (size_t i = 0; i < contacts.size() && i < blocks.size(); ++i) {
    const ContactBlock& b = blocks[i];
    Entry e;
    e.parts = parts_of(contacts[i]);
    e.order = static_cast<int>(i);
    e.local = local_point(world, contacts[i]);
    e.shape = b;
    e.first_value = static_cast<int>(values_.size());
    values_.insert(values_.end(), result.x.data() + b.first_var, result.x.data() + b.first_var + b.vars);
    values_.insert(values_.end(), result.z.data() + b.first_var, result.z.data() + b.first_var + b.vars);
    values_.insert(values_.end(), result.y.data() + b.first_row, result.y.data() + b.first_row + b.rows);
    entries_.push_back(e);
  }
  // In place (no allocation); `order` keeps a pair's contacts in their order.
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
    return a.parts != b.parts ? a.parts < b.parts : a.order < b.order;
  });
}

int ContactWarmStart::recall(const World& world, std::span<const collision::Contact> contacts,
                             std::span<const ContactBlock> blocks, int n, int m, Eigen::VectorXd& x,
                             Eigen::VectorXd& y, Eigen::VectorXd& z) const {
  if (entries_.empty()) return 0;
  auto gx = qp::grown_head(x, n), gy = qp::grown_head(y, m), gz = qp::grown_head(z, n);
  gx.setZero();
  gy.setZero();
  gz.setZero();
  int matched = 0;
  for (size_t i = 0; i < contacts.size() && i < blocks.size(); ++i) {
    const collision::PartPair parts = parts_of(contacts[i]);
    auto it = std::lower_bound(entries_.begin(), entries_.end(), parts,
                               [](const Entry& e, const collision::PartPair& key) { return e.parts < key; });
    const Vec3 p = local_point(world, contacts[i]);
    const ContactBlock& b = blocks[i];
    const Entry* best = nullptr;
    double best_distance = match_distance(world, contacts[i]);
    for (; it != entries_.end() && it->parts == parts; ++it) {
      const double d = (it->local - p).norm();
      if (d <= best_distance && it->shape.vars == b.vars && it->shape.rows == b.rows) {
        best = &*it;
        best_distance = d;
      }
    }
    if (best == nullptr) continue;
    const double* v = values_.data() + best->first_value;
    for (int k = 0; k < b.vars; ++k) {
      gx[b.first_var + k] = v[k];
      gz[b.first_var + k] = v[b.vars + k];
    }
    for (int k = 0; k < b.rows; ++k) gy[b.first_row + k] = v[2 * b.vars + k];
    ++matched;
  }
  return matched;
}

}  // namespace oba
