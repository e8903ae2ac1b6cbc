// Progress of a long run on standard error: a bar redrawn in place with
// frames done, milliseconds per frame and the time left when standard error
// is a terminal; otherwise a plain line every so many frames, for logs.
#pragma once

#include <chrono>
#include <cstdio>

namespace oba::cli {

class Progress {
 public:
  // `every` is the line interval for non-terminals (0: pick from `total`).
  Progress(int total_frames, int every, bool quiet);

  void update(int frames_done);
  // Ends the bar's line (terminal) or prints a summary line.
  void finish(int frames_done);

 private:
  double elapsed() const;

  int total_;
  int every_;
  bool quiet_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace oba::cli
