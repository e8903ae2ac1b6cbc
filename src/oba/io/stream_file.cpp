#include "oba/io/stream_file.h"

#include <cerrno>
#include <cstring>
#include <string>

namespace oba {

Result<StreamFile> StreamFile::create(const std::filesystem::path& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return Error{"cannot create " + path.string() + ": " + std::strerror(errno)};
  return StreamFile(path, f);
}

Result<size_t> StreamFile::append(std::string_view text) {
  if (std::fwrite(text.data(), 1, text.size(), file_.get()) != text.size() || std::fflush(file_.get()) != 0) {
    return Error{"cannot write " + path_.string() + ": " + std::strerror(errno)};
  }
  return text.size();
}

}  // namespace oba
