#pragma once
// Synthetic compaction frames whose statistics follow the paper's laws by construction,
// for tests of the analysis and for timing it at the reference size.
//
// The spheres (equal radii) sit on a simple cubic lattice inside the die, the z spacing
// stretched to the punch separation of the frame's density. Candidate pairs are the 18
// face and edge neighbours of the lattice; each is a mechanical contact with probability
// q = Z(rho) / 18, so a bulk particle has Z ~ B(18, q) and Z-bar follows
// Z_c + Z_0 (rho - rho_c)^theta above rho_c (a constant z_unjammed below). Pair forces
// follow the paper's PP form with alpha_PP - 1 = A (rho - rho_c)^kappa, wall forces its
// PW form, scaled so that the punch pressure is K_H x^beta_H + K_NL x^beta_NL (x = rho -
// rho_c) times (1 + noise) and the wall pressure a fixed fraction of it. Below rho_c the
// walls carry nothing. Some unselected candidates get a contact below eps_tol, and a few
// wall contacts too, so that the mechanical filter matters.
//
// The data are statistical, not mechanical: overlaps are (P / n_H)^(2/3) plus a floor of
// 2 eps_tol (2R), so every selected contact is mechanical whatever its force, and
// positions are not in equilibrium. The analysis never checks either.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

#include "gcm/core/frame.hpp"
#include "gcm/core/law_traits.hpp"

namespace gcm::analysis::testing {

/// The laws the synthetic frames follow (docs/physics.md §8, nu 0.35 Hertz by default).
struct SyntheticLaws {
  double rho_c = 0.5878;
  double z_c = 5.372;
  double z_0 = 6.552;
  double theta = 0.5009;
  double z_unjammed = 0.4;  ///< Z-bar below rho_c
  double k_h = 1301e6;      ///< Pa
  double beta_h = 1.491;
  double k_nl = 0.0;  ///< Pa; > 0 for a nonlocal run
  double beta_nl = 2.254;
  double wall_fraction = 0.8;     ///< die-wall pressure / punch pressure
  double pressure_noise = 0.005;  ///< relative standard deviation of the punch pressure
  double alpha_a = 0.8;           ///< alpha_PP - 1 = alpha_a (rho - rho_c)^alpha_kappa
  double alpha_kappa = 0.2;
  double gamma_pp = 0.8;
  double alpha_pw = 1.6;
  double lambda_pw = 1.0;

  double coordination(double rho) const {
    return rho > rho_c ? z_c + z_0 * std::pow(rho - rho_c, theta) : z_unjammed;
  }
  double punch_pressure(double rho) const {
    if (!(rho > rho_c)) return 0.0;
    const double x = rho - rho_c;
    return k_h * std::pow(x, beta_h) + k_nl * std::pow(x, beta_nl);
  }
  double alpha_pp(double rho) const {
    return rho > rho_c ? std::min(1.0 + alpha_a * std::pow(rho - rho_c, alpha_kappa), 3.5) : 1.05;
  }
};

/// Samples of the unnormalised density exp(log_f) on [0, x_max] by inverting its CDF,
/// tabulated by the trapezoidal rule on `points` nodes.
class TabulatedSampler {
 public:
  template <class LogDensity>
  TabulatedSampler(LogDensity log_f, double x_max, int points = 4000) {
    x_.resize(static_cast<std::size_t>(points));
    cdf_.resize(static_cast<std::size_t>(points));
    double previous = 0.0;
    for (int k = 0; k < points; ++k) {
      const auto s = static_cast<std::size_t>(k);
      x_[s] = x_max * k / (points - 1);
      // The density may diverge at 0 (gamma < 1): start the table half a cell in.
      const double v = std::exp(log_f(std::max(x_[s], 0.5 * x_max / (points - 1))));
      cdf_[s] = k == 0 ? 0.0 : cdf_[s - 1] + 0.5 * (v + previous) * (x_[s] - x_[s - 1]);
      previous = v;
    }
    for (double& c : cdf_) c /= cdf_.back();
  }
  double operator()(std::mt19937_64& random) const {
    const double u = std::uniform_real_distribution<double>(1e-12, 1.0)(random);
    const auto it = std::lower_bound(cdf_.begin(), cdf_.end(), u);
    const auto k = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - cdf_.begin(), 1));
    const double t = (u - cdf_[k - 1]) / (cdf_[k] - cdf_[k - 1]);
    return x_[k - 1] + t * (x_[k] - x_[k - 1]);
  }

 private:
  std::vector<double> x_, cdf_;
};

/// The paper's force form, ln f = (gamma - 1) ln x - (lambda |x - f0|)^alpha.
inline double force_log_density(double x, double alpha, double gamma, double lambda, double f0) {
  return (gamma - 1.0) * std::log(x) - std::pow(lambda * std::abs(x - f0), alpha);
}

struct LatticeBed {
  double radius = 1.25e-4;         ///< sphere radius R, m
  double die_radius_radii = 10.0;  ///< die radius in R
  int layers = 12;                 ///< lattice layers along z
  Material material{.young_modulus = 7e9, .poisson_ratio = 0.35};
  double eps_tol = 5e-5;  ///< the threshold the floor of the overlaps respects
  std::string law = "hertz";

  /// The traits gcm-simulate records for `law` ("hertz" or "nonlocal": Hertz's force).
  LawTraits traits() const {
    return {.nonlocal_term = law == "nonlocal", .hertz_normal_force = true};
  }

  /// Lattice sites (x, y) inside the die: centres at most D/2 - R from the axis.
  std::vector<Eigen::Vector2d> sites() const {
    std::vector<Eigen::Vector2d> out;
    const int n = static_cast<int>(die_radius_radii / 2.0) + 1;
    const double limit = (die_radius_radii - 1.0) * radius;
    for (int i = -n; i <= n; ++i) {
      for (int j = -n; j <= n; ++j) {
        const Eigen::Vector2d p(2.0 * radius * i, 2.0 * radius * j);
        if (p.norm() <= limit) out.push_back(p);
      }
    }
    return out;
  }
  int particles() const { return static_cast<int>(sites().size()) * layers; }
};

/// One frame at density rho. seed makes it reproducible.
inline Frame lattice_frame(const LatticeBed& bed, const SyntheticLaws& laws, double rho, int step,
                           std::uint64_t seed, bool converged = true) {
  std::mt19937_64 random(seed);
  const std::vector<Eigen::Vector2d> sites = bed.sites();
  const int per_layer = static_cast<int>(sites.size());
  const int n = per_layer * bed.layers;
  const double r = bed.radius;
  Frame frame;
  frame.step = step;
  frame.relative_density = rho;
  frame.law = bed.law;
  frame.residual = converged ? 1e-10 : 3e-3;
  frame.converged = converged;
  Packing& packing = frame.packing;
  packing.materials = {bed.material};
  packing.radii = Eigen::VectorXd::Constant(n, r);
  packing.material.assign(static_cast<std::size_t>(n), 0);
  const double die_radius = bed.die_radius_radii * r;
  const double solid = n * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double height = solid / (std::numbers::pi * die_radius * die_radius * rho);
  frame.die = Die{.radius = die_radius, .z_lower = 0.0, .z_upper = height};
  const double dz = height / bed.layers;
  packing.positions.resize(3, n);
  auto index = [&](int layer, int site) { return layer * per_layer + site; };
  for (int layer = 0; layer < bed.layers; ++layer) {
    for (int s = 0; s < per_layer; ++s) {
      packing.positions.col(index(layer, s)) << sites[static_cast<std::size_t>(s)].x(),
          sites[static_cast<std::size_t>(s)].y(), (layer + 0.5) * dz;
    }
  }

  // Site lookup for the lattice neighbours.
  const int grid = static_cast<int>(bed.die_radius_radii / 2.0) + 1;
  std::vector<int> at(static_cast<std::size_t>((2 * grid + 1) * (2 * grid + 1)), -1);
  for (int s = 0; s < per_layer; ++s) {
    const int i = static_cast<int>(std::lround(sites[static_cast<std::size_t>(s)].x() / (2 * r)));
    const int j = static_cast<int>(std::lround(sites[static_cast<std::size_t>(s)].y() / (2 * r)));
    at[static_cast<std::size_t>((i + grid) * (2 * grid + 1) + (j + grid))] = s;
  }
  auto site_at = [&](int i, int j) {
    if (std::abs(i) > grid || std::abs(j) > grid) return -1;
    return at[static_cast<std::size_t>((i + grid) * (2 * grid + 1) + (j + grid))];
  };

  const double e_star = bed.material.plane_strain_modulus();
  const double n_pair = 4.0 / 3.0 * e_star / 2.0 * std::sqrt(r / 2.0);  // equal spheres
  const double n_wall = 4.0 / 3.0 * e_star * std::sqrt(r);
  const double floor = 2.0 * bed.eps_tol * 2.0 * r;  // twice the threshold
  const double q = std::clamp(laws.coordination(rho) / 18.0, 0.0, 1.0);
  const double alpha = laws.alpha_pp(rho);
  const TabulatedSampler pp(
      [&](double x) {
        return force_log_density(x, alpha, laws.gamma_pp, std::sqrt(alpha) - 0.5,
                                 std::sqrt(alpha - 1.0));
      },
      12.0);
  const TabulatedSampler pw(
      [&](double x) {
        return force_log_density(x, laws.alpha_pw, 1.0, laws.lambda_pw, laws.alpha_pw - 1.0);
      },
      12.0);
  const double sigma = laws.punch_pressure(rho) *
                       (1.0 + laws.pressure_noise * std::normal_distribution<double>()(random));
  const double pair_scale = sigma > 0.0 ? sigma * 4.0 * r * r : 1e-6;  // N, any positive scale
  ContactSet& c = frame.contacts;
  auto add = [&](int i, int j, double force, double n_h, double radius_star, bool mechanical) {
    double g = std::pow(force / n_h, 2.0 / 3.0) + (mechanical ? floor : 0.0);
    if (!mechanical) g = 0.25 * floor;  // below eps_tol
    double g_nl = 0.0;
    if (bed.law == "nonlocal") {  // part of the deformation is nonlocal, some gaps closed by it
      g_nl = 0.3 * g;
      g -= g_nl;
      if (std::uniform_real_distribution<double>()(random) < 0.05) {
        g_nl += 1.2 * g;
        g = -0.2 * g;
      }
    }
    const double p = mechanical ? force : n_h * std::pow(g + g_nl, 1.5);
    c.push_back(i, j, g, g_nl, p, std::sqrt(radius_star * (g + g_nl)));
  };
  // Face and edge neighbours with a larger index: (di, dj, dlayer), each pair once.
  static constexpr int kOffsets[9][3] = {{1, 0, 0}, {0, 1, 0},  {0, 0, 1}, {1, 1, 0}, {1, -1, 0},
                                         {1, 0, 1}, {-1, 0, 1}, {0, 1, 1}, {0, -1, 1}};
  std::uniform_real_distribution<double> uniform;
  for (int layer = 0; layer < bed.layers; ++layer) {
    for (int s = 0; s < per_layer; ++s) {
      const int i = static_cast<int>(std::lround(sites[static_cast<std::size_t>(s)].x() / (2 * r)));
      const int j = static_cast<int>(std::lround(sites[static_cast<std::size_t>(s)].y() / (2 * r)));
      for (const auto& o : kOffsets) {
        const int partner_layer = layer + o[2];
        const int partner_site = site_at(i + o[0], j + o[1]);
        if (partner_layer >= bed.layers || partner_site < 0) continue;
        const int a = index(layer, s), b = index(partner_layer, partner_site);
        const double u = uniform(random);
        if (u < q) {
          add(std::min(a, b), std::max(a, b), pair_scale * pp(random), n_pair, r / 2.0, true);
        } else if (u < q + 0.1 * (1.0 - q)) {
          add(std::min(a, b), std::max(a, b), 0.0, n_pair, r / 2.0, false);
        }
      }
    }
  }
  // Wall contacts: forces from the PW form, scaled so that their sums give the pressures.
  if (sigma > 0.0) {
    struct WallGroup {
      int wall;
      double total;  // N
      std::vector<int> particles;
    };
    WallGroup groups[3] = {{kLowerPunch, sigma * frame.die.punch_area(), {}},
                           {kUpperPunch, sigma * frame.die.punch_area(), {}},
                           {kDieWall, laws.wall_fraction * sigma * frame.die.wall_area(), {}}};
    for (int s = 0; s < per_layer; ++s) {
      groups[0].particles.push_back(index(0, s));
      groups[1].particles.push_back(index(bed.layers - 1, s));
      if (sites[static_cast<std::size_t>(s)].norm() > (bed.die_radius_radii - 3.0) * r) {
        for (int layer = 0; layer < bed.layers; ++layer)
          groups[2].particles.push_back(index(layer, s));
      }
    }
    for (WallGroup& group : groups) {
      // The middle particle's contact is below eps_tol: it carries (a little) load but is
      // not mechanical; the others share the group's total.
      const std::size_t idle = group.particles.size() / 2;
      std::vector<double> w;
      double sum = 0.0;
      for (std::size_t k = 0; k < group.particles.size(); ++k) {
        w.push_back(k == idle ? 0.0 : pw(random));
        sum += w.back();
      }
      for (std::size_t k = 0; k < group.particles.size(); ++k) {
        add(group.particles[k], group.wall, group.total * w[k] / sum, n_wall, r, k != idle);
      }
    }
  }
  return frame;
}

}  // namespace gcm::analysis::testing
