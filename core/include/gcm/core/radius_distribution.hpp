#pragma once
// Number-weighted distributions of the sphere radii of a generated bed (config key
// particles.radius, docs/design.md §3.1), with the standard normal law their truncated
// normal and lognormal shapes are built on.
#include <string>
#include <vector>

namespace gcm {

/// The shapes a radius distribution can take (config key particles.radius.distribution).
enum class RadiusDistributionType { monodisperse, uniform, normal, lognormal, table };
std::string to_string(RadiusDistributionType type);
/// Throws InputError naming the allowed values for an unknown name.
RadiusDistributionType radius_distribution_from_string(const std::string& name);

/// One row of a radius table.
struct RadiusFraction {
  double radius = 0.0;    ///< m, finite, > 0; radii of one table are distinct
  double fraction = 0.0;  ///< number fraction, (0, 1]; the fractions of a table sum to 1
};

/// Number-weighted distribution of the sphere radii of a generated bed. Only the
/// fields of `type` are used (and written back by the config writer):
///   monodisperse  radius                     every sphere has radius `radius`
///   uniform       min, max                   R uniform on [min, max]
///   normal        mean, std_dev, min, max    R normal (mean, std_dev), truncated to [min, max]
///   lognormal     median, sigma, min, max    ln R normal (ln median, sigma), truncated to
///                                            [min, max]; median = exp(mu)
///   table         table                      R = table[k].radius with number fraction
///                                            table[k].fraction
/// All lengths in m. The truncated laws need min > 0, min < max and at least 1e-6 of
/// the untruncated probability inside [min, max] (less is almost surely a unit slip).
/// Sampling (solver::draw_radii) uses quantile() on uniform draws.
struct RadiusDistribution {
  RadiusDistributionType type = RadiusDistributionType::monodisperse;
  double radius = 0.0;                ///< monodisperse, > 0
  double min = 0.0;                   ///< uniform, normal, lognormal: smallest radius, > 0
  double max = 0.0;                   ///< uniform, normal, lognormal: largest radius, > min
  double mean = 0.0;                  ///< normal: mean of the untruncated normal (finite)
  double std_dev = 0.0;               ///< normal: standard deviation of the untruncated normal, > 0
  double median = 0.0;                ///< lognormal: median of the untruncated lognormal, > 0
  double sigma = 0.0;                 ///< lognormal: standard deviation of ln R, > 0
  std::vector<RadiusFraction> table;  ///< table: at least one row

  /// Every sphere of radius `radius`.
  static RadiusDistribution monodisperse_of(double radius);

  /// Empty when valid, otherwise "field must be ..." (the field's config key first).
  std::string validate() const;
  /// Smallest and largest radius that can be drawn, m (valid distributions only).
  double smallest() const;
  double largest() const;
  /// E[R^k], m^k, in closed form (k >= 0): moment(1) is the mean radius and
  /// (4/3) pi moment(3) the mean sphere volume. Valid distributions only.
  double moment(int k) const;
  /// Mean radius, m, and variance of the radius, m^2.
  double mean_radius() const { return moment(1); }
  double variance() const;
  /// The radius at cumulative probability u in (0, 1) (inverse CDF; for a table, the
  /// smallest radius whose cumulative fraction reaches u, radii in increasing order).
  /// Clamped to [smallest(), largest()]. Valid distributions only.
  double quantile(double u) const;
  /// One line for logs, e.g. "lognormal (median 0.000125 m, sigma 0.2, in [5e-05, 0.0002] m)".
  std::string describe() const;
};

/// Standard normal CDF Phi(x) (via erfc, accurate in both tails) and its inverse for
/// p in (0, 1) (Wichura's AS 241 PPND16, relative error about 1e-16). Used by the
/// truncated laws above; exposed for their tests.
double standard_normal_cdf(double x);
double standard_normal_quantile(double p);

}  // namespace gcm
