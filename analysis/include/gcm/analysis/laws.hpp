#pragma once
// The paper's fitted laws over a series of frames (docs/physics.md §6.3), by unweighted
// least squares (gcm::fitting) with Student-t 95 % intervals, as in the paper's tables:
//
//   coordination   Z - Z_c = Z_0 (rho - rho_c)^theta             free rho_c, Z_c, Z_0, theta
//   neighbours     N - N_c = N_0 (Z - Z_c)^epsilon               Z_c held (coordination fit)
//   Hertz pressure sigma = K_H (rho - rho_c)^beta_H               rho_c held
//   nonlocal       sigma = K_H (rho - rho_c)^beta_H + K_NL (rho - rho_c)^beta_NL
//                  rho_c held; K_H, beta_H held from the Hertz run of the same nu when one
//                  is given, otherwise free (the message says so)
//   alpha_PP       alpha_PP - 1 = A (rho - rho_c)^kappa               rho_c held
//
// rho_c of the coordination law is located by profiling (fitting::profile_least_squares):
// a grid of fits with rho_c held over a bracket below the smallest density, refined by
// BOBYQA, then a full fit for the intervals. A joint fit from a poor start leaves the law's
// domain (rho_c above a data point); the profile cannot. The bracket is
// [floor, min rho) when the series has an unjammed frame just below the window (its
// punch carried no load, so the bed was not jammed there: rho_c >= floor), otherwise
// [min rho - bracket, min rho). rho_c's interval is cut to the bracket when it reaches
// beyond it (only at min rho without a floor). If the free refit leaves the bracket (the
// data prefer rho_c beyond it; typically below the last unjammed frame), the profile
// optimum is reported: with a floor its interval is the bracket (std_error NaN: a bracket,
// not a curvature) and Z_c, Z_0 and theta carry it (held_uncertainty.hpp); without one
// rho_c is held there, with no interval. The message says which.
//
// Every function returns a FitResult whose status says whether it could be done: too few
// points, no convergence, or invalid input (e.g. a held rho_c not below every density)
// are statuses, never numbers. Held parameters appear with fixed = true.
#include <optional>
#include <span>

#include "gcm/fitting/fit_result.hpp"

namespace gcm::analysis {

struct CoordinationLawOptions {
  /// rho_c is searched in [min rho - bracket, min rho - 1e-9] without a floor. (0, 1)
  double bracket = 0.05;
  /// Density of the last unjammed frame (JammedWindow::last_unjammed_density): the
  /// bracket's lower end when it lies within `bracket` below min rho.
  std::optional<double> floor = {};
  /// Profile grid points over the bracket. [3, 100000]
  int grid_points = 41;
};

/// Z - Z_c = Z_0 (rho - rho_c)^theta. Parameters rho_c, Z_c, Z_0, theta. O(grid fits).
fitting::FitResult fit_coordination_law(std::span<const double> rho, std::span<const double> z,
                                        const CoordinationLawOptions& options = {});

/// N - N_c = N_0 (Z - Z_c)^epsilon with Z_c held. Parameters Z_c (held), N_c, N_0, epsilon.
/// Points with Z <= Z_c are outside the law's domain: pass only Z > Z_c.
/// A fit without an optimum says why from the data (law_diagnosis.hpp) in its message.
fitting::FitResult fit_neighbour_law(std::span<const double> z, std::span<const double> n,
                                     double z_c);

/// sigma = K_H (rho - rho_c)^beta_H (Pa). Parameters rho_c (held), sigma_c (held at 0), K_H,
/// beta_H.
fitting::FitResult fit_hertz_pressure(std::span<const double> rho, std::span<const double> sigma,
                                      double rho_c);

/// The Hertz term of a nonlocal pressure, from the Hertz run of the same nu.
struct HertzTerm {
  double k_h = 0.0;  ///< Pa
  double beta_h = 0.0;
};

/// sigma = K_H (rho - rho_c)^beta_H + K_NL (rho - rho_c)^beta_NL (Pa). Parameters rho_c
/// (held), K_H, beta_H (held when `hertz` is given), K_NL, beta_NL.
fitting::FitResult fit_nonlocal_pressure(std::span<const double> rho, std::span<const double> sigma,
                                         double rho_c, std::optional<HertzTerm> hertz);

/// alpha_PP - 1 = A (rho - rho_c)^kappa. Parameters rho_c (held), alpha_1 (held at 1), A,
/// kappa.
fitting::FitResult fit_alpha_law(std::span<const double> rho, std::span<const double> alpha,
                                 double rho_c);

}  // namespace gcm::analysis
