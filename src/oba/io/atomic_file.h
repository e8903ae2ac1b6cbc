// Whole-file outputs that an interrupted run can never leave half-written.
#pragma once

#include <cstddef>
#include <filesystem>
#include <span>

#include "oba/util/result.h"

namespace oba {

// Writes `bytes` to `path` so that `path` holds either its old content or all
// of the new one, never a mixture: the bytes go to a temporary file in the
// same folder (`<name>.tmp.<pid>.<n>`), are flushed to disk (fsync), and the
// temporary is renamed over `path` (rename(2) is atomic within a file
// system). On failure the temporary is removed and `path` is untouched.
// Returns the number of bytes written.
Result<size_t> write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes);

}  // namespace oba
