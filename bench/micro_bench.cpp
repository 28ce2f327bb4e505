// Microbenchmarks of the solver's kernels (and the analysis's bond order) on a compacted bed: a
// jittered FCC lattice of equal spheres (R = 0.125 mm, E = 7 GPa, nu = 0.35) filling a die, with
// centre spacing 0.99 x 2R, so that every sphere carries about 12 contacts (Z near 11.5 as in the
// issue's calibration). Sizes: 10k, 40k, 160k spheres.
//   build/release/bench/gcm_micro_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <random>

#include "gcm/analysis/bond_order.hpp"
#include "gcm/solver/contact_law.hpp"
#include "gcm/solver/deposition.hpp"
#include "gcm/solver/equilibrium.hpp"
#include "gcm/solver/mechanics.hpp"
#include "gcm/solver/neighbour_search.hpp"

namespace {

constexpr double kRadius = 1.25e-4;

struct Bed {
  gcm::Packing packing;
  gcm::Die die;
};

// FCC lattice with cubic cell a = 2 sqrt 2 x spacing, in a cylinder of aspect 1:1.
Bed compacted_bed(int target_count) {
  const double spacing = 0.99 * 2.0 * kRadius;
  const double cell = spacing * std::sqrt(2.0);
  const double die_radius = std::cbrt(target_count / (4.0 / (cell * cell * cell)) / (2.0 * M_PI));
  const double height = 2.0 * die_radius;
  const Eigen::Vector3d basis[4] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::mt19937_64 random(42);
  std::uniform_real_distribution<double> jitter(-0.01 * kRadius, 0.01 * kRadius);
  std::vector<Eigen::Vector3d> centres;
  const int span = static_cast<int>(die_radius / cell) + 1;
  for (int k = 0; k * cell < height; ++k) {
    for (int j = -span; j <= span; ++j) {
      for (int i = -span; i <= span; ++i) {
        for (const auto& b : basis) {
          Eigen::Vector3d x = (Eigen::Vector3d(i, j, k) + b) * cell;
          x.z() += 0.99 * kRadius;
          if (std::hypot(x.x(), x.y()) + 0.99 * kRadius > die_radius) continue;
          if (x.z() + 0.99 * kRadius > height) continue;
          centres.push_back(x + Eigen::Vector3d(jitter(random), jitter(random), jitter(random)));
        }
      }
    }
  }
  Bed bed;
  bed.packing.positions.resize(3, static_cast<Eigen::Index>(centres.size()));
  for (std::size_t p = 0; p < centres.size(); ++p) {
    bed.packing.positions.col(static_cast<Eigen::Index>(p)) = centres[p];
  }
  bed.packing.radii = Eigen::VectorXd::Constant(bed.packing.positions.cols(), kRadius);
  bed.packing.material.assign(centres.size(), 0);
  bed.packing.materials = {gcm::Material{.young_modulus = 7e9, .poisson_ratio = 0.35}};
  bed.die = gcm::Die{.radius = die_radius, .z_lower = 0.0, .z_upper = height};
  return bed;
}

const Bed& bed_of(int count) {
  static std::map<int, Bed> beds;
  auto it = beds.find(count);
  if (it == beds.end()) it = beds.emplace(count, compacted_bed(count)).first;
  return it->second;
}

void report(benchmark::State& state, const Bed& bed) {
  state.counters["particles"] = static_cast<double>(bed.packing.size());
}

void BM_NeighbourSearch(benchmark::State& state) {
  const Bed& bed = bed_of(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        gcm::solver::find_pairs(bed.packing.positions, bed.packing.radii, 0.3 * kRadius));
  }
  report(state, bed);
}

// Forces (and stiffness blocks unless `stiffness` is none) of the Hertz law on the bed.
void time_forces(benchmark::State& state, gcm::solver::Stiffness stiffness) {
  const Bed& bed = bed_of(static_cast<int>(state.range(0)));
  const auto law = gcm::solver::make_contact_law("hertz");
  gcm::solver::EquilibriumState eq(bed.packing, bed.die, *law, gcm::EquilibriumOptions{});
  for (auto _ : state) {
    gcm::solver::evaluate_mechanics(eq.network, eq.nonlocal, stiffness, eq.mechanics);
    benchmark::DoNotOptimize(eq.mechanics.energy);
  }
  report(state, bed);
  state.counters["contacts"] = eq.mechanics.active_contacts;
}

void BM_ForceAndStiffness(benchmark::State& state) {
  time_forces(state, gcm::solver::Stiffness::convex);
}

// The two kernels of a FIRE iteration: the kinematics of every candidate contact
// (ContactNetwork::update) and the forces without stiffness (Stiffness::none).
void BM_KinematicsUpdate(benchmark::State& state) {
  const Bed& bed = bed_of(static_cast<int>(state.range(0)));
  const auto law = gcm::solver::make_contact_law("hertz");
  gcm::solver::EquilibriumState eq(bed.packing, bed.die, *law, gcm::EquilibriumOptions{});
  for (auto _ : state) {
    eq.network.update(eq.positions, eq.die);
    benchmark::DoNotOptimize(eq.network.gap.data());
  }
  report(state, bed);
  state.counters["candidates"] = eq.network.size();
}

void BM_ForceEvaluation(benchmark::State& state) {
  time_forces(state, gcm::solver::Stiffness::none);
}

void BM_HessianProduct(benchmark::State& state) {
  const Bed& bed = bed_of(static_cast<int>(state.range(0)));
  const auto law = gcm::solver::make_contact_law("hertz");
  gcm::solver::EquilibriumState eq(bed.packing, bed.die, *law, gcm::EquilibriumOptions{});
  gcm::solver::evaluate_mechanics(eq.network, eq.nonlocal, gcm::solver::Stiffness::convex,
                                  eq.mechanics);
  const Eigen::VectorXd v = Eigen::VectorXd::Ones(3 * bed.packing.size());
  Eigen::VectorXd y;
  for (auto _ : state) {
    gcm::solver::apply_hessian(eq.network, eq.mechanics, v, y);
    benchmark::DoNotOptimize(y.data());
  }
  report(state, bed);
}

void BM_NonlocalFixedPoint(benchmark::State& state) {
  const Bed& bed = bed_of(static_cast<int>(state.range(0)));
  const auto law = gcm::solver::make_contact_law("nonlocal");
  gcm::solver::EquilibriumState eq(bed.packing, bed.die, *law, gcm::EquilibriumOptions{});
  int iterations = 0;
  for (auto _ : state) {
    std::vector<double> nonlocal(eq.network.size(), 0.0);
    iterations = law->solve_nonlocal(eq.network, nonlocal).iterations;
    benchmark::DoNotOptimize(nonlocal.data());
  }
  report(state, bed);
  state.counters["iterations"] = iterations;
}

// A re-solve from the solution: one build of A and one product, as the loose solves of a
// FIRE relaxation (one to three iterations each) mostly are.
void BM_NonlocalResolve(benchmark::State& state) {
  const Bed& bed = bed_of(static_cast<int>(state.range(0)));
  const auto law = gcm::solver::make_contact_law("nonlocal");
  gcm::solver::EquilibriumState eq(bed.packing, bed.die, *law, gcm::EquilibriumOptions{});
  std::vector<double> nonlocal(eq.network.size(), 0.0);
  law->solve_nonlocal(eq.network, nonlocal);
  int iterations = 0;
  for (auto _ : state) {
    iterations = law->solve_nonlocal(eq.network, nonlocal).iterations;
    benchmark::DoNotOptimize(nonlocal.data());
  }
  report(state, bed);
  state.counters["iterations"] = iterations;
}

// A by rows (build_compliance), as the coupled tangent builds it once per Newton step:
// the per-particle pairs of the fixed point, then scattered into both rows of each.
void BM_ComplianceBuild(benchmark::State& state) {
  const Bed& bed = bed_of(static_cast<int>(state.range(0)));
  const auto law = gcm::solver::make_contact_law("nonlocal");
  gcm::solver::EquilibriumState eq(bed.packing, bed.die, *law, gcm::EquilibriumOptions{});
  gcm::solver::Compliance compliance;
  for (auto _ : state) {
    law->build_compliance(eq.network, compliance);
    benchmark::DoNotOptimize(compliance.value.data());
  }
  report(state, bed);
  state.counters["entries"] = static_cast<double>(compliance.value.size());
}

// One Newton step: evaluation, preconditioner and the truncated CG solve.
void BM_NewtonStep(benchmark::State& state) {
  const Bed& bed = bed_of(static_cast<int>(state.range(0)));
  const auto law = gcm::solver::make_contact_law("hertz");
  gcm::EquilibriumOptions options;
  options.max_iterations = 1;
  options.relaxation_iterations = 0;
  int cg = 0;
  for (auto _ : state) {
    state.PauseTiming();
    gcm::solver::EquilibriumState eq(bed.packing, bed.die, *law, options);
    state.ResumeTiming();
    cg = gcm::solver::solve_equilibrium(eq, *law, options).linear_iterations;
  }
  report(state, bed);
  state.counters["cg_iterations"] = cg;
}

#define GCM_SIZES Arg(10000)->Arg(40000)->Arg(160000)->Unit(benchmark::kMillisecond)
// gcm-analyze's per-frame structure: q6 and the crystal-like particles (k = 12).
void BM_BondOrder(benchmark::State& state) {
  const Bed& bed = bed_of(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(gcm::analysis::bond_order(bed.packing, {}).q.data());
  }
  report(state, bed);
}

// Ballistic deposition of the paper's bed scaled to N spheres (10 mm die at 40,000, the
// die's diameter as (N / 40,000)^(1/3)); the target is 5 s at 40,000 spheres.
void BM_Deposition(benchmark::State& state) {
  const int count = static_cast<int>(state.range(0));
  const Eigen::VectorXd radii = Eigen::VectorXd::Constant(count, kRadius);
  const gcm::solver::DepositionOptions options{.die_radius = 5e-3 * std::cbrt(count / 40000.0),
                                               .seed = 1};
  Eigen::Matrix3Xd positions;
  for (auto _ : state) {
    const auto summary = gcm::solver::deposit_ballistic(radii, options, positions);
    if (!summary.ok()) state.SkipWithError("the deposition failed");
    benchmark::DoNotOptimize(positions.data());
  }
  state.counters["particles"] = count;
}

BENCHMARK(BM_Deposition)->GCM_SIZES;
BENCHMARK(BM_NeighbourSearch)->GCM_SIZES;
BENCHMARK(BM_KinematicsUpdate)->GCM_SIZES;
BENCHMARK(BM_ForceEvaluation)->GCM_SIZES;
BENCHMARK(BM_ForceAndStiffness)->GCM_SIZES;
BENCHMARK(BM_HessianProduct)->GCM_SIZES;
BENCHMARK(BM_NonlocalFixedPoint)->GCM_SIZES;
BENCHMARK(BM_NonlocalResolve)->GCM_SIZES;
BENCHMARK(BM_ComplianceBuild)->GCM_SIZES;
BENCHMARK(BM_NewtonStep)->GCM_SIZES;
BENCHMARK(BM_BondOrder)->GCM_SIZES;

}  // namespace

BENCHMARK_MAIN();
