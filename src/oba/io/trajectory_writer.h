// Streams the trajectory file (format in trajectory.h and docs/outputs.md).
#pragma once

#include <filesystem>
#include <string>

#include "oba/io/stream_file.h"
#include "oba/io/trajectory.h"
#include "oba/util/result.h"
#include "oba/world/world.h"

namespace oba {

class TrajectoryWriter {
 public:
  // Creates the file and writes its two header lines for the bodies of `world`.
  static Result<TrajectoryWriter> create(const std::filesystem::path& path, const World& world);

  // Appends one row per body for the world's current frame and flushes them
  // in one piece. `world` must have the bodies it was created with.
  Result<size_t> write_frame(const World& world);

 private:
  TrajectoryWriter(StreamFile file, size_t body_count) : file_(std::move(file)), body_count_(body_count) {}

  StreamFile file_;
  size_t body_count_;
  std::string text_;  // the frame being written; its capacity is kept between frames
};

}  // namespace oba
