#include "gcm/analysis/run_analysis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <thread>

#include "gcm/analysis/held_uncertainty.hpp"
#include "gcm/analysis/laws.hpp"

namespace gcm::analysis {
namespace {

using fitting::FitResult;
using fitting::FitStatus;

FitResult needs(const std::string& model, const std::string& what, const FitResult& source) {
  FitResult result;
  result.status = FitStatus::invalid_input;
  result.model = model;
  result.message = fmt::format("needs {} from the coordination fit, whose status is {}", what,
                               fitting::to_string(source.status));
  return result;
}

// Particle-number means of the material constants over the first frame (a run without
// frames: the plain mean over its materials).
void material_means(RunAnalysis& run) {
  const std::vector<int> counts = run.frames.empty()
                                      ? std::vector<int>(run.info.materials.size(), 1)
                                      : run.frames.front().material_counts;
  double total = 0.0, e = 0.0, nu = 0.0, plane = 0.0;
  for (std::size_t m = 0; m < counts.size(); ++m) {
    if (counts[m] == 0) continue;
    const Material& material = run.info.materials[m];
    total += counts[m];
    e += counts[m] * material.young_modulus;
    nu += counts[m] * material.poisson_ratio;
    plane += counts[m] * material.plane_strain_modulus();
  }
  if (total == 0.0) return;
  run.young_modulus = e / total;
  run.poisson_ratio = nu / total;
  run.plane_strain_modulus = plane / total;
  run.hertz_stiffness_estimate = run.plane_strain_modulus / (2.0 * std::numbers::pi);
}

// The 95 % interval of a parameter a law takes from `source`, if it has one.
std::optional<HeldInterval> interval_of(const FitResult& source, const std::string& name) {
  const fitting::ParameterEstimate* p = source.find(name);
  if (!source.ok() || p == nullptr || p->fixed || !(p->ci95_high > p->ci95_low)) {
    return std::nullopt;
  }
  return HeldInterval{.name = name, .low = p->ci95_low, .high = p->ci95_high};
}

// The order in which frames are preferred for the force-chain plot: converged first,
// then nearer the target density, then earlier.
struct ChainsPreference {
  bool unconverged = true;
  double distance = std::numeric_limits<double>::infinity();
  int frame = std::numeric_limits<int>::max();

  bool operator<(const ChainsPreference& other) const {
    if (unconverged != other.unconverged) return !unconverged;
    if (distance != other.distance) return distance < other.distance;
    return frame < other.frame;
  }
};

}  // namespace

std::string to_string(RunRole role) {
  return role == RunRole::analysed ? "analysed" : "hertz_reference";
}

int RunAnalysis::unconverged_frames() const {
  return static_cast<int>(std::count_if(frames.begin(), frames.end(),
                                        [](const FrameAnalysis& f) { return !f.converged; }));
}

RunAnalysis analyze_run(RunInfo info, int frame_count, const FrameLoader& load,
                        const AnalysisOptions& options,
                        const std::function<void(const FrameProgress&)>& progress) {
  if (std::string bad = options.validate(); !bad.empty()) {
    throw std::invalid_argument(fmt::format("analysis options: {}", bad));
  }
  const auto start = std::chrono::steady_clock::now();
  RunAnalysis run;
  run.info = std::move(info);
  run.frames.resize(static_cast<std::size_t>(std::max(frame_count, 0)));

  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int workers =
      std::clamp(options.threads == 0 ? hardware : options.threads, 1, std::max(frame_count, 1));
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  std::mutex mutex;  // guards error, done and the progress callback
  std::exception_ptr error;
  int done = 0;
  ChainsPreference chosen;  // guarded by mutex, like run.force_chains
  const std::size_t materials = run.info.materials.size();
  auto work = [&] {
    while (!stop.load()) {
      const int k = next.fetch_add(1);
      if (k >= frame_count) return;
      try {
        const Frame frame = load(k);
        FrameAnalysis a = analyze_frame(frame, options);
        if (a.material_counts.size() > materials) {
          throw std::invalid_argument(
              fmt::format("frame step {}: material index {} has no material in the run ({} listed)",
                          a.step, a.material_counts.size() - 1, materials));
        }
        const ChainsPreference preference{
            .unconverged = !a.converged,
            .distance = std::abs(a.relative_density - options.chains_density),
            .frame = k};
        run.frames[static_cast<std::size_t>(k)] = std::move(a);
        const std::lock_guard lock(mutex);
        if (preference < chosen) {
          chosen = preference;
          run.force_chains = force_chains(frame, options.chains_ratio);
          run.force_chains.frame = k;
        }
        ++done;
        if (progress) {
          const FrameAnalysis& f = run.frames[static_cast<std::size_t>(k)];
          progress({.done = done,
                    .total = frame_count,
                    .step = f.step,
                    .relative_density = f.relative_density,
                    .residual = f.residual,
                    .converged = f.converged,
                    .elapsed_seconds =
                        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
                            .count()});
        }
      } catch (...) {
        const std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        stop = true;
        return;
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (int w = 1; w < workers; ++w) pool.emplace_back(work);
    work();
  }
  if (error) std::rethrow_exception(error);
  run.force_chains.target_density = options.chains_density;
  for (const FrameAnalysis& f : run.frames) {
    if (!(run.force_chains.max_density >= f.relative_density)) {
      run.force_chains.max_density = f.relative_density;
    }
  }
  material_means(run);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

void fit_laws(RunAnalysis& run, const RunAnalysis* hertz_reference,
              const AnalysisOptions& options) {
  RunLaws& laws = run.laws;
  laws = RunLaws{};
  std::vector<double> density, punch;
  std::vector<char> usable;
  for (const FrameAnalysis& f : run.frames) {
    density.push_back(f.relative_density);
    punch.push_back(f.pressure.punch);
    usable.push_back(f.converged && std::isfinite(f.coordination.mean) ? 1 : 0);
  }
  laws.jammed =
      select_jammed(density, punch, usable, options.jamming_pressure * run.plane_strain_modulus);
  const std::vector<int>& window = laws.jammed.frames;
  auto frame = [&](int k) -> const FrameAnalysis& {
    return run.frames[static_cast<std::size_t>(k)];
  };

  std::vector<double> rho, z;
  for (int k : window) {
    rho.push_back(frame(k).relative_density);
    z.push_back(frame(k).coordination.mean);
  }
  laws.coordination = fit_coordination_law(rho, z, {.floor = laws.jammed.last_unjammed_density});
  const std::string punch_model =
      run.info.traits.nonlocal_term
          ? "sigma = K_H (rho - rho_c)^beta_H + K_NL (rho - rho_c)^beta_NL"
          : "sigma = K_H (rho - rho_c)^beta_H";
  if (!laws.coordination.ok()) {
    laws.neighbours = needs("N - N_c = N_0 (Z - Z_c)^epsilon", "Z_c", laws.coordination);
    laws.pressure_punch = needs(punch_model, "rho_c", laws.coordination);
    laws.pressure_wall = needs(punch_model, "rho_c", laws.coordination);
    laws.alpha_pp = needs("alpha_PP - 1 = A (rho - rho_c)^kappa", "rho_c", laws.coordination);
    return;
  }
  const double rho_c = laws.coordination.value("rho_c");
  const double z_c = laws.coordination.value("Z_c");
  const std::optional<HeldInterval> rho_c_interval = interval_of(laws.coordination, "rho_c");
  const std::optional<HeldInterval> z_c_interval = interval_of(laws.coordination, "Z_c");
  // Each law below holds a parameter of the coordination fit; its interval is carried into
  // the law's intervals by refits at its ends (held_uncertainty.hpp).
  auto carried = [](FitResult central, const std::optional<HeldInterval>& held,
                    const std::function<FitResult(double)>& fit_at) {
    return held ? widen_by_held(std::move(central), *held, fit_at) : central;
  };

  // The neighbours law's domain is Z > Z_c; the message counts the frames it leaves out.
  auto neighbours_at = [&](double z_held) {
    std::vector<double> zn, n;
    for (int k : window) {
      const FrameAnalysis& f = frame(k);
      if (!f.binomial.valid || !(f.coordination.mean > z_held)) continue;
      zn.push_back(f.coordination.mean);
      n.push_back(f.binomial.mean_neighbours);
    }
    return fit_neighbour_law(zn, n, z_held);
  };
  laws.neighbours = carried(neighbours_at(z_c), z_c_interval, neighbours_at);
  const auto outside = std::count_if(window.begin(), window.end(), [&](int k) {
    return frame(k).binomial.valid && !(frame(k).coordination.mean > z_c);
  });
  if (outside > 0) {
    laws.neighbours.message += fmt::format(
        "; {} jammed frame(s) with Z <= Z_c left out (outside the law's domain)", outside);
  }

  // The jammed frames above a given rho_c: the pressure and alpha_PP laws' domain.
  auto above = [&](double rho_held, auto&& take) {
    for (int k : window) {
      const FrameAnalysis& f = frame(k);
      if (f.relative_density > rho_held) take(f);
    }
  };
  // A local law's pressure is one power law; a nonlocal term adds the second.
  auto term = [&](const FitResult RunLaws::*which) -> std::optional<HertzTerm> {
    if (!run.info.traits.nonlocal_term || hertz_reference == nullptr) return std::nullopt;
    const FitResult& r = hertz_reference->laws.*which;
    if (!r.ok()) return std::nullopt;
    return HertzTerm{.k_h = r.value("K_H"), .beta_h = r.value("beta_H")};
  };
  const std::optional<HertzTerm> punch_term = term(&RunLaws::pressure_punch);
  const std::optional<HertzTerm> wall_term = term(&RunLaws::pressure_wall);
  auto pressure_at = [&](double Pressures::*side, const std::optional<HertzTerm>& hertz) {
    return [&, side, hertz](double rho_held) {
      std::vector<double> rho_p, sigma;
      above(rho_held, [&](const FrameAnalysis& f) {
        rho_p.push_back(f.relative_density);
        sigma.push_back(f.pressure.*side);
      });
      return run.info.traits.nonlocal_term ? fit_nonlocal_pressure(rho_p, sigma, rho_held, hertz)
                                           : fit_hertz_pressure(rho_p, sigma, rho_held);
    };
  };
  const auto punch_at = pressure_at(&Pressures::punch, punch_term);
  const auto wall_at = pressure_at(&Pressures::die_wall, wall_term);
  laws.pressure_punch = carried(punch_at(rho_c), rho_c_interval, punch_at);
  laws.pressure_wall = carried(wall_at(rho_c), rho_c_interval, wall_at);
  if (run.info.traits.nonlocal_term && hertz_reference != nullptr) {
    laws.hertz_reference = hertz_reference->info.path;
    for (auto [fit, held] : {std::pair{&laws.pressure_punch, punch_term.has_value()},
                             std::pair{&laws.pressure_wall, wall_term.has_value()}}) {
      fit->message +=
          held ? fmt::format("; K_H, beta_H held from the Hertz run {}", laws.hertz_reference)
               : fmt::format("; the Hertz run {} has no converged fit of this pressure",
                             laws.hertz_reference);
    }
  }

  auto alpha_at = [&](double rho_held) {
    std::vector<double> rho_a, alpha;
    above(rho_held, [&](const FrameAnalysis& f) {
      if (!f.pp.force_fit.likelihood.ok()) return;
      rho_a.push_back(f.relative_density);
      alpha.push_back(f.pp.force_fit.likelihood.value("alpha"));
    });
    return fit_alpha_law(rho_a, alpha, rho_held);
  };
  laws.alpha_pp = carried(alpha_at(rho_c), rho_c_interval, alpha_at);
}

const RunAnalysis* find_hertz_reference(const std::vector<RunAnalysis>& runs,
                                        const RunAnalysis& run) {
  if (!run.info.traits.wants_hertz_reference()) return nullptr;
  const RunAnalysis* found = nullptr;
  for (const RunAnalysis& candidate : runs) {
    if (&candidate == &run || !candidate.info.traits.is_hertz() ||
        std::abs(candidate.poisson_ratio - run.poisson_ratio) > 1e-9) {
      continue;
    }
    if (found == nullptr || (candidate.info.role == RunRole::hertz_reference &&
                             found->info.role != RunRole::hertz_reference)) {
      found = &candidate;
    }
  }
  return found;
}

std::string law_title(const RunInfo& info) {
  return info.traits.is_hertz() ? "Hertz" : info.law;
}

std::vector<int> representative_frames(const RunAnalysis& run, int count) {
  std::vector<int> pool = run.laws.jammed.frames;
  if (pool.empty()) {
    for (std::size_t k = 0; k < run.frames.size(); ++k) {
      if (run.frames[k].converged) pool.push_back(static_cast<int>(k));
    }
  }
  if (pool.size() <= static_cast<std::size_t>(count)) return pool;
  std::vector<int> chosen;
  const auto last = pool.size() - 1;
  for (int q = 0; q < count; ++q) {
    chosen.push_back(
        pool[static_cast<std::size_t>(q) * last / static_cast<std::size_t>(count - 1)]);
  }
  return chosen;
}

void fit_all_laws(std::vector<RunAnalysis>& runs, const AnalysisOptions& options) {
  // The runs that may be references first, then those that hold a reference's terms.
  for (RunAnalysis& run : runs) {
    if (!run.info.traits.wants_hertz_reference()) fit_laws(run, nullptr, options);
  }
  for (RunAnalysis& run : runs) {
    if (run.info.traits.wants_hertz_reference()) {
      fit_laws(run, find_hertz_reference(runs, run), options);
    }
  }
}

}  // namespace gcm::analysis
