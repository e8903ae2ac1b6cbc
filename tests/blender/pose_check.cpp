// pose_check SCENE TRAJECTORY POSES [--overlap-tolerance M] [--pose-tolerance M]
//
// The Blender add-on test's judge (tests/blender/addon_test.py): POSES holds
// what Blender shows after the import, the world pose of each object's
// origin (the shape's user frame) at each keyed frame,
//
//   frame,name,x,y,z,qw,qx,qy,qz        (frame 0 = the scene's first, metres)
//
// and this program checks them with oba's own code, independently of the
// add-on's arithmetic: each origin is moved to the centre of mass with the
// shape's centre from oba's loader (x = origin + R c) and compared with the
// body's state in oba's TRAJECTORY (position error in metres; rotation error
// as the angle between the two quaternions, either sign), and each frame's
// poses go through oba's exact narrow phase (collision::find_overlaps), which
// reports every pair that may collide and overlaps by more than the
// tolerance. Every body of the scene must be in every frame of POSES.
// Prints one summary line; exits 0 when both stay within tolerance, 1 when
// not, 2 on bad input.
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "oba/collision/close_pairs.h"
#include "oba/io/csv.h"
#include "oba/io/trajectory_reader.h"
#include "oba/scene/scene_loader.h"

namespace {

int usage(const std::string& why) {
  std::fprintf(stderr, "pose_check: %s\n", why.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace oba;
  std::vector<std::string> args(argv + 1, argv + argc);
  double overlap_tolerance = 1e-6;
  double pose_tolerance = 1e-6;
  std::vector<std::string> files;
  for (size_t i = 0; i < args.size(); ++i) {
    if ((args[i] == "--overlap-tolerance" || args[i] == "--pose-tolerance") && i + 1 < args.size()) {
      Result<double> value = csv::parse_number(args[i + 1]);
      if (!value.ok() || !(value.value() >= 0.0)) return usage(args[i] + " needs a number >= 0, got " + args[i + 1]);
      (args[i] == "--overlap-tolerance" ? overlap_tolerance : pose_tolerance) = value.value();
      ++i;
    } else {
      files.push_back(args[i]);
    }
  }
  if (files.size() != 3) return usage("usage: pose_check SCENE TRAJECTORY POSES [--overlap-tolerance M] [--pose-tolerance M]");

  Result<World> loaded = load_scene_file(files[0]);
  if (!loaded.ok()) return usage(loaded.error());
  World world = std::move(loaded).value();
  Result<Trajectory> trajectory = read_trajectory(files[1]);
  if (!trajectory.ok()) return usage(files[1] + ": " + trajectory.error());
  Result<std::string> text = csv::read_file(files[2]);
  if (!text.ok()) return usage(files[2] + ": " + text.error());

  std::map<std::string, size_t> index;
  for (size_t i = 0; i < world.bodies.size(); ++i) index[world.bodies[i].name] = i;

  // The poses, frame by frame: frame -> body -> (centre of mass, rotation).
  std::map<int, std::map<size_t, Pose>> frames;
  csv::RecordReader reader(text.value());
  csv::Record record;
  bool header = true;
  for (;;) {
    Result<bool> more = reader.next(record);
    if (!more.ok()) return usage(files[2] + ": " + more.error());
    if (!more.value()) break;
    if (header) {
      header = false;
      continue;
    }
    const std::string where = files[2] + ":" + std::to_string(record.line);
    if (record.fields.size() != 9) return usage(where + ": 9 fields expected");
    const auto body = index.find(record.fields[1]);
    if (body == index.end()) return usage(where + ": no body named '" + record.fields[1] + "' in the scene");
    double v[7];
    for (size_t k = 0; k < 7; ++k) {
      Result<double> number = csv::parse_number(record.fields[k + 2]);
      if (!number.ok()) return usage(where + ": " + number.error());
      v[k] = number.value();
    }
    const Quat q = Quat(v[3], v[4], v[5], v[6]).normalized();
    const Vec3 com = world.shape_of(world.bodies[body->second]).center_of_mass();
    Result<double> frame = csv::parse_number(record.fields[0]);
    if (!frame.ok() || frame.value() != std::floor(frame.value())) return usage(where + ": the frame must be an integer");
    frames[static_cast<int>(frame.value())][body->second] = Pose{Vec3(v[0], v[1], v[2]) + q * com, q};
  }
  if (frames.empty()) return usage(files[2] + ": no poses");

  double worst_x = 0.0, worst_angle = 0.0, deepest = 0.0;
  std::string worst_overlap;
  int overlaps = 0;
  for (const auto& [frame, poses] : frames) {
    if (frame < 0 || static_cast<size_t>(frame) >= trajectory.value().frames.size())
      return usage("frame " + std::to_string(frame) + " is not in the trajectory");
    if (poses.size() != world.bodies.size())
      return usage("frame " + std::to_string(frame) + " has " + std::to_string(poses.size()) + " of " +
                   std::to_string(world.bodies.size()) + " bodies");
    const TrajectoryFrame& reference = trajectory.value().frames[static_cast<size_t>(frame)];
    for (const auto& [i, pose] : poses) {
      const BodySample& s = reference.bodies[i];
      worst_x = std::max(worst_x, (pose.position - s.x).norm());
      worst_angle = std::max(worst_angle, pose.orientation.angularDistance(s.q.normalized()));
      world.bodies[i].x = pose.position;
      world.bodies[i].q = pose.orientation;
    }
    for (const collision::Overlap& o : collision::find_overlaps(world, overlap_tolerance)) {
      ++overlaps;
      if (o.depth > deepest) {
        deepest = o.depth;
        worst_overlap = "'" + world.bodies[static_cast<size_t>(o.body_a)].name + "' and '" +
                        world.bodies[static_cast<size_t>(o.body_b)].name + "' at frame " + std::to_string(frame);
      }
    }
  }
  std::printf("pose_check: %zu frames, %zu bodies, max |x - x_oba| %.3g m, max angle %.3g rad, %d overlaps deeper "
              "than %g m%s%s\n",
              frames.size(), world.bodies.size(), worst_x, worst_angle, overlaps, overlap_tolerance,
              overlaps ? ", deepest: " : "", overlaps ? worst_overlap.c_str() : "");
  return worst_x <= pose_tolerance && worst_angle <= pose_tolerance && overlaps == 0 ? 0 : 1;
}
