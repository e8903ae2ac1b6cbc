#include "oba/io/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <string>

namespace oba {
namespace {

std::string errno_text() { return std::strerror(errno); }

// A name no other writer in this process or another one uses at the same time.
std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  tmp += ".tmp." + std::to_string(getpid()) + "." + std::to_string(counter++);
  return tmp;
}

}  // namespace

Result<size_t> write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes) {
  const std::filesystem::path tmp = temporary_name(path);
  // 0666 less the umask: the same permissions as a file made by fopen.
  const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) return Error{"cannot create " + tmp.string() + ": " + errno_text()};

  auto fail = [&](const std::string& what) -> Result<size_t> {
    const std::string message = what + " " + tmp.string() + ": " + errno_text();
    close(fd);
    unlink(tmp.c_str());
    return Error{message};
  };
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;  // Ctrl-C arrived mid-write: carry on, the caller stops after
      return fail("cannot write");
    }
    done += static_cast<size_t>(n);
  }
  // Without fsync a crash after the rename could leave `path` empty on some
  // file systems (the rename reaches the disk before the data).
  if (fsync(fd) != 0) return fail("cannot flush");
  if (close(fd) != 0) {
    const std::string message = "cannot close " + tmp.string() + ": " + errno_text();
    unlink(tmp.c_str());
    return Error{message};
  }
  if (rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string message = "cannot rename " + tmp.string() + " to " + path.string() + ": " + errno_text();
    unlink(tmp.c_str());
    return Error{message};
  }
  return bytes.size();
}

}  // namespace oba
