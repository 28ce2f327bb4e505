#include "simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <optional>

#include "bed.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/config_io.hpp"
#include "gcm/io/frame_io.hpp"
#include "gcm/io/run_directory.hpp"
#include "gcm/solver/compaction.hpp"
#include "gcm/solver/contact_law.hpp"

namespace gcm::apps {
namespace {

std::vector<Material> materials_of(const SimulationConfig& config) {
  std::vector<Material> materials;
  for (const auto& entry : config.particles.materials) materials.push_back(entry.material);
  return materials;
}

// Thread counts change no result (reductions are deterministic), so a run may be
// resumed with another --threads.
bool same_physics(SimulationConfig a, SimulationConfig b) {
  a.solver.threads = b.solver.threads = 0;
  return io::config_to_json(a) == io::config_to_json(b);
}

}  // namespace

int run_simulation(const SimulationRequest& request, Progress& progress) {
  SimulationConfig config = request.config;
  if (request.threads > 0) config.solver.threads = request.threads;
  if (config.solver.threads > 0) omp_set_num_threads(config.solver.threads);
  const int threads = omp_get_max_threads();
  const auto law = solver::make_contact_law(to_string(config.law.type), config.law.nonlocal);
  const std::vector<Material> materials = materials_of(config);

  std::optional<io::RunDirectory> run;
  std::optional<Frame> current;
  Die bed_die;
  const bool resuming = request.resume && std::filesystem::exists(io::run_file(request.out));
  if (resuming) {
    // Compared before RunDirectory::resume, which tidies the directory and rewrites
    // run.json: a refused --resume leaves the run as it was. (The config in run.json never
    // changes once written, so reading it without the lock is safe.)
    if (!same_physics(io::read_run(request.out).config, config)) {
      throw InputError(fmt::format("--resume: the config differs from the one in {}",
                                   io::run_file(request.out).string()));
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
    if (const auto last = run->last_step()) {
      current = io::read_frame(io::frame_path(request.out, *last));
      const io::FrameRecord& first = run->manifest().frames.front();
      bed_die = Die{
          .radius = 0.5 * config.die.diameter, .z_lower = first.z_lower, .z_upper = first.z_upper};
      progress.message(fmt::format("resuming after step {}", *last));
    }
  } else if (std::filesystem::exists(io::run_file(request.out))) {
    // RunDirectory::create checks this again under the lock; checked here too so that no
    // bed is built for a run that will be refused.
    throw InputError(request.out.string() +
                     ": already holds a run (run.json); continue it with --resume or choose "
                     "another output directory");
  }

  if (!current) {
    // The bed and the schedule are checked before the run directory is created: bad input
    // (a malformed packing, a final density below the bed's) leaves nothing behind.
    const Bed bed = make_bed(config);
    static_cast<void>(solver::punch_schedule(bed.packing, bed.die, config.compaction));
    if (!run) {
      run.emplace(io::RunDirectory::create(
          request.out, config,
          io::current_provenance(threads,
                                 config.bed.method == BedMethod::ballistic ? config.bed.seed : 0)));
    }
    progress.message(bed.summary);
    bed_die = bed.die;
    current = solver::initial_frame(bed.packing, bed.die, *law, config.solver);
    run->commit_frame(*current, io::FrameStatistics{});
  }

  Packing packing = current->packing;
  packing.materials = materials;
  const std::vector<double> heights = solver::punch_schedule(packing, bed_die, config.compaction);
  const int steps = static_cast<int>(heights.size()) - 1;
  for (int step = current->step + 1; step <= steps; ++step) {
    Frame next;
    solver::StepReport report;
    const bool ok = solver::compaction_step(*current, materials, heights[step], *law,
                                            config.compaction, config.solver, next, report);
    const solver::EquilibriumSummary& equilibrium = report.equilibrium;
    if (!ok) {
      const std::string reason = fmt::format("step {} failed after {} bisections: {} ({})", step,
                                             config.compaction.max_bisections, equilibrium.message,
                                             to_string(equilibrium.termination));
      run->set_status(io::RunStatus::failed, reason);
      progress.message(reason);
      return 1;
    }
    if (step % config.output.every == 0 || step == steps) {
      run->commit_frame(next,
                        io::FrameStatistics{.iterations = equilibrium.iterations,
                                            .nonlocal_iterations = equilibrium.nonlocal_iterations,
                                            .seconds = report.seconds});
    }
    progress.step(StepProgress{.step = step,
                               .steps = steps,
                               .relative_density = next.relative_density,
                               .newton_iterations = equilibrium.iterations,
                               .nonlocal_iterations = equilibrium.nonlocal_iterations,
                               .residual = equilibrium.residual,
                               .step_seconds = report.seconds});
    current = std::move(next);
  }
  progress.finish();
  run->set_status(io::RunStatus::complete);
  progress.message(fmt::format("complete: {} steps in {}", steps, request.out.string()));
  return 0;
}

}  // namespace gcm::apps
