#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <string>

namespace oba::cli {
namespace {

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace

Progress::Progress(int total_frames, int every, bool quiet)
    : total_(total_frames),
      every_(every > 0 ? every : std::max(1, total_frames / 20)),
      quiet_(quiet),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(int done) {
  if (quiet_ || done <= 0) return;
  const double t = elapsed();
  const double ms = 1000.0 * t / done;
  const double eta = (total_ - done) * t / done;
  if (terminal_) {
    constexpr int kWidth = 30;
    const int filled = total_ > 0 ? kWidth * done / total_ : kWidth;
    std::fprintf(stderr, "\r[%s%s] %d/%d frames  %.1f ms/frame  ETA %s ", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '-').c_str(), done, total_, ms, clock_text(eta).c_str());
    std::fflush(stderr);
  } else if (done % every_ == 0 || done == total_ || t - last_line_ >= kLineSeconds) {
    std::fprintf(stderr, "frame %d/%d  %.1f ms/frame  ETA %s\n", done, total_, ms, clock_text(eta).c_str());
    last_line_ = t;
  }
}

void Progress::finish(int done) {
  if (quiet_) return;
  if (terminal_) std::fprintf(stderr, "\n");
  const double t = elapsed();
  std::fprintf(stderr, "%d frames in %.2f s (%.1f ms/frame)\n", done, t, done > 0 ? 1000.0 * t / done : 0.0);
}

}  // namespace oba::cli
