// Progress of a long run on standard error: a bar redrawn in place with
// frames done, milliseconds per frame and the time left when standard error
// is a terminal; otherwise a plain line every so many frames, for logs, and
// after any frame that ends kLineSeconds or more after the last line (a
// crowded scene's frames can take minutes).
#pragma once

#include <chrono>
#include <cstdio>

namespace oba::cli {

class Progress {
 public:
  static constexpr double kLineSeconds = 30.0;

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
  double last_line_ = 0.0;  // elapsed() at the last plain line
};

}  // namespace oba::cli
