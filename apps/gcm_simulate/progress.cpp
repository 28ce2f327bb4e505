#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace gcm::apps {
namespace {

std::string clock_time(double seconds) {
  const auto total = static_cast<long>(seconds + 0.5);
  return total >= 3600 ? fmt::format("{}:{:02}:{:02}", total / 3600, total / 60 % 60, total % 60)
                       : fmt::format("{:02}:{:02}", total / 60, total % 60);
}

}  // namespace

Progress::Progress(bool quiet, double heartbeat)
    : quiet_(quiet),
      terminal_(isatty(STDERR_FILENO) == 1),
      heartbeat_(heartbeat),
      start_(Clock::now()),
      last_report_(start_) {}

void Progress::message(const std::string& text) {
  if (quiet_) return;
  if (bar_drawn_) std::fputc('\n', stderr);
  bar_drawn_ = false;
  fmt::print(stderr, "gcm-simulate: {}\n", text);
}

void Progress::step(const StepProgress& progress) {
  if (quiet_) return;
  if (first_step_ < 0) first_step_ = progress.step - 1;
  last_report_ = Clock::now();
  const double elapsed = std::chrono::duration<double>(last_report_ - start_).count();
  const int done = progress.step - first_step_;
  seconds_per_step_ = done > 0 ? elapsed / done : 0.0;
  const double left = seconds_per_step_ * (progress.steps - progress.step);
  // A packing that carries (almost) no load converges through the absolute force floor:
  // its relative residual (forces over a vanishing mean force) may be large, so say so.
  const std::string residual =
      fmt::format("{:.2e}{}", progress.residual, progress.unloaded ? " (floor)" : "");
  if (!terminal_) {
    fmt::print(stderr,
               "step {}/{} rho {:.4f} newton {} fire {} fixed-point {} residual {} step {:.2f} s "
               "elapsed {} left {}\n",
               progress.step, progress.steps, progress.relative_density, progress.newton_iterations,
               progress.relaxation_iterations, progress.nonlocal_iterations, residual,
               progress.step_seconds, clock_time(elapsed), clock_time(left));
    return;
  }
  draw_bar(progress, progress.step, elapsed, left);
}

void Progress::working(const StepProgress& progress) {
  if (quiet_) return;
  const Clock::time_point now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_report_).count();
  if (since < (terminal_ ? 0.5 : heartbeat_)) return;
  last_report_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // Time left at the mean of the steps done so far, this one included.
  const double left = seconds_per_step_ * (progress.steps - progress.step + 1);
  // The forces in newtons too: below jamming the criterion is the absolute floor, and the
  // relative residual stays near 10 while max |net force| falls by eight decades to it.
  // The mean contact force shows the creep at the jamming point for what it is: the
  // packing shedding its load (six decades in step 41 of the paper's 40,000-sphere run).
  if (!terminal_) {
    fmt::print(stderr,
               "step {}/{} in progress: rho {:.4f} newton {} fire {} fixed-point {} residual "
               "{:.2e} max force {:.2e} N target {:.2e} N mean force {:.2e} N step {:.1f} s "
               "elapsed {}\n",
               progress.step, progress.steps, progress.relative_density, progress.newton_iterations,
               progress.relaxation_iterations, progress.nonlocal_iterations, progress.residual,
               progress.max_net_force, progress.force_threshold, progress.mean_contact_force,
               progress.step_seconds, clock_time(elapsed));
    return;
  }
  draw_bar(progress, progress.step - 1, elapsed, left);
}

void Progress::draw_bar(const StepProgress& progress, int done, double elapsed, double left) {
  constexpr int kWidth = 24;
  const int filled = progress.steps > 0 ? kWidth * done / progress.steps : kWidth;
  const std::string bar = std::string(filled, '#') + std::string(kWidth - filled, '.');
  const std::string short_residual =
      fmt::format("{:.1e}{}", progress.residual, progress.unloaded ? " floor" : "");
  fmt::print(stderr, "\r[{}] {}/{} rho {:.4f} | newton {} fire {} fp {} | res {} | {} left {}  ",
             bar, progress.step, progress.steps, progress.relative_density,
             progress.newton_iterations, progress.relaxation_iterations,
             progress.nonlocal_iterations, short_residual, clock_time(elapsed), clock_time(left));
  std::fflush(stderr);
  bar_drawn_ = true;
}

void Progress::finish() {
  if (!quiet_ && bar_drawn_) std::fputc('\n', stderr);
  bar_drawn_ = false;
}

}  // namespace gcm::apps
