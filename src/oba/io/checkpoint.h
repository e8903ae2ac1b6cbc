// The full state of a run at the end of a frame, so that `oba run --resume`
// continues it as if it had never stopped.
//
// What the frame loop carries from one frame to the next is the world's
// frame and time and each body's state of section 2.1 (x, q, p, l) with the
// accelerations a, α that the acceleration update (3.2.2) left for the next
// free flight; animated bodies also carry their path velocities. Nothing is
// random. The warm-start caches are not saved: a run that checkpoints drops
// them at every checkpoint frame (FrameLoop::reset_caches), resumed or not,
// so both compute the same thing.
//
// The file is text, one body per line, with every double as a C99 hex float
// (%a), which reads back to the same bits:
//
//   oba-checkpoint 1
//   frames_total 600
//   checkpoint_every 100
//   contacts 1
//   frame 200
//   time 0x1.aaaaaaaaaaaabp+2
//   bodies 15
//   0 x y z qw qx qy qz px py pz lx ly lz ax ay az alphax alphay alphaz vx vy vz wx wy wz
//   ...
//   scene /absolute/path/to/scene.json
//
// The scene path comes last because it takes the rest of its line.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "oba/geometry/types.h"
#include "oba/util/result.h"
#include "oba/world/world.h"

namespace oba {

struct CheckpointBody {
  Vec3 x = Vec3::Zero();
  Quat q = Quat::Identity();
  Vec3 p = Vec3::Zero();
  Vec3 l = Vec3::Zero();
  Vec3 a = Vec3::Zero();
  Vec3 alpha = Vec3::Zero();
  Vec3 kinematic_v = Vec3::Zero();      // animated bodies
  Vec3 kinematic_omega = Vec3::Zero();  // animated bodies
};

struct Checkpoint {
  // The run being checkpointed, so that a resume needs only the folder.
  std::string scene;
  int frames_total = 0;
  int checkpoint_every = 0;
  // Whether the run writes contacts.csv: a resume continues as it did.
  bool contacts = false;
  // The world after `frame` frames.
  int frame = 0;
  double time = 0.0;
  std::vector<CheckpointBody> bodies;
};

// The state of `world` now (the run fields are left for the caller).
Checkpoint capture_checkpoint(const World& world);

// Puts the checkpoint's state into `world`, which must be the checkpointed
// scene freshly loaded: fails, leaving `world` untouched, when the number of
// bodies differs.
Result<int> restore_checkpoint(const Checkpoint& checkpoint, World& world);

std::string format_checkpoint(const Checkpoint& checkpoint);
// Errors name the line.
Result<Checkpoint> parse_checkpoint(std::string_view text);

// Written atomically (write_file_atomically): a run killed while writing
// leaves the previous checkpoint.
Result<size_t> write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);
Result<Checkpoint> read_checkpoint(const std::filesystem::path& path);

}  // namespace oba
