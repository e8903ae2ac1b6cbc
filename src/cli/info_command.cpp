// oba info SCENE [--json]: what a scene holds: settings, materials and every
// body's mass properties, as the simulation will see them; as a table, or
// with --json as one object whose settings use the scene format's keys
// (docs/cli.md).
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "scene_file.h"
#include "oba/scene/scene_loader.h"

namespace oba::cli {
namespace {

struct InfoOptions {
  std::string scene;
  bool json = false;
};

// A body's mass properties from its shape and material, static and animated
// bodies included (the simulation gives those infinite mass).
MassProperties mass_of(const World& w, const Body& b) {
  return w.shape_of(b).mass_properties(w.material_of(b).density);
}

nlohmann::ordered_json vec_json(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::ordered_json info_json(const World& w, const std::vector<SceneWarning>& warnings, const std::string& path) {
  const SimulationSettings& s = w.settings;
  const SolverSettings& v = s.solver;
  nlohmann::ordered_json solver = {
      {"objective", v.objective == PositionObjective::kDiameterWeighted ? "diameter" : "mass"},
      {"close_distance", v.close_distance},
      {"slab_width", v.slab_width},
      {"rotation_bound", v.rotation_bound},
      {"overlap_tolerance", v.overlap_tolerance},
      {"contact_tolerance", v.contact_tolerance},
      {"improvement_tolerance", v.improvement_tolerance},
      {"max_position_iterations", v.max_position_iterations},
      {"acceleration_iterations", v.acceleration_iterations},
      {"restitution_threshold", v.restitution_threshold},
      {"qp_backend", v.qp_backend},
      {"look_ahead", v.look_ahead},
      {"active_set_guess", v.active_set_guess},
      {"warm_start_frames", v.warm_start_frames},
      {"hybrid", {{"c_max", v.hybrid_max_collisions}, {"v_min", v.hybrid_min_velocity}}},
      {"sleep",
       {{"enabled", v.sleep.enabled},
        {"linear_speed", v.sleep.linear_speed},
        {"angular_speed", v.sleep.angular_speed},
        {"frames", v.sleep.frames}}},
      {"threads", v.threads}};
  nlohmann::ordered_json out = {{"file", path},
                        {"name", w.name},
                        {"settings",
                         {{"frames", s.frames},
                          {"frame_time", s.frame_time},
                          {"duration", s.frames * s.frame_time},
                          {"gravity", vec_json(s.gravity)},
                          {"solver", solver}}},
                        {"materials", nlohmann::ordered_json::array()},
                        {"bodies", nlohmann::ordered_json::array()},
                        {"joints", w.joints.size()},
                        {"paths", w.paths.size()},
                        {"events", w.events.size()},
                        {"warnings", warnings_json(warnings)}};
  for (const Material& m : w.materials) {
    out["materials"].push_back(
        {{"name", m.name}, {"friction", m.friction}, {"restitution", m.restitution}, {"density", m.density}});
  }
  for (const Body& b : w.bodies) {
    const Shape& shape = w.shape_of(b);
    const MassProperties m = mass_of(w, b);
    nlohmann::ordered_json inertia = nlohmann::ordered_json::array();
    for (int r = 0; r < 3; ++r) inertia.push_back({m.inertia(r, 0), m.inertia(r, 1), m.inertia(r, 2)});
    out["bodies"].push_back({{"name", b.name},
                             {"kind", to_string(b.kind)},
                             {"material", w.material_of(b).name},
                             {"parts", shape.parts().size()},
                             {"mass", m.mass},
                             {"diameter", shape.diameter()},
                             {"center_of_mass", vec_json(b.x)},
                             {"orientation", {b.q.w(), b.q.x(), b.q.y(), b.q.z()}},
                             {"inertia", inertia}});
  }
  return out;
}

void print_table(const World& w, const std::string& path) {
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
  const SleepSettings& z = s.solver.sleep;
  if (z.enabled) {
    std::printf("sleep      below %g m/s and %g rad/s for %d frames\n", z.linear_speed, z.angular_speed, z.frames);
  } else {
    std::printf("sleep      off\n");
  }
  std::printf("threads    %d%s\n", s.solver.threads, s.solver.threads == 0 ? " (all cores)" : "");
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
    const MassProperties m = mass_of(w, b);
    const Mat3& I = m.inertia;
    std::printf("  %-18s %-8s %5zu %12.6g %10.6g  (%8.4g, %8.4g, %8.4g)  diag (%.6g, %.6g, %.6g) off (%.3g, %.3g, %.3g)\n",
                b.name.c_str(), to_string(b.kind), shape.parts().size(), m.mass, shape.diameter(), b.x.x(),
                b.x.y(), b.x.z(), I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2));
  }
}

int info(const InfoOptions& opt) {
  Result<LoadedScene> loaded = read_scene_file(opt.scene);
  if (!loaded.ok()) {
    std::fprintf(stderr, "%s\n", loaded.error().c_str());
    return kExitBadInput;
  }
  const LoadedScene& scene = loaded.value();
  if (opt.json) {
    // Names come from the file: replace what is not UTF-8 rather than throw.
    std::cout << info_json(scene.world, scene.warnings, opt.scene)
                     .dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace)
              << "\n";
  } else {
    print_scene_warnings(opt.scene, scene.warnings);
    print_table(scene.world, opt.scene);
  }
  return kExitOk;
}

}  // namespace

void add_info_command(CLI::App& app, int& exit_code) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* cmd = app.add_subcommand("info", "Print a scene's settings and its bodies' mass properties");
  cmd->add_option("scene", opt->scene, "Scene file")->required();
  cmd->add_flag("--json", opt->json,
                "Print one JSON object: settings (the scene format's keys), materials, bodies with mass properties");
  cmd->callback([opt, &exit_code] { exit_code = info(*opt); });
}

}  // namespace oba::cli
