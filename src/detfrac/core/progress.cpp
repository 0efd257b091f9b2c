// progress.cpp — see progress.hpp.
#include "detfrac/core/progress.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace detfrac {

Progress::Progress(std::string label, double t_end_s, double quiet_s)
    : label_(std::move(label)),
      t_end_s_(t_end_s),
      quiet_s_(quiet_s),
      tty_(isatty(STDOUT_FILENO) != 0),
      start_(clock::now()),
      last_print_(start_) {}

void Progress::update(double t_s, std::int64_t step) {
  // Rates from the first call on: a restarted run starts at its checkpoint's time and step.
  if (calls_ == 0) {
    t0_s_ = t_s;
    step0_ = step;
  }
  if ((++calls_ & 63) != 0) return;
  const auto now = clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  if (elapsed < quiet_s_) return;
  const double since = std::chrono::duration<double>(now - last_print_).count();
  // A terminal line is redrawn twice a second; a log line every 30 s is enough to show life in CI.
  if (since < (tty_ ? 0.5 : 30.0) && shown_) return;
  last_print_ = now;
  shown_ = true;
  const double frac = t_end_s_ > 0 ? t_s / t_end_s_ : 0.0;
  const double rate = static_cast<double>(step - step0_) / elapsed;
  const double eta = t_s > t0_s_ ? elapsed * (t_end_s_ - t_s) / (t_s - t0_s_) : 0.0;
  const std::string line = fmt::format("{} {:5.1f}%  t = {:.4g} s  step {}  {:.0f} steps/s  ETA {:.0f} s",
                                       label_, 100 * frac, t_s, step, rate, eta);
  if (tty_) {
    std::fprintf(stdout, "\r%s   ", line.c_str());
    std::fflush(stdout);
  } else {
    spdlog::info("{}", line);
  }
}

void Progress::finish() {
  if (tty_ && shown_) {
    std::fprintf(stdout, "\n");
    std::fflush(stdout);
  }
}

}  // namespace detfrac
