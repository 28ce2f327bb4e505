#pragma once
// Plots of a report with gnuplot (Debian gnuplot-nox). For each plot NAME the analysis
// writes DIR/NAME.dat (the numbers, blocks separated by two blank lines, columns named in
// the header) and DIR/NAME.gp (a script that plots them to NAME.png and NAME.svg); then,
// if gnuplot is on PATH, runs each script in DIR. gnuplot writes NAME.png.tmp and
// NAME.svg.tmp (the script appends the variable `suffix`, set to ".tmp" on the command
// line), which are renamed once gnuplot succeeded: no half-drawn image under its final
// name. Rerunning `gnuplot NAME.gp` by hand in DIR redraws the final files directly.
//
// Plots: coordination (Z-bar(rho) with fits), neighbours (N-bar against Z-bar),
// sensitivity_eps_runK / sensitivity_gap_runK, binomial_runK (histogram of Z against the
// binomial model at two densities), pressure and pressure_log (punch and wall with fits,
// MPa), forces_pp_runK / forces_pw_runK (P(f) at four densities with the likelihood fits;
// the wall plot also shows Mueth et al. 1998, P(f) = 3.0 (1 - 0.75 e^(-f^2)) e^(-1.5 f)),
// radii_pp_runK / radii_pw_runK, force_parameters_runK (alpha_PP, gamma_PP, alpha_PW,
// lambda_PW against rho, with the alpha_PP law), force_chains_runK (the paper's
// force-network figure: RunAnalysis::force_chains, the contacts above chains_ratio x the
// frame's mean pair force at the converged frame nearest AnalysisOptions::chains_density, drawn
// with splot as 3D segments between the centres, or from the centre to the contact point
// on a wall, in mm, coloured by f / f_mean and thicker in the classes (1, 2], (2, 3],
// (3, 5], > 5, in the die's outline; the title gives the frame's rho and step, and says
// when the run never reaches the density and its densest frame is shown).
//
// Axes follow the data: every range is computed from what the plot draws and written as
// an explicit `set xrange` / `set yrange` (`zrange`, `cbrange`). A linear axis spans the
// drawn values widened by 3 % of their span and rounded outward to a tenth of the span's
// decade, from 0 at the lowest for a quantity that cannot be negative (fractions also at
// most 1); a log axis spans the decades the values touch (0.1 to 100 MPa: [1e-1:1e2]).
// The log pressure plot leaves out frames nearer rho_c than 1e-4 (a rho_c held at a
// frame's density puts it at ~1e-9; the key counts them) and draws its curves over the
// run's points; P(f) and P(a) span the histograms' nonzero bins (the fitted curves are
// drawn over them, not fitted into the window); the binomial plot the Z a box or a model
// probability >= 1e-3 shows; the parameters' y the estimates and their intervals, an
// interval cut at twice the largest estimate; the force chains the die.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "gcm/analysis/report.hpp"

namespace gcm::analysis {

/// The first executable `program` in the directories of $PATH, if any.
std::optional<std::filesystem::path> find_on_path(const std::string& program);

/// "pngcairo" when this gnuplot has it, else "png" (libgd).
std::string detect_png_terminal(const std::filesystem::path& gnuplot);

/// Writes NAME.dat and NAME.gp for every plot into dir (created); returns the names in
/// writing order. png_terminal is "pngcairo" or "png". Throws IoError.
std::vector<std::string> write_plot_scripts(const Report& report, const std::filesystem::path& dir,
                                            const std::string& png_terminal = "pngcairo");

struct PlotRendering {
  std::vector<std::string> rendered{};  ///< names whose PNG and SVG were written
  std::vector<std::string> failed{};    ///< "NAME: first line of gnuplot's complaint"
};

/// Runs `gnuplot -e "suffix='.tmp'" NAME.gp` in dir for each name and renames the images
/// into place. Never throws for a failing script: it is listed in `failed`.
PlotRendering render_plots(const std::filesystem::path& gnuplot, const std::filesystem::path& dir,
                           const std::vector<std::string>& names);

}  // namespace gcm::analysis
