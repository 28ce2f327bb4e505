#include "gcm/analysis/bond_order.hpp"

#include <fmt/format.h>
#include <gsl/gsl_sf_legendre.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <nanoflann.hpp>
#include <numbers>
#include <stdexcept>

namespace gcm::analysis {
namespace {

// nanoflann's view of the 3 x N centres.
struct Centres {
  const Eigen::Matrix3Xd& x;
  std::size_t kdtree_get_point_count() const { return static_cast<std::size_t>(x.cols()); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return x(static_cast<Eigen::Index>(dim), static_cast<Eigen::Index>(i));
  }
  template <class Box>
  bool kdtree_get_bbox(Box& /*box*/) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Centres>,
                                                 Centres, 3, std::size_t>;

}  // namespace

std::string BondOrderOptions::validate() const {
  if (degree < 1 || degree > 12) return fmt::format("degree {} is not in [1, 12]", degree);
  if (neighbours < 1 || neighbours > 64) {
    return fmt::format("neighbours {} is not in [1, 64]", neighbours);
  }
  if (!(bond_threshold > -1.0 && bond_threshold < 1.0)) {
    return fmt::format("bond_threshold {} is not in (-1, 1)", bond_threshold);
  }
  if (min_crystal_bonds < 1 || min_crystal_bonds > neighbours) {
    return fmt::format("min_crystal_bonds {} is not in [1, neighbours = {}]", min_crystal_bonds,
                       neighbours);
  }
  return {};
}

BondOrder bond_order(const Packing& packing, const BondOrderOptions& options) {
  if (std::string bad = options.validate(); !bad.empty()) {
    throw std::invalid_argument(fmt::format("bond order options: {}", bad));
  }
  const auto n = static_cast<std::size_t>(packing.size());
  const auto k = static_cast<std::size_t>(options.neighbours);
  const auto l = static_cast<std::size_t>(options.degree);
  BondOrder order;
  order.q.assign(n, std::numeric_limits<double>::quiet_NaN());
  order.crystal.assign(n, 0);
  if (n <= k) return order;

  const Centres centres{packing.positions};
  Tree tree(3, centres, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  tree.buildIndex();

  // q_lm for m = 0 ... l only: q_l,-m = (-1)^m conj(q_lm) for real directions, so the
  // sums over m = -l ... l are the m = 0 term plus twice the real part of the others.
  const std::size_t width = l + 1;
  std::vector<std::complex<double>> qlm(n * width);
  std::vector<std::size_t> neighbour(n * k);
  std::vector<double> legendre(gsl_sf_legendre_array_n(l));
  std::vector<std::size_t> found(k + 1);
  std::vector<double> distance2(k + 1);
  const std::size_t row = gsl_sf_legendre_array_index(l, 0);
  std::vector<double> norm(n);  // |q_l.(i)| over m = -l ... l, for the bonds below
  for (std::size_t i = 0; i < n; ++i) {
    const double query[3] = {packing.positions(0, static_cast<Eigen::Index>(i)),
                             packing.positions(1, static_cast<Eigen::Index>(i)),
                             packing.positions(2, static_cast<Eigen::Index>(i))};
    // k + 1: the particle itself comes first (distance 0), unless it shares its centre
    // with another; drop i wherever it is, else the farthest.
    found.resize(k + 1);
    tree.knnSearch(query, k + 1, found.data(), distance2.data());
    const auto self = std::find(found.begin(), found.end(), i);
    if (self != found.end()) found.erase(self);
    found.resize(k);
    std::complex<double>* q = &qlm[i * width];
    for (std::size_t b = 0; b < k; ++b) {
      const std::size_t j = found[b];
      neighbour[i * k + b] = j;
      const Eigen::Vector3d r = packing.positions.col(static_cast<Eigen::Index>(j)) -
                                packing.positions.col(static_cast<Eigen::Index>(i));
      const double length = r.norm();
      const double planar = std::sqrt(r[0] * r[0] + r[1] * r[1]);  // no overflow at these scales
      const double cos_theta = length > 0.0 ? std::clamp(r[2] / length, -1.0, 1.0) : 1.0;
      // e^{i phi}; on the axis every m > 0 harmonic vanishes, so any phase will do.
      const std::complex<double> phase =
          planar > 0.0 ? std::complex<double>(r[0] / planar, r[1] / planar) : 1.0;
      gsl_sf_legendre_array(GSL_SF_LEGENDRE_SPHARM, l, cos_theta, legendre.data());
      std::complex<double> power = 1.0;  // e^{i m phi}
      for (std::size_t m = 0; m <= l; ++m) {
        q[m] += legendre[row + m] * power;
        power *= phase;
      }
    }
    double norm2 = 0.0;
    for (std::size_t m = 0; m <= l; ++m) {
      q[m] /= static_cast<double>(k);
      norm2 += (m == 0 ? 1.0 : 2.0) * std::norm(q[m]);
    }
    norm[i] = std::sqrt(norm2);
    order.q[i] = std::sqrt(4.0 * std::numbers::pi / (2.0 * options.degree + 1.0)) * norm[i];
  }

  // Crystal-like bonds from the normalised q_l. vectors.
  for (std::size_t i = 0; i < n; ++i) {
    int bonds = 0;
    for (std::size_t b = 0; b < k; ++b) {
      const std::size_t j = neighbour[i * k + b];
      if (!(norm[i] > 0.0 && norm[j] > 0.0)) continue;
      double s = 0.0;
      for (std::size_t m = 0; m <= l; ++m) {
        s += (m == 0 ? 1.0 : 2.0) * (qlm[i * width + m] * std::conj(qlm[j * width + m])).real();
      }
      if (s / (norm[i] * norm[j]) > options.bond_threshold) ++bonds;
    }
    order.crystal[i] = bonds >= options.min_crystal_bonds ? 1 : 0;
  }
  return order;
}

StructureStatistics structure_statistics(const BondOrder& order, std::span<const char> bulk) {
  if (order.q.size() != bulk.size() || order.crystal.size() != bulk.size()) {
    throw std::invalid_argument("structure_statistics: bond order and bulk mask disagree in size");
  }
  StructureStatistics s;
  double q_sum = 0.0;
  long bulk_defined = 0, boundary_defined = 0, bulk_crystal = 0, boundary_crystal = 0;
  for (std::size_t i = 0; i < bulk.size(); ++i) {
    const bool defined = !std::isnan(order.q[i]);
    if (bulk[i]) {
      ++s.bulk_particles;
      if (!defined) continue;
      ++bulk_defined;
      q_sum += order.q[i];
      bulk_crystal += order.crystal[i];
    } else {
      ++s.boundary_particles;
      if (!defined) continue;
      ++boundary_defined;
      boundary_crystal += order.crystal[i];
    }
  }
  auto ratio = [](double part, long whole) {
    return whole > 0 ? part / static_cast<double>(whole) : std::numeric_limits<double>::quiet_NaN();
  };
  s.mean_bond_order = ratio(q_sum, bulk_defined);
  s.crystal_fraction = ratio(static_cast<double>(bulk_crystal), bulk_defined);
  s.boundary_crystal_fraction = ratio(static_cast<double>(boundary_crystal), boundary_defined);
  return s;
}

}  // namespace gcm::analysis
