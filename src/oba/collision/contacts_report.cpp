#include "oba/collision/contacts_report.h"

#include "oba/collision/close_pairs.h"
#include "oba/collision/contact_points.h"
#include "oba/collision/critical_vertices.h"

namespace oba::collision {
namespace {

nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

nlohmann::json contacts_report(const World& world) {
  const SolverSettings& s = world.settings.solver;
  std::vector<Pose> poses(world.bodies.size());
  for (size_t i = 0; i < world.bodies.size(); ++i) poses[i] = world.bodies[i].pose();

  CollisionDetector detector;
  CriticalVertices critical;
  ContactScratch scratch;
  std::vector<Contact> contacts;
  nlohmann::json pairs = nlohmann::json::array();
  for (const ClosePair& cp : detector.find_close_pairs(world, poses, s.close_distance)) {
    const PlacedPart a = place(world, poses, cp.parts.body_a, cp.parts.part_a);
    const PlacedPart b = place(world, poses, cp.parts.body_b, cp.parts.part_b);
    find_critical_vertices(a, b, cp.plane, s.slab_width, critical);
    contacts.clear();
    find_contact_points(a, b, cp.plane, s.contact_tolerance, scratch, contacts);
    nlohmann::json cj = nlohmann::json::array();
    for (const Contact& c : contacts) {
      cj.push_back({{"point", vec(c.point)},
                    {"n", vec(c.n)},
                    {"nx", vec(c.nx)},
                    {"ny", vec(c.ny)},
                    {"separation", c.separation}});
    }
    pairs.push_back({{"body_a", cp.parts.body_a},
                     {"name_a", world.bodies[static_cast<size_t>(cp.parts.body_a)].name},
                     {"part_a", cp.parts.part_a},
                     {"body_b", cp.parts.body_b},
                     {"name_b", world.bodies[static_cast<size_t>(cp.parts.body_b)].name},
                     {"part_b", cp.parts.part_b},
                     {"distance", cp.plane.distance},
                     {"overlapping", cp.plane.overlapping()},
                     {"plane", {{"n", vec(cp.plane.n)}, {"d", cp.plane.d}}},
                     {"critical_vertices", {{"a", critical.a}, {"b", critical.b}}},
                     {"contacts", cj}});
  }
  return {{"frame", world.frame},
          {"time", world.time},
          {"settings",
           {{"close_distance", s.close_distance},
            {"slab_width", s.slab_width},
            {"contact_tolerance", s.contact_tolerance}}},
          {"close_pairs", pairs}};
}

}  // namespace oba::collision
