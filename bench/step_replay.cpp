// gcm-step-replay: repeats one load step of an existing run and reports what the solver
// did, for tuning the equilibrium solver on the steps that matter (the jamming steps of
// a 40,000-sphere run) without rerunning everything before them.
//
//   gcm-step-replay RUN_DIR STEP [--threads N] [--repeat K] [--heartbeat S]
//                   [--to-density RHO] [--coupled-tangent on|off] [--neighbour-skin S]
//                   [--strategy fire_newton|preconditioned_lbfgs] [--preconditioner NAME]
//                   [--lbfgs-largest-move R] [--preconditioner-shift X]
//
// Reads the run's resolved config and frame STEP - 1, solves step STEP to the punch
// position frame STEP has in run.json (or, when the run stopped before it, the one the
// config's schedule gives; with --to-density, the one of relative density RHO, for
// trying another schedule from the same frame), and prints the equilibrium summary:
// Newton, CG, FIRE and fixed-point iterations, residual, seconds and a digest of the
// result's bits (an A/B of two builds that should agree compares digests). --repeat K
// solves it K times and prints the median time. --heartbeat S prints a line to stderr every S
// seconds while a solve runs (a step at jamming can take an hour). Exit status 0 when
// the step converged, 1 when not, 2 on bad input. --coupled-tangent overrides the run's
// solver.coupled_tangent (the A/B of the nonlocal Newton model), --neighbour-skin its
// solver.neighbour_skin (radii, in (0, 2]: the A/B of the skin on the same input),
// --strategy, --preconditioner (cholesky, incomplete_cholesky, block_jacobi),
// --lbfgs-largest-move and --preconditioner-shift (both in (0, 2]) the run's settings of
// those names.
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "gcm/core/error.hpp"
#include "gcm/core/packing.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_manifest.hpp"
#include "gcm/solver/compaction.hpp"

namespace {

int parse_count(std::string_view text, std::string_view what) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || value < 0) {
    throw gcm::InputError(fmt::format("{}: expected a whole number >= 0, got '{}'", what, text));
  }
  return value;
}

// A number in (0, 2] for `option` (what it is: `meaning`).
double parse_in_range(std::string_view text, std::string_view option, std::string_view meaning) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || !(value > 0.0 && value <= 2.0)) {
    throw gcm::InputError(
        fmt::format("{}: expected {} in (0, 2], got '{}'", option, meaning, text));
  }
  return value;
}

// FNV-1a over the bits of the equilibrium positions, the contact forces and the punch
// and wall forces: two builds or options that give the same digest gave the same bits.
std::uint64_t digest(const gcm::Frame& frame, const gcm::solver::StepReport& report) {
  std::uint64_t hash = 14695981039346656037ull;
  auto add = [&](const double* values, std::size_t count) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(values);
    for (std::size_t k = 0; k < count * sizeof(double); ++k) {
      hash = (hash ^ bytes[k]) * 1099511628211ull;
    }
  };
  add(frame.packing.positions.data(), static_cast<std::size_t>(frame.packing.positions.size()));
  add(frame.contacts.force.data(), frame.contacts.force.size());
  const double sums[] = {report.upper_punch_force, report.lower_punch_force, report.die_wall_force};
  add(sums, 3);
  return hash;
}

int run(int argc, char** argv) {
  std::vector<std::string_view> positional;
  int threads = 1, repeat = 1, heartbeat = 0;
  double to_density = 0.0;                   // 0: the run's own step
  int coupled_tangent = -1;                  // -1: the run's own setting
  double skin = -1.0;                        // < 0: the run's own
  std::string strategy, preconditioner;      // empty: the run's own
  double largest_move = -1.0, shift = -1.0;  // < 0: the run's own
  for (int k = 1; k < argc; ++k) {
    const std::string_view arg = argv[k];
    if (arg == "--to-density" && k + 1 < argc) {
      to_density = parse_in_range(argv[++k], arg, "a relative density");
    } else if (arg == "--neighbour-skin" && k + 1 < argc) {
      skin = parse_in_range(argv[++k], arg, "a skin in radii");
    } else if (arg == "--strategy" && k + 1 < argc) {
      strategy = argv[++k];
    } else if (arg == "--preconditioner" && k + 1 < argc) {
      preconditioner = argv[++k];
    } else if (arg == "--lbfgs-largest-move" && k + 1 < argc) {
      largest_move = parse_in_range(argv[++k], arg, "a move in radii");
    } else if (arg == "--preconditioner-shift" && k + 1 < argc) {
      shift = parse_in_range(argv[++k], arg, "a relative shift");
    } else if (arg == "--coupled-tangent" && k + 1 < argc) {
      const std::string_view value = argv[++k];
      if (value != "on" && value != "off") {
        throw gcm::InputError(
            fmt::format("--coupled-tangent: expected on or off, got '{}'", value));
      }
      coupled_tangent = value == "on" ? 1 : 0;
    } else if ((arg == "--threads" || arg == "--repeat" || arg == "--heartbeat") && k + 1 < argc) {
      (arg == "--threads"  ? threads
       : arg == "--repeat" ? repeat
                           : heartbeat) = parse_count(argv[++k], arg);
    } else if (arg.starts_with("--")) {
      throw gcm::InputError(fmt::format("unknown option '{}'", arg));
    } else {
      positional.push_back(arg);
    }
  }
  if (positional.size() != 2 || repeat < 1) {
    throw gcm::InputError(
        "usage: gcm-step-replay RUN_DIR STEP [--threads N] [--repeat K] [--heartbeat S] "
        "[--to-density RHO] [--coupled-tangent on|off] [--neighbour-skin S] "
        "[--strategy fire_newton|preconditioned_lbfgs] [--preconditioner NAME] "
        "[--lbfgs-largest-move R] [--preconditioner-shift X]");
  }
  const std::filesystem::path dir{std::string(positional[0])};
  const int step = parse_count(positional[1], "STEP");
  const gcm::io::RunManifest manifest = gcm::io::read_run(dir);
  const gcm::SimulationConfig& config = manifest.config;
  if (step < 1) throw gcm::InputError("STEP must be >= 1 (step 0 is the bed)");

  const gcm::Frame previous = gcm::io::read_frame(gcm::io::frame_path(dir, step - 1));
  double z_upper = 0.0;
  const auto record = std::find_if(manifest.frames.begin(), manifest.frames.end(),
                                   [&](const gcm::io::FrameRecord& r) { return r.step == step; });
  if (to_density > 0.0) {
    const double from_density = gcm::relative_density(previous.packing, previous.die);
    if (!(to_density > from_density)) {
      throw gcm::InputError(fmt::format("--to-density {} is not above frame {}'s density {:.6f}",
                                        to_density, step - 1, from_density));
    }
    z_upper =
        previous.die.z_lower + gcm::height_for_density(previous.packing, previous.die, to_density);
  } else if (record != manifest.frames.end()) {
    z_upper = record->z_upper;
  } else {
    const gcm::Frame bed = gcm::io::read_frame(gcm::io::frame_path(dir, 0));
    const std::vector<double> heights =
        gcm::solver::punch_schedule(bed.packing, bed.die, config.compaction);
    if (step >= static_cast<int>(heights.size())) {
      throw gcm::InputError(fmt::format("the schedule has {} steps", heights.size() - 1));
    }
    z_upper = heights[step];
  }

  std::vector<gcm::Material> materials;
  for (const auto& entry : config.particles.materials) materials.push_back(entry.material);
  const auto law = gcm::solver::make_contact_law(config.law);
  gcm::EquilibriumOptions options = config.solver;
  options.threads = threads;
  if (coupled_tangent >= 0) options.coupled_tangent = coupled_tangent == 1;
  if (skin >= 0.0) options.neighbour_skin = skin;
  if (!strategy.empty()) options.strategy = gcm::equilibrium_strategy_from_string(strategy);
  if (!preconditioner.empty())
    options.preconditioner = gcm::preconditioner_from_string(preconditioner);
  if (largest_move > 0.0) options.lbfgs_largest_move = largest_move;
  if (shift > 0.0) options.preconditioner_shift = shift;
  omp_set_num_threads(threads > 0 ? threads : omp_get_num_procs());

  std::vector<double> seconds;
  bool converged = false;
  for (int k = 0; k < repeat; ++k) {
    gcm::Frame next;
    gcm::solver::StepReport report;
    const auto start = std::chrono::steady_clock::now();
    double next_line = heartbeat;
    const auto progress = [&](const gcm::solver::EquilibriumSummary& so_far) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (heartbeat == 0 || elapsed < next_line) return;
      next_line = elapsed + heartbeat;
      fmt::print(stderr,
                 "step {} in progress: Newton {} CG {} FIRE {} residual {:.3g} max force {:.3e} N "
                 "target {:.3e} N mean force {:.3e} N | {:.0f} s\n",
                 step, so_far.iterations, so_far.linear_iterations, so_far.relaxation_iterations,
                 so_far.residual, so_far.max_net_force, so_far.force_threshold,
                 so_far.mean_contact_force, elapsed);
    };
    converged = gcm::solver::compaction_step(previous, materials, z_upper, *law, config.compaction,
                                             options, next, report, progress);
    const gcm::solver::EquilibriumSummary& s = report.equilibrium;
    seconds.push_back(report.seconds);
    fmt::print(
        "step {} rho {:.4f} -> {:.4f}: {} | start {} | substeps {} | evaluations {} | Newton {} "
        "({} "
        "rejected) CG {} factorisations {} | FIRE {} in {} phases | fixed point {} | rebuilds "
        "{} | linear {:.2f} s nonlocal {:.2f} s | residual {:.2e} | {:.2f} s | digest {:016x}\n",
        step, previous.relative_density, next.relative_density, to_string(s.termination),
        report.started_unloaded ? "unloaded" : "loaded", report.substeps, s.force_evaluations,
        s.iterations, s.rejected_steps, s.linear_iterations, s.factorizations,
        s.relaxation_iterations, s.relaxation_phases, s.nonlocal_iterations, s.neighbour_rebuilds,
        s.seconds_linear, s.seconds_nonlocal, s.residual, report.seconds, digest(next, report));
  }
  std::nth_element(seconds.begin(), seconds.begin() + repeat / 2, seconds.end());
  if (repeat > 1) fmt::print("median {:.3f} s over {} solves\n", seconds[repeat / 2], repeat);
  return converged ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& error) {  // bad input, unreadable run or frame
    fmt::print(stderr, "gcm-step-replay: {}\n", error.what());
    return 2;
  }
}
