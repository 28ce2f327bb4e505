#pragma once
// Progress of the per-frame analysis on stderr: a bar redrawn in place on a terminal,
// about twenty plain lines per run otherwise.
#include <string>

#include "gcm/analysis/run_analysis.hpp"

namespace gcm::apps {

class AnalysisProgress {
 public:
  explicit AnalysisProgress(bool quiet);
  /// A line of its own (ends a bar in progress first).
  void message(const std::string& text);
  /// One analysed frame of run `run` (1-based) of `runs`.
  void frame(int run, int runs, const analysis::FrameProgress& progress);
  /// Ends the bar of the current run.
  void finish();

 private:
  bool quiet_;
  bool terminal_;
  bool bar_drawn_ = false;
};

}  // namespace gcm::apps
