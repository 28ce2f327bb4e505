#include "progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace gcm::apps {

AnalysisProgress::AnalysisProgress(bool quiet) : quiet_(quiet), terminal_(::isatty(2) == 1) {}

void AnalysisProgress::message(const std::string& text) {
  if (quiet_) return;
  finish();
  fmt::print(stderr, "{}\n", text);
}

void AnalysisProgress::frame(int run, int runs, const analysis::FrameProgress& p) {
  if (quiet_) return;
  const double left =
      p.done > 0 ? p.elapsed_seconds * (p.total - p.done) / static_cast<double>(p.done) : 0.0;
  const std::string status = fmt::format(
      "run {}/{} frame {}/{} step {} rho {:.4f} residual {:.2g}{} {:.0f} s, {:.0f} s left", run,
      runs, p.done, p.total, p.step, p.relative_density, p.residual,
      p.converged ? "" : " (unconverged)", p.elapsed_seconds, left);
  if (terminal_) {
    constexpr int kWidth = 24;
    const int filled = p.total > 0 ? kWidth * p.done / p.total : kWidth;
    fmt::print(stderr, "\r[{:<{}}] {}\x1b[K", std::string(static_cast<std::size_t>(filled), '#'),
               kWidth, status);
    std::fflush(stderr);
    bar_drawn_ = true;
    return;
  }
  const int every = std::max(1, p.total / 20);
  if (p.done % every == 0 || p.done == p.total) fmt::print(stderr, "{}\n", status);
}

void AnalysisProgress::finish() {
  if (bar_drawn_) fmt::print(stderr, "\n");
  bar_drawn_ = false;
}

}  // namespace gcm::apps
