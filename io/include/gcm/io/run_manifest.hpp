#pragma once
// run.json, the manifest of a run directory (docs/design.md §3.3):
//
//   { "format": "gcm-run", "format_version": 1,
//     "status": "running" | "complete" | "failed", "message": "...",
//     "provenance": {gcm_version, git_commit, compiler, threads, start_time, seed},
//     "units": {"length": "m", "force": "N", "pressure": "Pa", "time": "s"},
//     "materials": [{"index": 0, "young_modulus": 7e9, "poisson_ratio": 0.35}, ...],
//     "config": { the resolved config, as written by config_to_json },
//     "law_traits": {"nonlocal_term": false, "hertz_normal_force": true},
//     "frames": [ FrameRecord as JSON, one per finished frame, by increasing step ] }
//
// "materials" repeats config.particles.materials for scripts: frame files store
// material indices into it. "law_traits" is what the analysis may assume about the law
// (gcm/core/law_traits.hpp), recorded by gcm-simulate from the law itself, so that a run
// of any law can be analysed without the solver; files written before it was recorded
// read as the traits of their law, hertz or nonlocal.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "gcm/core/config.hpp"
#include "gcm/core/law_traits.hpp"
#include "gcm/io/provenance.hpp"

namespace gcm::io {

inline constexpr int kRunFormatVersion = 1;

enum class RunStatus { running, complete, failed };
std::string to_string(RunStatus status);
/// Throws InputError naming the allowed values.
RunStatus run_status_from_string(const std::string& name);

/// One finished frame, as listed in run.json (every field is written and required).
struct FrameRecord {
  int step = 0;                    ///< load step, >= 0; 0 is the initial bed
  std::string file{};              ///< relative to the run directory: frame_file_name(step)
  std::string checksum{};          ///< SHA-256 of the frame file, 64 lowercase hex digits
  double relative_density = 0.0;   ///< of the frame
  double z_lower = 0.0;            ///< lower punch, m
  double z_upper = 0.0;            ///< upper punch, m
  double upper_punch_force = 0.0;  ///< sum of contact forces on the upper punch, N
  double lower_punch_force = 0.0;  ///< sum of contact forces on the lower punch, N
  double wall_force = 0.0;         ///< sum of contact forces on the die wall, N
  int iterations = 0;              ///< equilibrium (Newton) iterations of the step, >= 0
  int nonlocal_iterations = 0;     ///< nonlocal fixed-point iterations of the step, >= 0
  /// Conjugate-gradient and FIRE iterations of the step, >= 0 (0 in run.json files
  /// written before they were recorded).
  int linear_iterations = 0;
  int relaxation_iterations = 0;
  /// Active contacts whose gap lies beyond the nonlocal law's reach (their force depends
  /// on the neighbour skin: the cut-off mattered), and the largest gap -g closed by gNL,
  /// m; both >= 0, 0 under Hertz and in run.json files written before they were recorded.
  int beyond_reach_contacts = 0;
  double deepest_closed_gap = 0.0;
  /// Entries of the nonlocal compliance whose angle was clamped (law.min_half_angle_sine),
  /// >= 0; 0 under Hertz and in run.json files written before it was recorded.
  int clamped_angles = 0;
  double residual = 0.0;   ///< as in the frame; null in JSON when not finite (read as +inf)
  bool converged = false;  ///< the equilibrium criterion was met
  double seconds = 0.0;    ///< wall-clock time of the step, s, >= 0
};

struct RunManifest {
  SimulationConfig config{};  ///< resolved
  LawTraits law_traits{};     ///< of config.law.type
  Provenance provenance{};
  std::vector<FrameRecord> frames{};  ///< by strictly increasing step
  RunStatus status = RunStatus::running;
  std::string message{};  ///< why the run failed; empty otherwise
};

/// "frames/frame-000012.h5": 6 digits (more for steps beyond 999999). step >= 0.
std::string frame_file_name(int step);
/// dir / frame_file_name(step).
std::filesystem::path frame_path(const std::filesystem::path& dir, int step);
/// True for a well-formed file_checksum result (64 lowercase hex digits).
bool is_checksum(std::string_view text);

/// dir / "run.json".
std::filesystem::path run_file(const std::filesystem::path& dir);

/// run.json text for `manifest` (pretty-printed).
std::string run_to_json(const RunManifest& manifest);

/// Parses run.json text; `source` names it in messages. Throws InputError for malformed
/// JSON, a wrong format or version, missing or mistyped keys (unknown keys outside
/// "config" are ignored: later versions may add some), an invalid config, materials or
/// units that disagree with the config and the fixed units, records out of step order
/// or whose file is not frame_file_name(step), a malformed checksum.
RunManifest parse_run(std::string_view json_text, const std::string& source);

/// parse_run of dir/run.json. Throws InputError (also when it is missing).
RunManifest read_run(const std::filesystem::path& dir);

}  // namespace gcm::io
