// progress.hpp — progress of a long run: a live line (percent, simulated time, steps/s, ETA) on a
// terminal, occasional log lines otherwise (CI logs, redirected output). Silent for the first few
// seconds so short runs stay quiet.
#pragma once
#include <chrono>
#include <cstdint>
#include <string>

namespace detfrac {

class Progress {
 public:
  Progress(std::string label, double t_end_s, double quiet_s = 3.0);
  // Call every step; cheap (one clock read every 64 calls).
  void update(double t_s, std::int64_t step);
  void finish();

 private:
  using clock = std::chrono::steady_clock;
  std::string label_;
  double t_end_s_, quiet_s_;
  bool tty_;
  bool shown_ = false;
  clock::time_point start_, last_print_;
  std::int64_t calls_ = 0;
  double t0_s_ = 0;  // time and step at the first call
  std::int64_t step0_ = 0;
};

}  // namespace detfrac
