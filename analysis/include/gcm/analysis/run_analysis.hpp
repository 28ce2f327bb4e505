#pragma once
// A whole run: per-frame statistics computed in parallel (frames read once each, through
// a loader the caller supplies, so that analysis does not depend on io), then the
// paper's laws over the jammed frames.
//
//   std::vector<RunAnalysis> runs;
//   runs.push_back(analyze_run(info, frame_count, [&](int k) { return load(k); }, options));
//   fit_all_laws(runs, options);  // Hertz runs first; nonlocal runs hold their K_H, beta_H
//
// What a fit assumes about the law comes from RunInfo::traits, never from its name.
//
// Unconverged frames are analysed, flagged and excluded from every fit.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "gcm/analysis/force_chains.hpp"
#include "gcm/analysis/frame_analysis.hpp"
#include "gcm/analysis/jamming.hpp"
#include "gcm/analysis/options.hpp"
#include "gcm/core/frame.hpp"
#include "gcm/core/law_traits.hpp"
#include "gcm/core/material.hpp"
#include "gcm/fitting/fit_result.hpp"

namespace gcm::analysis {

/// Why a run is in the analysis.
enum class RunRole {
  analysed,         ///< given as RUN_DIR
  hertz_reference,  ///< given as --hertz-reference only: supplies K_H, beta_H
};
std::string to_string(RunRole role);

/// What the caller knows about a run besides its frames (from its run.json).
struct RunInfo {
  std::string path{};                 ///< as given on the command line
  std::string law{};                  ///< the contact law's name ("hertz", "nonlocal", ...)
  LawTraits traits{};                 ///< what the fits may assume about the law (run.json)
  std::vector<Material> materials{};  ///< indexed by the frames' material indices
  std::string status{};               ///< "running", "complete" or "failed"
  std::string message{};              ///< why it failed
  RunRole role = RunRole::analysed;
  /// The run's protocol without the bed's seed (e.g. its config with the seed removed),
  /// the key that makes runs realisations of one ensemble (ensemble.hpp); empty when the
  /// run is no realisation of a seeded protocol (an imported bed).
  std::string protocol{};
  std::uint64_t bed_seed = 0;  ///< the realisation, when protocol is set
};

/// The laws of one run.
struct RunLaws {
  JammedWindow jammed{};
  fitting::FitResult coordination{};
  fitting::FitResult neighbours{};
  fitting::FitResult pressure_punch{};
  fitting::FitResult pressure_wall{};
  fitting::FitResult alpha_pp{};
  /// Path of the Hertz run whose K_H and beta_H the nonlocal pressure fits held; empty if
  /// none (Hertz runs, or no reference of the same nu).
  std::string hertz_reference{};
};

struct RunAnalysis {
  RunInfo info{};
  std::vector<FrameAnalysis> frames{};  ///< in the loader's order (the run's step order)
  /// Particle-number means over the first frame's materials: E (Pa), nu, E/(1 - nu^2) (Pa)
  /// and the paper's eq. 4 estimate K_H = E / (2 pi (1 - nu^2)) (Pa).
  double young_modulus = 0.0;
  double poisson_ratio = 0.0;
  double plane_strain_modulus = 0.0;
  double hertz_stiffness_estimate = 0.0;
  RunLaws laws{};
  /// The strong force network of one frame, for the force-chain plot: the converged
  /// frame nearest options.chains_density (the nearest frame of all when none
  /// converged; the densest when the run stays below it). Not part of report.json.
  ForceChains force_chains{};
  double seconds = 0.0;  ///< wall time of the per-frame statistics

  int unconverged_frames() const;
};

/// Reported after each analysed frame, in completion order, never concurrently.
struct FrameProgress {
  int done = 0;
  int total = 0;
  int step = 0;
  double relative_density = 0.0;
  double residual = 0.0;
  bool converged = false;
  double elapsed_seconds = 0.0;
};

/// Loads frame k (0 <= k < frame_count) of the run. May throw (bad input): the first
/// exception stops the analysis and is rethrown by analyze_run. Called from worker
/// threads, at most once per k.
using FrameLoader = std::function<Frame(int index)>;

/// Loads and analyses frame 0 ... frame_count - 1 on options.threads workers (0 = all
/// cores), and keeps the strong network of the frame for RunAnalysis::force_chains (the
/// same whatever the threads: ties in density go to the earlier frame). Throws
/// std::invalid_argument for invalid options, a frame whose material index has no entry in
/// info.materials, and whatever the loader throws.
RunAnalysis analyze_run(RunInfo info, int frame_count, const FrameLoader& load,
                        const AnalysisOptions& options,
                        const std::function<void(const FrameProgress&)>& progress = {});

/// The laws of one run; `hertz_reference` (or nullptr) supplies K_H and beta_H for the
/// pressure fits of a run with a nonlocal term (one power law without it).
void fit_laws(RunAnalysis& run, const RunAnalysis* hertz_reference, const AnalysisOptions& options);

/// The Hertz run that should supply K_H, beta_H for `run`: among `runs`, a Hertz run
/// (LawTraits::is_hertz) with the same Poisson ratio (within 1e-9), preferring role
/// hertz_reference; nullptr if none or if `run`'s law does not want one
/// (LawTraits::wants_hertz_reference).
const RunAnalysis* find_hertz_reference(const std::vector<RunAnalysis>& runs,
                                        const RunAnalysis& run);

/// fit_laws for every run: those that want no Hertz reference first, then the others with
/// find_hertz_reference.
void fit_all_laws(std::vector<RunAnalysis>& runs, const AnalysisOptions& options);

/// How the reports name a run's law: "Hertz" for Hertz theory, else the law's name.
std::string law_title(const RunInfo& info);

/// Up to `count` frame indices spread evenly over the jammed window (its ends included), or
/// over the converged frames when nothing is jammed: the densities at which the report
/// shows distributions and sensitivities (the paper shows four). count >= 2.
std::vector<int> representative_frames(const RunAnalysis& run, int count = 4);

}  // namespace gcm::analysis
