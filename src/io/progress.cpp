#include "io/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace sonodem {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const auto t = static_cast<long>(s + 0.5);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

Progress::Progress(bool quiet, double t_end_s, std::int64_t total_steps)
    : quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0), t_end_(t_end_s), total_(total_steps),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

void Progress::update(std::int64_t step, double t_s, std::size_t n, std::size_t n0) {
  if (quiet_) return;
  if (first_step_ < 0) first_step_ = step;
  if (step % 16 != 0 && step != total_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  if (since_last < (tty_ ? 0.5 : 10.0) && step != total_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(step - first_step_) / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - step) / rate : NAN;
  const std::string line = fmt::format("t = {:.4f} / {:g} s  step {} / {}  {:.0f} steps/s  N/N0 = {:.4f}  ETA {}", t_s,
                                       t_end_, step, total_, rate, static_cast<double>(n) / static_cast<double>(n0),
                                       format_duration(eta));
  if (tty_) fmt::print(stderr, "\r{:<100}", line);
  else fmt::print(stderr, "{}\n", line);
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (!quiet_ && tty_ && printed_) fmt::print(stderr, "\n");
}

}  // namespace sonodem
