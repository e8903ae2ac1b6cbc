// Reads a trajectory file back (tests, resuming a run, the Blender check).
#pragma once

#include <filesystem>
#include <string_view>

#include "oba/io/trajectory.h"
#include "oba/util/result.h"

namespace oba {

// The frames of a trajectory file, up to its last complete one: a file cut
// short by an interrupted run reads back without its unfinished last line and
// without a last frame that has fewer rows than bodies. Anything else that
// does not follow the format is an error naming the line.
Result<Trajectory> read_trajectory(const std::filesystem::path& path);

// The same for the text of a trajectory file.
Result<Trajectory> parse_trajectory(std::string_view text);

}  // namespace oba
