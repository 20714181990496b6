#pragma once
// A progress line on standard error for long runs: simulated time, steps per second, ETA.
// Refreshed in place on a terminal, a plain line every 10 s otherwise, nothing when quiet.
#include <chrono>
#include <cstdint>
#include <string>

namespace sonodem {

class Progress {
 public:
  Progress(bool quiet, double t_end_s, std::int64_t total_steps);
  // Cheap to call every step: looks at the clock only every 16 steps.
  void update(std::int64_t step, double t_s, std::size_t n, std::size_t n0);
  void finish();

 private:
  bool quiet_, tty_;
  double t_end_;
  std::int64_t total_, first_step_ = -1;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

std::string format_duration(double seconds);

}  // namespace sonodem
