// oba info SCENE: what a scene holds: settings, materials and every body's
// mass properties, as the simulation will see them.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "scene_warnings.h"
#include "oba/scene/scene_loader.h"

namespace oba::cli {
namespace {

const char* kind_name(BodyKind k) {
  switch (k) {
    case BodyKind::kDynamic: return "dynamic";
    case BodyKind::kStatic: return "static";
    case BodyKind::kAnimated: return "animated";
  }
  return "?";
}

int info(const std::string& path) {
  Result<LoadedScene> loaded = read_scene_file(path);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().c_str());
    return kExitBadInput;
  }
  print_scene_warnings(path, loaded.value().warnings);
  const World& w = loaded.value().world;
  const SimulationSettings& s = w.settings;
  std::printf("scene      %s\n", path.c_str());
  std::printf("frames     %d at %.6g s (%.6g s in all)\n", s.frames, s.frame_time, s.frames * s.frame_time);
  std::printf("gravity    (%g, %g, %g) m/s^2\n", s.gravity.x(), s.gravity.y(), s.gravity.z());
  std::printf("objective  %s\n", s.solver.objective == PositionObjective::kDiameterWeighted
                                     ? "diameter-weighted, equation (5)"
                                     : "mass-weighted, equation (6)");
  std::printf("solver     close_distance %g  slab_width %g  rotation_bound %g  overlap_tolerance %g\n",
              s.solver.close_distance, s.solver.slab_width, s.solver.rotation_bound, s.solver.overlap_tolerance);
  std::printf("           contact_tolerance %g  max_position_iterations %d  acceleration_iterations %d\n",
              s.solver.contact_tolerance, s.solver.max_position_iterations, s.solver.acceleration_iterations);
  std::printf("hybrid     c_max %d  v_min %g\n", s.solver.hybrid_max_collisions, s.solver.hybrid_min_velocity);
  std::printf("\nmaterials  %zu\n", w.materials.size());
  for (const Material& m : w.materials) {
    std::printf("  %-16s mu %-6g eps %-6g density %g kg/m^3\n", m.name.c_str(), m.friction, m.restitution,
                m.density);
  }
  std::printf("\nbodies     %zu (joints %zu, paths %zu, events %zu)\n", w.bodies.size(), w.joints.size(),
              w.paths.size(), w.events.size());
  std::printf("  %-18s %-8s %5s %12s %10s  %-30s %s\n", "name", "kind", "parts", "mass [kg]", "D [m]",
              "centre of mass [m]", "inertia (body frame) [kg m^2]");
  for (const Body& b : w.bodies) {
    const Shape& shape = w.shape_of(b);
    const MassProperties m = shape.mass_properties(w.material_of(b).density);
    const Mat3& I = m.inertia;
    std::printf("  %-18s %-8s %5zu %12.6g %10.6g  (%8.4g, %8.4g, %8.4g)  diag (%.6g, %.6g, %.6g) off (%.3g, %.3g, %.3g)\n",
                b.name.c_str(), kind_name(b.kind), shape.parts().size(), m.mass, shape.diameter(), b.x.x(),
                b.x.y(), b.x.z(), I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  }
  return kExitOk;
}

}  // namespace

void add_info_command(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("info", "Print a scene's settings and its bodies' mass properties");
  cmd->add_option("scene", *path, "Scene file")->required();
  cmd->callback([path, &exit_code] { exit_code = info(*path); });
}

}  // namespace oba::cli
