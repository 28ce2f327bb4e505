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
  int relaxation_iterations = 0;    ///< FIRE iterations (harmonic and Hertz phases)
  double residual = 0.0;            ///< max |net force| / mean contact force
  double max_net_force = 0.0;       ///< max |net force|, N (in-progress lines)
  double force_threshold = 0.0;     ///< the criterion max |net force| must meet, N
  double mean_contact_force = 0.0;  ///< mean P over active contacts, N (in-progress lines)
  bool unloaded = false;            ///< converged through the absolute force floor (printed)
  double step_seconds = 0.0;
};

class Progress {
 public:
  /// quiet: print nothing; otherwise a bar when stderr is a terminal, lines when not.
  /// heartbeat: seconds between the lines of a step in progress when stderr is not a
  /// terminal (a step at jamming can take an hour); the bar redraws every 0.5 s.
  explicit Progress(bool quiet, double heartbeat = 60.0);
  void message(const std::string& text);
  /// A step done (its frame written).
  void step(const StepProgress& progress);
  /// A step in progress: its counts so far, `step_seconds` since it began. Rate-limited
  /// as above, so the solver may call it as often as it likes.
  void working(const StepProgress& progress);
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  /// The bar filled for `done` steps, the counts of `progress`.
  void draw_bar(const StepProgress& progress, int done, double elapsed, double left);

  bool quiet_;
  bool terminal_;
  double heartbeat_;
  bool bar_drawn_ = false;
  Clock::time_point start_;
  Clock::time_point last_report_;
  int first_step_ = -1;
  double seconds_per_step_ = 0.0;  ///< mean over the steps done in this process
};

}  // namespace gcm::apps
