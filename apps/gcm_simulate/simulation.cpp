#include "simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bed.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/config_io.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_directory.hpp"
#include "gcm/io/vtk_reconcile.hpp"
#include "gcm/io/vtk_writer.hpp"
#include "gcm/solver/compaction.hpp"
#include "gcm/solver/contact_law.hpp"
#include "gcm/solver/stop_request.hpp"

namespace gcm::apps {
namespace {

namespace fs = std::filesystem;

std::vector<Material> materials_of(const SimulationConfig& config) {
  std::vector<Material> materials;
  for (const auto& entry : config.particles.materials) materials.push_back(entry.material);
  return materials;
}

// The resolved settings in which `config` differs from the run's `recorded` one, as
// "solver.coupled_tangent (run false, config true)"; empty when a resume may go on. Thread
// counts change no result (reductions are deterministic), so a run may be resumed with
// another --threads.
std::vector<std::string> physics_differences(SimulationConfig recorded, SimulationConfig config) {
  recorded.solver.threads = config.solver.threads = 0;
  const auto before = nlohmann::json::parse(io::config_to_json(recorded));
  const auto after = nlohmann::json::parse(io::config_to_json(config));
  std::vector<std::string> differences;
  for (const auto& change : nlohmann::json::diff(before, after)) {
    const nlohmann::json::json_pointer where(change.at("path").get<std::string>());
    std::string key = where.to_string().substr(1);
    std::replace(key.begin(), key.end(), '/', '.');
    auto value = [&](const nlohmann::json& json) {
      return json.contains(where) ? json.at(where).dump() : std::string("absent");
    };
    differences.push_back(fmt::format("{} (run {}, config {})", key, value(before), value(after)));
  }
  return differences;
}

/// Commits `frame` to the run and, with output.vtk, writes its ParaView files and
/// rewrites the series. The frame comes first: VTK files are derived data, which
/// --resume can always rebuild from the frames (io::reconcile_vtk). Errors name the
/// step. A failed commit leaves no partial frame under its final name (write_frame is
/// atomic); when only run.json could not be rewritten, the complete but unlisted frame
/// file stays, and --resume removes it as after a kill.
void record_frame(io::RunDirectory& run, const Frame& frame, const io::FrameStatistics& statistics,
                  bool vtk, const std::vector<Material>& materials) {
  try {
    run.commit_frame(frame, statistics);
  } catch (const IoError& error) {
    throw IoError(fmt::format("frame of step {} not saved: {}", frame.step, error.what()));
  }
  if (!vtk) return;
  try {
    io::append_vtk_frame(run, frame, materials);
  } catch (const IoError& error) {
    throw IoError(fmt::format("VTK files of step {} not saved: {}", frame.step, error.what()));
  }
}

/// A key of the resolved law section as written, for a warning that names it.
std::string law_key(const LawConfig& law, std::string_view key) {
  const LawValue* value = law.find(key);
  return value != nullptr ? describe(*value) : "(not a key of law '" + law.type + "')";
}

/// Marks the run failed with `reason` as far as the file system allows: "" when run.json
/// now says so, otherwise why it could not be rewritten (a full disk, say).
// Warnings of the steps that reach the nonlocal law's validated limits.
void warn_about_law_limits(int step, const solver::StepReport& report, const LawConfig& law,
                           double mean_radius, Progress& progress) {
  // docs/physics.md §3.4 ("which pairs"): a pair that becomes active at the cut-off must be
  // reported; its force depends on the neighbour skin.
  if (report.reach.beyond_reach > 0) {
    progress.message(fmt::format(
        "warning: step {}: {} active contacts have gaps beyond the nonlocal reach "
        "(law.near_gap = {} R; deepest closed gap {:.3g} R): their forces depend on the "
        "neighbour skin; rerun with a larger law.near_gap",
        step, report.reach.beyond_reach, law_key(law, "near_gap"),
        report.reach.deepest_gap / mean_radius));
  }
  if (report.clamped_angles > 0) {
    progress.message(fmt::format(
        "warning: step {}: {} nonlocal compliance entries (two per pair of contacts) have "
        "sin(theta/2) below "
        "law.min_half_angle_sine = {} and were clamped (contacts nearly on top of each "
        "other: deformations beyond the law's validated range)",
        step, report.clamped_angles, law_key(law, "min_half_angle_sine")));
  }
}

// What run.json records of a step's solve.
io::FrameStatistics frame_statistics(const solver::StepReport& report) {
  const solver::EquilibriumSummary& equilibrium = report.equilibrium;
  return io::FrameStatistics{.iterations = equilibrium.iterations,
                             .nonlocal_iterations = equilibrium.nonlocal_iterations,
                             .linear_iterations = equilibrium.linear_iterations,
                             .relaxation_iterations = equilibrium.relaxation_iterations,
                             .beyond_reach_contacts = report.reach.beyond_reach,
                             .deepest_closed_gap = report.reach.deepest_gap,
                             .clamped_angles = report.clamped_angles,
                             .seconds = report.seconds};
}

std::string mark_failed(io::RunDirectory& run, const std::string& reason) {
  try {
    run.set_status(io::RunStatus::failed, reason);
    return {};
  } catch (const std::exception& error) {
    return error.what();
  }
}

}  // namespace

int run_simulation(const SimulationRequest& request, Progress& progress) {
  SimulationConfig config = request.config;
  if (request.threads > 0) config.solver.threads = request.threads;
  if (config.solver.threads > 0) omp_set_num_threads(config.solver.threads);
  const int threads = omp_get_max_threads();
  // The law reads its own keys; run.json records them resolved, which a --resume compares.
  config.law = solver::resolved(config.law);
  const auto law = solver::make_contact_law(config.law);
  const std::vector<Material> materials = materials_of(config);
  const bool vtk = config.output.vtk;

  std::optional<io::RunDirectory> run;
  std::optional<Bed> bed;
  const bool resuming = request.resume && fs::exists(io::run_file(request.out));
  if (resuming) {
    // Compared before RunDirectory::resume, which tidies the directory and rewrites
    // run.json: a refused --resume leaves the run as it was. (The config in run.json never
    // changes once written, so reading it without the lock is safe.)
    if (const auto differences = physics_differences(io::read_run(request.out).config, config);
        !differences.empty()) {
      throw InputError(fmt::format(
          "--resume: the config differs from the one in {}: {}; set these as the run has them "
          "to continue it (a default may have changed since it started), or start a new run",
          io::run_file(request.out).string(), fmt::join(differences, ", ")));
    }
    io::ResumedRun resumed = io::RunDirectory::resume(request.out);
    for (const auto& line : resumed.report.dropped) progress.message("dropped " + line);
    for (const auto& file : resumed.report.removed) {
      progress.message("removed stray file " + file.string());
    }
    if (resumed.report.complete) {
      progress.message("the run is already complete");
      return 0;
    }
    run.emplace(std::move(resumed.run));
  } else if (fs::exists(io::run_file(request.out))) {
    // RunDirectory::create checks this again under the lock; checked here too so that no
    // bed is built for a run that will be refused.
    throw InputError(request.out.string() +
                     ": already holds a run (run.json); continue it with --resume or choose "
                     "another output directory");
  }
  if (!run || !run->last_step()) {
    // The bed and the schedule are checked before the run directory is created: bad input
    // (a malformed packing, a final density below the bed's) leaves nothing behind.
    bed = make_bed(config);
    static_cast<void>(solver::punch_schedule(bed->packing, bed->die, config.compaction));
    if (!run) {
      run.emplace(io::RunDirectory::create(
          request.out, config,
          io::current_provenance(threads,
                                 config.bed.method == BedMethod::ballistic ? config.bed.seed : 0),
          law->traits()));
    }
  }

  // From here on the run directory exists: whatever stops the run is recorded in it.
  try {
    std::optional<Frame> current;
    Die bed_die;
    if (resuming && vtk) {
      io::reconcile_vtk(*run, materials, [&](const std::string& text) { progress.message(text); });
    }
    if (const auto last = run->last_step()) {
      current = io::read_frame(io::frame_path(request.out, *last));
      const io::FrameRecord& first = run->manifest().frames.front();
      bed_die = Die{
          .radius = 0.5 * config.die.diameter, .z_lower = first.z_lower, .z_upper = first.z_upper};
      progress.message(fmt::format("resuming after step {}", *last));
    } else {
      progress.message(bed->summary);
      bed_die = bed->die;
      current = solver::initial_frame(bed->packing, bed->die, *law, config.solver);
      record_frame(*run, *current, io::FrameStatistics{}, vtk, materials);
    }

    Packing packing = current->packing;
    packing.materials = materials;
    const std::vector<double> heights = solver::punch_schedule(packing, bed_die, config.compaction);
    const int steps = static_cast<int>(heights.size()) - 1;
    // A stop request (SIGINT, SIGTERM) ends the run between frames or inside a solve;
    // either way the frames written so far are complete and --resume continues.
    auto interrupted = [&](int last_complete) {
      const std::string reason = fmt::format(
          "interrupted by a signal (SIGINT or SIGTERM); frames up to step {} are complete, "
          "--resume continues the run",
          last_complete);
      run->set_status(io::RunStatus::failed, reason);
      progress.finish();
      progress.message(reason);
      return 1;
    };
    for (int step = current->step + 1; step <= steps; ++step) {
      if (solver::stop_requested()) return interrupted(current->step);
      Frame next;
      solver::StepReport report;
      Die target = current->die;
      target.z_upper = heights[step];
      const double target_density = relative_density(packing, target);
      // Steps at jamming can take an hour: the bar (or a line per heartbeat) keeps moving.
      const auto step_start = std::chrono::steady_clock::now();
      const auto working = [&](const solver::EquilibriumSummary& so_far) {
        progress.working(StepProgress{
            .step = step,
            .steps = steps,
            .relative_density = target_density,
            .newton_iterations = so_far.iterations,
            .nonlocal_iterations = so_far.nonlocal_iterations,
            .relaxation_iterations = so_far.relaxation_iterations,
            .residual = so_far.residual,
            .max_net_force = so_far.max_net_force,
            .force_threshold = so_far.force_threshold,
            .mean_contact_force = so_far.mean_contact_force,
            .step_seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start)
                    .count()});
      };
      const bool ok =
          solver::compaction_step(*current, materials, heights[step], *law, config.compaction,
                                  config.solver, next, report, working);
      const solver::EquilibriumSummary& equilibrium = report.equilibrium;
      if (!ok && equilibrium.termination == solver::Termination::interrupted) {
        return interrupted(current->step);
      }
      if (!ok) {
        const std::string reason = fmt::format(
            "step {} failed after {} bisections: {} ({})", step, config.compaction.max_bisections,
            equilibrium.message, to_string(equilibrium.termination));
        run->set_status(io::RunStatus::failed, reason);
        progress.message(reason);
        return 1;
      }
      warn_about_law_limits(step, report, config.law, packing.radii.mean(), progress);
      if (step % config.output.every == 0 || step == steps) {
        record_frame(*run, next, frame_statistics(report), vtk, materials);
      }
      progress.step(StepProgress{.step = step,
                                 .steps = steps,
                                 .relative_density = next.relative_density,
                                 .newton_iterations = equilibrium.iterations,
                                 .nonlocal_iterations = equilibrium.nonlocal_iterations,
                                 .relaxation_iterations = equilibrium.relaxation_iterations,
                                 .residual = equilibrium.residual,
                                 .unloaded = equilibrium.floor_criterion,
                                 .step_seconds = report.seconds});
      current = std::move(next);
    }
    progress.finish();
    run->set_status(io::RunStatus::complete);
    progress.message(fmt::format("complete: {} steps in {}", steps, request.out.string()));
    return 0;
  } catch (const std::exception& error) {
    // A run stopped by an error (an unwritable frame, a full disk) says so in run.json,
    // status "failed" with the message, unless the same error keeps run.json from being
    // rewritten; the message tells which. The error keeps its kind (exit status 2 for
    // bad input, 1 otherwise).
    progress.finish();
    const bool io_error = dynamic_cast<const IoError*>(&error) != nullptr;
    const std::string unrecorded = mark_failed(*run, error.what());
    const std::string message =
        !unrecorded.empty()
            ? fmt::format("{} (run.json could not be marked failed: {})", error.what(), unrecorded)
        : io_error ? fmt::format(
                         "{} (run.json marks the run failed; once there is room or access "
                         "again, --resume continues it)",
                         error.what())
                   : fmt::format("{} (run.json marks the run failed)", error.what());
    if (dynamic_cast<const InputError*>(&error) != nullptr) throw InputError(message);
    if (io_error) throw IoError(message);
    throw std::runtime_error(message);
  }
}

}  // namespace gcm::apps
