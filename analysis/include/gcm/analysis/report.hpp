#pragma once
// The report of gcm-analyze (docs/design.md §3.6): report.json, tables.md and tables.tex.
//
// report.json (SI units; NaN and infinities are written as null):
//   { "format": "gcm-report", "format_version": 1, "generator": "...",
//     "units": {...}, "parameters": {eps_tol, gap_radii, ...},
//     "runs": [ { "path", "role", "law", "poisson_ratio", "young_modulus",
//                 "hertz_stiffness_estimate", "status", "message", "frames_unconverged",
//                 "jamming": {...}, "frames": [ FRAME ... ],
//                 "fits": { "coordination", "neighbours", "pressure_punch",
//                           "pressure_wall", "alpha_pp": FIT }, "hertz_reference" } ] }
// FIT = { "model", "method", "status", "message", "parameters": { NAME: { "value",
//         "stderr", "ci95": [low, high], "ci95_percent", "held" } }, "points", "dof", "r2",
//         "reduced_chi2", "aic", "log_likelihood" }; a fit that is not converged has empty
//         "parameters" ("singular": values only) and null statistics.
// The full layout, field by field, is in docs/report-format.md.
//
// tables.md / tables.tex: the paper's coordination table (rho_c, Z_c, Z_0, theta, N_c,
// N_0, epsilon) and pressure table (K_H, beta_H, E / (2 pi (1 - nu^2)), K_NL, beta_NL;
// MPa), one row per run labelled by law and nu, values with the 95 % half-width in
// percent; plus the alpha_PP law and a summary of the runs.
#include <filesystem>
#include <string>
#include <vector>

#include "gcm/analysis/options.hpp"
#include "gcm/analysis/run_analysis.hpp"

namespace gcm::analysis {

inline constexpr int kReportFormatVersion = 1;

struct Report {
  std::string generator{};  ///< e.g. "gcm-analyze 0.1.0 (commit abc)"
  AnalysisOptions options{};
  std::vector<RunAnalysis> runs{};
};

/// "Hertz, nu = 0.35" style label of a run (plain text).
std::string run_label(const RunAnalysis& run);

/// report.json text (pretty-printed).
std::string report_json(const Report& report);
/// tables.md text.
std::string tables_markdown(const Report& report);
/// tables.tex text: tabular environments for \input (needs no extra packages).
std::string tables_latex(const Report& report);

/// Writes report.json, tables.md and tables.tex into dir (created if needed), each to a
/// temporary file first and renamed into place, so a reader never sees half a file.
/// Throws IoError when the file system refuses.
void write_report(const Report& report, const std::filesystem::path& dir);

}  // namespace gcm::analysis
