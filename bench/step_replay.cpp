// gcm-step-replay: repeats one load step of an existing run and reports what the solver
// did, for tuning the equilibrium solver on the steps that matter (the jamming steps of
// a 40,000-sphere run) without rerunning everything before them. `--help` lists the options.

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "cli/number_option.hpp"
#include "cli/program.hpp"
#include "gcm/core/error.hpp"
#include "gcm/core/packing.hpp"
#include "gcm/io/config_io.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_manifest.hpp"
#include "gcm/solver/compaction.hpp"
#include "wait_policy.hpp"

namespace {

constexpr std::string_view kSynopsis =
    R"(usage: gcm-step-replay RUN_DIR STEP [options]

Reads the run's resolved config and frame STEP - 1, solves step STEP to the punch
position frame STEP has in run.json (or, when the run stopped before it, the one the
config's schedule gives; with --to-density, the one of relative density RHO, for
trying another schedule from the same frame), and prints the equilibrium summary:
force evaluations, Newton, CG, FIRE and fixed-point iterations, residual, seconds and
a digest of the result's bits (an A/B of two builds that should agree compares
digests). Exit status 0 when the step converged, 1 when not, 2 on bad input.
)";

constexpr std::string_view kEpilogue =
    R"(--set overrides any key of the run's config as its JSON path, e.g. --set
solver.relaxation_target=1e-2 or --set solver.strategy=preconditioned_lbfgs; the value
is read as JSON (a number, true/false) or else taken as a string, and the config is
validated again. The named options above are shortcuts for solver keys.
)";

gcm::cli::CommandLine replay_command_line() {
  return {.program = "gcm-step-replay",
          .synopsis = kSynopsis,
          .options = {{"--threads", "N", "threads of the solve (default 1)"},
                      {"--repeat", "K", "solve K times and print the median time (default 1)"},
                      {"--heartbeat", "S",
                       "a line to stderr every S seconds while a solve runs\n"
                       "(a step at jamming can take an hour)"},
                      {"--to-density", "RHO", "solve to relative density RHO in (0, 2]"},
                      {"--set", "KEY=VALUE", "override a config key (repeatable, below)"},
                      {"--coupled-tangent", "on|off", "solver.coupled_tangent"},
                      {"--neighbour-skin", "S", "solver.neighbour_skin, radii in (0, 2]"},
                      {"--strategy", "NAME", "solver.strategy (fire_newton, preconditioned_lbfgs)"},
                      {"--preconditioner", "NAME",
                       "solver.preconditioner (cholesky, incomplete_cholesky,\nblock_jacobi)"},
                      {"--lbfgs-largest-move", "R", "solver.lbfgs_largest_move in (0, 2]"},
                      {"--preconditioner-shift", "X", "solver.preconditioner_shift in (0, 2]"}},
          .epilogue = kEpilogue,
          .help_column = 28,
          .most_positionals = 2};
}

// The run's config with the --set overrides (and the shortcuts, as --set would give them)
// applied and validated again by the config reader.
gcm::SimulationConfig overridden(const gcm::SimulationConfig& config,
                                 const std::vector<std::pair<std::string, std::string>>& sets) {
  if (sets.empty()) return config;
  nlohmann::json json = nlohmann::json::parse(gcm::io::config_to_json(config));
  for (const auto& [key, text] : sets) {
    nlohmann::json* node = &json;
    std::string_view rest = key;
    while (true) {
      const std::size_t dot = rest.find('.');
      const std::string part(rest.substr(0, dot));
      if (part.empty()) throw gcm::cli::UsageError(fmt::format("--set: bad key '{}'", key));
      if (dot == std::string_view::npos) {
        (*node)[part] =
            nlohmann::json::accept(text) ? nlohmann::json::parse(text) : nlohmann::json(text);
        break;
      }
      node = &(*node)[part];
      if (!node->is_object() && !node->is_null()) {
        throw gcm::cli::UsageError(fmt::format("--set: '{}' is not an object", part));
      }
      rest.remove_prefix(dot + 1);
    }
  }
  return gcm::io::parse_config(json.dump(), std::filesystem::current_path(), "--set");
}

// The shortcut options as --set pairs, in the order given, then the --set ones.
std::vector<std::pair<std::string, std::string>> overrides(const gcm::cli::Arguments& given) {
  static const std::pair<std::string_view, std::string_view> kShortcuts[] = {
      {"--coupled-tangent", "solver.coupled_tangent"},
      {"--neighbour-skin", "solver.neighbour_skin"},
      {"--strategy", "solver.strategy"},
      {"--preconditioner", "solver.preconditioner"},
      {"--lbfgs-largest-move", "solver.lbfgs_largest_move"},
      {"--preconditioner-shift", "solver.preconditioner_shift"}};
  std::vector<std::pair<std::string, std::string>> sets;
  for (const auto& [name, value] : given.given()) {
    if (name == "--set") {
      const std::size_t equals = value.find('=');
      if (equals == std::string::npos || equals == 0) {
        throw gcm::cli::UsageError(fmt::format("--set: expected KEY=VALUE, got '{}'", value));
      }
      sets.emplace_back(value.substr(0, equals), value.substr(equals + 1));
      continue;
    }
    for (const auto& [option, key] : kShortcuts) {
      if (name != option) continue;
      std::string json = value;
      if (option == "--coupled-tangent") {
        if (value != "on" && value != "off") {
          throw gcm::cli::UsageError(
              fmt::format("--coupled-tangent: expected on or off, got '{}'", value));
        }
        json = value == "on" ? "true" : "false";
      } else if (option == "--neighbour-skin" || option == "--lbfgs-largest-move" ||
                 option == "--preconditioner-shift") {
        gcm::cli::parse_number<double>(option, value, 1e-300, 2.0, "a number in (0, 2]");
      }
      sets.emplace_back(key, json);
    }
  }
  return sets;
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

int replay(const gcm::cli::Arguments& given) {
  if (given.positionals().size() != 2) {
    throw gcm::cli::UsageError("expected RUN_DIR and STEP");
  }
  auto count = [&](std::string_view option, int fallback, int low) {
    const std::optional<std::string> text = given.value(option);
    return text ? gcm::cli::parse_number<int>(option, *text, low, 1 << 30,
                                              fmt::format("a whole number >= {}", low))
                : fallback;
  };
  const int threads = count("--threads", 1, 0), repeat = count("--repeat", 1, 1),
            heartbeat = count("--heartbeat", 0, 0);
  const std::optional<std::string> density_text = given.value("--to-density");
  const double to_density =  // 0: the run's own step
      density_text ? gcm::cli::parse_number<double>("--to-density", *density_text, 1e-300, 2.0,
                                                    "a relative density in (0, 2]")
                   : 0.0;
  const std::filesystem::path dir{given.positionals()[0]};
  const int step = gcm::cli::parse_number<int>("STEP", given.positionals()[1], 1, 1 << 30,
                                               "a step >= 1 (step 0 is the bed)");
  const gcm::io::RunManifest manifest = gcm::io::read_run(dir);
  const gcm::SimulationConfig config = overridden(manifest.config, overrides(given));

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
  gcm::apps::use_passive_wait_policy(argv);
  static const gcm::cli::CommandLine command_line = replay_command_line();
  return gcm::cli::run_program(command_line, argc, argv, replay);
}
