// An output file written a frame at a time (trajectory, statistics).
//
// Each frame's text is handed over whole and flushed to the operating system
// at once, so a run stopped by Ctrl-C, a crash or a kill leaves a file whose
// content is valid up to the last finished frame; only a power failure can
// cut the last frame short, and the readers ignore an unfinished last line.
// No fsync per frame: it would cost milliseconds a frame for that case alone.
#pragma once

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string_view>

#include "oba/util/result.h"

namespace oba {

class StreamFile {
 public:
  // Creates `path`, or truncates it when it exists.
  static Result<StreamFile> create(const std::filesystem::path& path);

  // Appends `text` and flushes it. Returns the number of bytes written.
  Result<size_t> append(std::string_view text);

  const std::filesystem::path& path() const { return path_; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };

  StreamFile(std::filesystem::path path, std::FILE* file) : path_(std::move(path)), file_(file) {}

  std::filesystem::path path_;
  std::unique_ptr<std::FILE, Closer> file_;
};

}  // namespace oba
