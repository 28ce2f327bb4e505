#pragma once
// Progress on stderr: a bar redrawn in place on a terminal, plain lines otherwise.
#include <chrono>
#include <string>

namespace gcm::apps {

struct StepProgress {
  int step = 0;
  int steps = 0;
  double relative_density = 0.0;
  int newton_iterations = 0;
  int nonlocal_iterations = 0;
  int relaxation_iterations = 0;  ///< FIRE iterations (harmonic and Hertz phases)
  double residual = 0.0;          ///< max |net force| / mean contact force
  bool unloaded = false;          ///< converged through the absolute force floor (printed)
  double step_seconds = 0.0;
};

class Progress {
 public:
  /// quiet: print nothing; otherwise a bar when stderr is a terminal, lines when not.
  explicit Progress(bool quiet);
  void message(const std::string& text);
  void step(const StepProgress& progress);
  void finish();

 private:
  bool quiet_;
  bool terminal_;
  bool bar_drawn_ = false;
  std::chrono::steady_clock::time_point start_;
  int first_step_ = -1;
};

}  // namespace gcm::apps
