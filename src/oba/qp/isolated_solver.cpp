#include "oba/qp/isolated_solver.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

namespace oba::qp {

namespace {

// The child's message: a tag, then for a result its fixed fields and the
// three vectors, for an exception its text.
enum class Tag : char { kResult = 'R', kInvalidArgument = 'I', kError = 'E' };

struct ResultHeader {
  Status status;
  int iterations;
  double objective;
  Residuals residuals;
  Eigen::Index x_size, y_size, z_size;
};

void append(std::string& out, const void* data, std::size_t bytes) {
  out.append(static_cast<const char*>(data), bytes);
}

void append_vector(std::string& out, const Vector& v) {
  append(out, v.data(), sizeof(double) * static_cast<std::size_t>(v.size()));
}

std::string encode(const Result& r) {
  std::string out(1, static_cast<char>(Tag::kResult));
  const ResultHeader h{r.status, r.iterations, r.objective, r.residuals, r.x.size(), r.y.size(), r.z.size()};
  append(out, &h, sizeof h);
  append_vector(out, r.x);
  append_vector(out, r.y);
  append_vector(out, r.z);
  return out;
}

bool write_all(int fd, const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Runs in the child: solve, send, and leave without running the parent's
// exit handlers or flushing its buffers (they would be written twice).
[[noreturn]] void solve_in_child(Solver& inner, const Problem& problem, int fd) {
  std::string message;
  try {
    message = encode(inner.solve(problem));
  } catch (const std::invalid_argument& e) {
    message = std::string(1, static_cast<char>(Tag::kInvalidArgument)) + e.what();
  } catch (const std::exception& e) {
    message = std::string(1, static_cast<char>(Tag::kError)) + e.what();
  } catch (...) {
    message = std::string(1, static_cast<char>(Tag::kError)) + "unknown exception";
  }
  ::_exit(write_all(fd, message) ? 0 : 1);
}

// Reads until the child closes its end; false if the deadline passes or the
// pipe fails first (the child is then killed).
bool read_until_closed(int fd, std::chrono::steady_clock::time_point deadline, std::string& out) {
  char chunk[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1 << 30)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) return false;
    const ssize_t n = ::read(fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) return true;
    out.append(chunk, static_cast<std::size_t>(n));
  }
}

Result failed(const Problem& problem, Status status) {
  Result r;
  r.reset(problem.num_variables(), problem.num_constraints());
  r.status = status;
  return r;
}

// The child's result, or a NumericalFailure if its message is cut short or
// does not fit the problem.
Result decode(const Problem& problem, const std::string& message) {
  const std::string text = message.substr(std::min<std::size_t>(1, message.size()));
  if (!message.empty() && message[0] == static_cast<char>(Tag::kInvalidArgument)) throw std::invalid_argument(text);
  if (!message.empty() && message[0] == static_cast<char>(Tag::kError)) throw std::runtime_error(text);
  ResultHeader h;
  if (message.size() < 1 + sizeof h || message[0] != static_cast<char>(Tag::kResult))
    return failed(problem, Status::NumericalFailure);
  std::memcpy(&h, message.data() + 1, sizeof h);
  const std::size_t doubles = static_cast<std::size_t>(h.x_size + h.y_size + h.z_size);
  if (h.x_size != problem.num_variables() || h.z_size != problem.num_variables() ||
      h.y_size != problem.num_constraints() || message.size() != 1 + sizeof h + sizeof(double) * doubles)
    return failed(problem, Status::NumericalFailure);
  Result r;
  r.status = h.status;
  r.iterations = h.iterations;
  r.objective = h.objective;
  r.residuals = h.residuals;
  // Copied, not mapped: after the one-byte tag the doubles are not aligned.
  const char* data = message.data() + 1 + sizeof h;
  auto read = [&data](Vector& v, Eigen::Index size) {
    v.resize(size);
    std::memcpy(v.data(), data, sizeof(double) * static_cast<std::size_t>(size));
    data += sizeof(double) * static_cast<std::size_t>(size);
  };
  read(r.x, h.x_size);
  read(r.y, h.y_size);
  read(r.z, h.z_size);
  return r;
}

}  // namespace

IsolatedSolver::IsolatedSolver(std::unique_ptr<Solver> inner, double wall_limit_seconds)
    : inner_(std::move(inner)), wall_limit_seconds_(wall_limit_seconds) {
  if (inner_ == nullptr) throw std::invalid_argument("IsolatedSolver: no backend to isolate");
  if (!(wall_limit_seconds_ > 0.0)) throw std::invalid_argument("IsolatedSolver: the wall-clock limit must be positive");
  settings = inner_->settings;
}

void IsolatedSolver::set_warm_start(Eigen::Ref<const Eigen::VectorXd> x, Eigen::Ref<const Eigen::VectorXd> y,
                                    Eigen::Ref<const Eigen::VectorXd> z) {
  inner_->set_warm_start(x, y, z);
}

void IsolatedSolver::solve(const Problem& problem, Result& result) {
  validate(problem);  // a malformed problem throws here, before any fork
  // One child at a time in the whole process: islands solve on several
  // threads (sim/frame_loop.h), and a second child forked while the first
  // runs would inherit the first one's pipe and hold its end-of-file back.
  // Fallbacks are rare, so waiting for one another costs little; the wait
  // does not count against the wall-clock limit.
  static std::mutex one_child;
  const std::lock_guard<std::mutex> lock(one_child);
  inner_->settings = settings;
  const auto start = std::chrono::steady_clock::now();
  int fds[2];
  if (::pipe(fds) != 0) {
    result = failed(problem, Status::NumericalFailure);
    return;
  }
  // The child inherits the C streams' buffers, and a backend that calls
  // exit() (Clp does, after "dual off to infinity") would write them a
  // second time.
  std::fflush(nullptr);
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    result = failed(problem, Status::NumericalFailure);
    return;
  }
  if (child == 0) {
    ::close(fds[0]);
    // What the backend prints is a diagnostic, and must not mix into the
    // caller's own output (JSON, tables) on standard output.
    ::dup2(STDERR_FILENO, STDOUT_FILENO);
    solve_in_child(*inner_, problem, fds[1]);
  }
  ::close(fds[1]);
  std::string message;
  const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(wall_limit_seconds_));
  const bool finished = read_until_closed(fds[0], deadline, message);
  ::close(fds[0]);
  if (!finished) ::kill(child, SIGKILL);
  int wait_status = 0;
  while (::waitpid(child, &wait_status, 0) < 0 && errno == EINTR) {
  }
  const bool exited_cleanly = WIFEXITED(wait_status) && WEXITSTATUS(wait_status) == 0;
  result = !finished       ? failed(problem, Status::IterationLimit)
           : exited_cleanly ? decode(problem, message)
                            : failed(problem, Status::NumericalFailure);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace oba::qp
