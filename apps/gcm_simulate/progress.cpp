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

Progress::Progress(bool quiet)
    : quiet_(quiet),
      terminal_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

void Progress::message(const std::string& text) {
  if (quiet_) return;
  if (bar_drawn_) std::fputc('\n', stderr);
  bar_drawn_ = false;
  fmt::print(stderr, "gcm-simulate: {}\n", text);
}

void Progress::step(const StepProgress& progress) {
  if (quiet_) return;
  if (first_step_ < 0) first_step_ = progress.step - 1;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int done = progress.step - first_step_;
  const double left = done > 0 ? elapsed / done * (progress.steps - progress.step) : 0.0;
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
  constexpr int kWidth = 24;
  const int filled = progress.steps > 0 ? kWidth * progress.step / progress.steps : kWidth;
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
