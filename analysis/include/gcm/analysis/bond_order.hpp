#pragma once
// Local bond-orientational order: how far compaction has crystallised a bed. Not in the
// paper's analysis; gcm adds it because flat die walls nucleate crystals in monodisperse
// frictionless packings (the paper: "monodisperse systems are prone to crystallization"),
// and a crystallised bed has a different Z-bar and different force statistics.
//
// Steinhardt, Nelson & Ronchetti (1983) with the crystal-like bonds of ten Wolde,
// Ruiz-Montero & Frenkel (1996). For particle i and its k nearest neighbours j (centre
// distance; ties broken by the k-d tree, deterministically):
//
//   q_lm(i) = (1/k) sum_j Y_lm(r_ij / |r_ij|),   m = -l ... l,
//   q_l(i)  = sqrt(4 pi / (2l + 1) sum_m |q_lm(i)|^2),
//   s_ij    = Re sum_m q_lm(i) q_lm(j)^* / (|q_l.(i)| |q_l.(j)|)   (norms over m),
//
// bond i-j is crystal-like when s_ij > bond_threshold, and i is crystal-like when at least
// min_crystal_bonds of its k bonds are. With l = 6, k = 12 (the defaults): perfect FCC
// has q6 = 0.5745 and HCP 0.4848, every particle of either crystal-like; an ideal gas has
// mean q6 near 0.28 (1/sqrt(12) in rms) and almost no crystal-like particle.
//
//   const BondOrder order = bond_order(frame.packing, {});
//   const StructureStatistics s = structure_statistics(order, bulk);
#include <span>
#include <string>
#include <vector>

#include "gcm/core/packing.hpp"

namespace gcm::analysis {

struct BondOrderOptions {
  int degree = 6;               ///< l, [1, 12]
  int neighbours = 12;          ///< k nearest neighbours, [1, 64]
  double bond_threshold = 0.7;  ///< s_ij above this: a crystal-like bond, (-1, 1)
  int min_crystal_bonds = 7;    ///< crystal-like bonds that make a crystal-like particle, [1, k]
  /// Empty when valid, else a message naming the first bad field and its range.
  std::string validate() const;
};

/// Per particle: q_l and whether it is crystal-like. A packing with no more than k
/// particles has no k-neighbourhoods: q_l is NaN and nothing is crystal-like.
struct BondOrder {
  std::vector<double> q{};      ///< q_l(i), in [0, 1]
  std::vector<char> crystal{};  ///< 1 if crystal-like
};

/// q_l and the crystal-like particles of a packing. Throws std::invalid_argument on
/// invalid options. O(N k (log N + l^2)) time (GSL fills the whole l' <= l table),
/// O(N (k + l)) memory.
BondOrder bond_order(const Packing& packing, const BondOrderOptions& options);

struct StructureStatistics {
  // Over the particles with a defined q_l (all of them unless the packing has no more
  // than k particles); NaN when there is none.
  double mean_bond_order = 0.0;            ///< mean q_l over the bulk
  double crystal_fraction = 0.0;           ///< crystal-like fraction of the bulk
  double boundary_crystal_fraction = 0.0;  ///< the same over the others (within Gap of a wall)
  int bulk_particles = 0;
  int boundary_particles = 0;
};

/// The statistics above, bulk[i] != 0 selecting the bulk. Sizes must agree. O(N).
StructureStatistics structure_statistics(const BondOrder& order, std::span<const char> bulk);

}  // namespace gcm::analysis
