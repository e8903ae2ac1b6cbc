// The output folder of a run (docs/outputs.md): animation.glb, trajectory.csv,
// stats.csv and, when asked, contacts.csv.
//
// `oba run` and the Python module write their outputs through this one class,
// so a run from either gives the same bytes. The trajectory, statistics and
// contacts are streamed a frame at a time (stream_file.h), the animation is
// rewritten whole on write_glb() (atomically): whatever stops a run, the files
// are valid up to its last finished frame.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "oba/collision/contact_points.h"
#include "oba/io/checkpoint.h"
#include "oba/io/gltf_recorder.h"
#include "oba/io/stats_writer.h"
#include "oba/io/stream_file.h"
#include "oba/io/trajectory_writer.h"
#include "oba/util/result.h"
#include "oba/world/world.h"

namespace oba {

class RunOutputs {
 public:
  // Starts the outputs of a run in `dir` (created when missing) at `world`'s
  // current frame: the trajectory with that frame's rows, the statistics
  // header of `stats_columns` (the frame loop's FrameStats::kColumns) and,
  // with `contacts`, the contacts header. Without `contacts`, a contacts.csv
  // left in `dir` by an earlier run is removed: the viewer would draw it over
  // this run. Errors name the file ("trajectory: ...").
  static Result<RunOutputs> create(const std::filesystem::path& dir, const World& world,
                                   std::span<const std::string_view> stats_columns, bool contacts);

  // Takes up the outputs in `dir` of a run stopped after `checkpoint`: the
  // trajectory and statistics are rewritten up to the checkpoint's frame (a
  // killed run may have written later frames, which the resumed run
  // recomputes) and their frames recorded for the animation. `world` is the
  // checkpointed scene freshly loaded; it is left at the checkpoint's frame
  // (positions and momenta; the accelerations are restore_checkpoint's job).
  // The new files are written beside the old ones and renamed over them, so
  // a failure here loses nothing. contacts.csv is written when the original
  // run wrote it (the checkpoint's `contacts`): its rows up to the
  // checkpoint's frame are kept likewise, and the resumed run appends to them.
  static Result<RunOutputs> resume(const std::filesystem::path& dir, const Checkpoint& checkpoint, World& world,
                                   std::span<const std::string_view> stats_columns);

  // Appends one finished frame: `world` after it, its statistics (one value
  // per column) and its contact points.
  Result<bool> add_frame(const World& world, std::span<const double> stats,
                         std::span<const collision::Contact> contacts);

  // Writes animation.glb with every frame recorded so far (atomically, so it
  // can be called again as the run goes on).
  Result<size_t> write_glb() const;

  const std::filesystem::path& dir() const { return dir_; }
  // The names of the files this run writes, animation.glb first.
  std::vector<std::string> file_names() const;

 private:
  RunOutputs(std::filesystem::path dir, GltfRecorder recorder, TrajectoryWriter trajectory, StatsWriter stats)
      : dir_(std::move(dir)),
        recorder_(std::move(recorder)),
        trajectory_(std::move(trajectory)),
        stats_(std::move(stats)) {}

  // Creates `path` (contacts.csv, or the file renamed over it) holding
  // `text` (the header and any rows kept) and streams the contacts into it;
  // without `text`, removes a stale contacts.csv instead.
  Result<bool> start_contacts(const std::optional<std::string>& text, const std::filesystem::path& path);

  std::filesystem::path dir_;
  GltfRecorder recorder_;
  TrajectoryWriter trajectory_;
  StatsWriter stats_;
  std::optional<StreamFile> contacts_;
  std::string contact_text_;  // the frame's contact rows; its capacity is kept between frames
};

}  // namespace oba
