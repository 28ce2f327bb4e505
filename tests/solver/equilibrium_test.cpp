// Static equilibrium: the column of docs/physics.md §7 V5, and compaction of a loose bed
// through jamming with both laws (residual, equal punch forces, determinism).
#include "gcm/solver/equilibrium.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>

#include "fixtures.hpp"
#include "gcm/solver/compaction.hpp"
#include "gcm/solver/contact_law.hpp"
#include "gcm/solver/deposition.hpp"
#include "gcm/solver/stop_request.hpp"
#include "reduction.hpp"

namespace gcm::solver {
namespace {

using test::kRadius;

struct ColumnCase {
  const char* law;
  double approach_mm;  // per sphere at P = 1 N, docs/physics.md §7 V5
  double wall_overlap_mm;
  double pair_overlap_mm;
};

class Column : public ::testing::TestWithParam<ColumnCase> {};

// A column of 4 spheres between the punches compressed by 4 x the V5 approach carries
// exactly 1 N through every contact; the solver starts from evenly spaced centres.
TEST_P(Column, CarriesOneNewtonV5) {
  const ColumnCase row = GetParam();
  const int count = 4;
  const double approach = row.approach_mm * 1e-3;
  const double height = 2 * kRadius * count - count * approach;
  Eigen::Matrix3Xd x = Eigen::Matrix3Xd::Zero(3, count);
  for (int k = 0; k < count; ++k) x(2, k) = (k + 0.5) * height / count;
  const Packing packing = test::packing_of(x, 0.35);
  const Die die{.radius = 5 * kRadius, .z_lower = 0.0, .z_upper = height};
  const auto law = make_contact_law(row.law);
  EquilibriumState state(packing, die, *law, EquilibriumOptions{});
  const EquilibriumSummary summary = solve_equilibrium(state, *law, EquilibriumOptions{});
  ASSERT_TRUE(summary.converged()) << summary.brief_report() << " " << summary.message;
  int checked = 0;
  for (int c = 0; c < state.network.size(); ++c) {
    if (state.mechanics.force[c] == 0.0) continue;
    ++checked;
    // The table gives 7 digits: 1e-6 relative.
    EXPECT_NEAR(state.mechanics.force[c], 1.0, 1e-6);
    const double overlap =
        is_wall(state.network.second[c]) ? row.wall_overlap_mm : row.pair_overlap_mm;
    // The table's overlaps are geometric (g): they add up to the total approach.
    EXPECT_NEAR(state.network.gap[c] * 1e3, overlap, 1e-6 * overlap);
  }
  EXPECT_EQ(checked, count + 1);
  EXPECT_LE(summary.residual, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    PhysicsV5, Column,
    ::testing::Values(ColumnCase{"hertz", 8.270534e-3, 4.135267e-3, 8.270534e-3},
                      ColumnCase{"nonlocal", 7.705761e-3, 3.852881e-3, 7.705761e-3}));

// The V5 column solved by preconditioned L-BFGS from displaced centres, with a rattler
// beside it (a sphere 3 R off the axis, clear of the column and the wall): each contact
// carries the 1 N of
// V5 (1e-6, the table's digits), and the rattler, which no force reaches and whose block
// of the preconditioner couples to nothing, stays exactly where it was.
TEST(PreconditionedLbfgs, ColumnWithARattlerCarriesOneNewtonV5) {
  const int count = 4;
  const double approach = 8.270534e-6;  // Hertz, docs/physics.md §7 V5
  const double height = 2 * kRadius * count - count * approach;
  Eigen::Matrix3Xd x = Eigen::Matrix3Xd::Zero(3, count + 1);
  // Evenly spaced centres are the equilibrium: the solve starts with them moved along the
  // axis by 0.3 of the approach, alternately up and down.
  for (int k = 0; k < count; ++k) {
    x(2, k) = (k + 0.5) * height / count + (k % 2 == 0 ? 0.3 : -0.3) * approach;
  }
  x.col(count) = Eigen::Vector3d(3 * kRadius, 0.0, 0.5 * height);
  const Packing packing = test::packing_of(x, 0.35);
  const Die die{.radius = 5 * kRadius, .z_lower = 0.0, .z_upper = height};
  const auto law = make_contact_law("hertz");
  EquilibriumOptions options;
  options.strategy = EquilibriumStrategy::preconditioned_lbfgs;
  EquilibriumState state(packing, die, *law, options);
  const EquilibriumSummary summary = solve_equilibrium(state, *law, options);
  ASSERT_TRUE(summary.converged()) << summary.brief_report() << " " << summary.message;
  EXPECT_GT(summary.factorizations, 0) << "L-BFGS must have solved it, not FIRE-Newton";
  EXPECT_EQ(summary.relaxation_iterations, 0);
  int loaded = 0;
  for (int c = 0; c < state.network.size(); ++c) {
    if (state.mechanics.force[c] == 0.0) continue;
    ++loaded;
    EXPECT_NEAR(state.mechanics.force[c], 1.0, 1e-6);
  }
  EXPECT_EQ(loaded, count + 1);
  EXPECT_TRUE(state.positions.col(count) == x.col(count)) << state.positions.col(count);
}

// A solve that goes on from another (a later substep, a strategy handing over) reports the
// later one's end and criterion with every count and time of both summed.
TEST(EquilibriumSummary, AccumulateSumsEveryCountAndKeepsTheLaterEnd) {
  EquilibriumSummary total;
  total.iterations = 1;
  total.rejected_steps = 2;
  total.force_evaluations = 3;
  total.factorizations = 4;
  total.linear_iterations = 5;
  total.nonlocal_iterations = 6;
  total.tangent_iterations = 7;
  total.tangent_failures = 8;
  total.neighbour_rebuilds = 9;
  total.relaxation_phases = 10;
  total.relaxation_iterations = 11;
  total.seconds = 12.0;
  total.seconds_linear = 13.0;
  total.seconds_nonlocal = 14.0;
  total.termination = Termination::stalled;
  EquilibriumSummary part = total;
  part.termination = Termination::converged;
  part.residual = 1e-10;
  accumulate(total, part);
  EXPECT_EQ(total.termination, Termination::converged);
  EXPECT_EQ(total.residual, 1e-10);
  for (int count :
       {total.iterations / 1, total.rejected_steps / 2, total.force_evaluations / 3,
        total.factorizations / 4, total.linear_iterations / 5, total.nonlocal_iterations / 6,
        total.tangent_iterations / 7, total.tangent_failures / 8, total.neighbour_rebuilds / 9,
        total.relaxation_phases / 10, total.relaxation_iterations / 11}) {
    EXPECT_EQ(count, 2);
  }
  EXPECT_EQ(total.seconds, 24.0);
  EXPECT_EQ(total.seconds_linear, 26.0);
  EXPECT_EQ(total.seconds_nonlocal, 28.0);
}

// The mirror identity of V5: a pair at overlap g carries the force of a wall contact
// at g/2 for equal spheres. Checked through the Hertz column numbers above, here
// directly on the coefficients' consequence: the wall overlap is half the pair overlap.

struct BedCase {
  const char* law;
  double nu;
  bool coupled = false;  // EquilibriumOptions::coupled_tangent
  EquilibriumStrategy strategy = EquilibriumStrategy::fire_newton;
};

class CompactionThroughJamming : public ::testing::TestWithParam<BedCase> {};

constexpr EquilibriumStrategy kLbfgs = EquilibriumStrategy::preconditioned_lbfgs;

// A loose jittered bed (rho about 0.40) compacted to rho = 0.75 in 8 steps passes
// through jamming: every step must converge to the default criterion, with equal
// upper and lower punch forces.
TEST_P(CompactionThroughJamming, EveryStepConverges) {
  const BedCase row = GetParam();
  const double die_radius = 4.2 * kRadius;
  const Packing bed = test::loose_lattice(6, die_radius, 2.15, 0.06, row.nu, 7);
  const Die die = test::die_around(bed, die_radius);
  const auto law = make_contact_law(row.law);
  EquilibriumOptions options;
  options.coupled_tangent = row.coupled;
  options.strategy = row.strategy;
  CompactionOptions compaction;
  compaction.steps = 8;
  compaction.final_relative_density = 0.75;
  const std::vector<double> heights = punch_schedule(bed, die, compaction);
  Frame frame = initial_frame(bed, die, *law, options);
  int factorized_steps = 0;
  for (int step = 1; step <= compaction.steps; ++step) {
    Frame next;
    StepReport report;
    ASSERT_TRUE(compaction_step(frame, bed.materials, heights[step], *law, compaction, options,
                                next, report))
        << "step " << step << ": " << report.equilibrium.message;
    if (report.equilibrium.factorizations > 0) ++factorized_steps;
    EXPECT_LE(report.equilibrium.max_net_force, report.equilibrium.force_threshold);
    if (!report.equilibrium.floor_criterion) {
      EXPECT_LE(report.equilibrium.residual, options.force_tolerance);
      EXPECT_NEAR(report.lower_punch_force / report.upper_punch_force, 1.0, 1e-6) << step;
    }
    // FIRE freezes gNL between solves: the frame must be an equilibrium of gNL solved
    // afresh (from 0, to the law's 1e-12) at its positions, not of a stale one. The
    // re-solve moves the forces by about 1e-12 of themselves; 0.1 % of slack on the
    // criterion is far above that and far below a stale gNL's error (without the solve
    // after accepted Newton steps, steps 5-7 fail by 3-5 decades).
    Packing at_frame = next.packing;
    at_frame.materials = bed.materials;
    EquilibriumState fresh(at_frame, next.die, *law, options);
    ASSERT_TRUE(evaluate_state(fresh, *law).converged) << step;
    EXPECT_LE(fresh.mechanics.max_net_force(), 1.001 * report.equilibrium.force_threshold)
        << "step " << step;
    frame = std::move(next);
  }
  EXPECT_NEAR(frame.relative_density, 0.75, 1e-9);
  EXPECT_GT(frame.contacts.size(), 2 * bed.size()) << "the final bed must be jammed";
  // The loaded steps go through the strategy (unloaded ones through fire_newton).
  if (row.strategy == kLbfgs) {
    EXPECT_GE(factorized_steps, 1);
  }
}

INSTANTIATE_TEST_SUITE_P(
    BothLaws, CompactionThroughJamming,
    ::testing::Values(BedCase{"hertz", 0.35}, BedCase{"nonlocal", 0.35}, BedCase{"nonlocal", 0.45},
                      BedCase{"nonlocal", 0.35, true}, BedCase{"nonlocal", 0.45, true},
                      BedCase{"hertz", 0.35, false, kLbfgs},
                      BedCase{"nonlocal", 0.35, false, kLbfgs}),
    [](const auto& row) {
      return std::string(row.param.law) + (row.param.nu < 0.4 ? "_nu035" : "_nu045") +
             (row.param.coupled ? "_coupled" : "") + (row.param.strategy == kLbfgs ? "_lbfgs" : "");
    });

// Without FIRE (budget 0) Newton cannot take a loose bed to rho = 0.75 in one step: the
// solve must say it stalled after kNoProgressSteps (20) steps without progress instead
// of grinding on to max_iterations, and must not claim convergence.
TEST(Equilibrium, StalledNewtonWithoutFireBudgetGivesUpEarly) {
  const double die_radius = 4.2 * kRadius;
  const Packing bed = test::loose_lattice(6, die_radius, 2.15, 0.06, 0.35, 7);
  const Die die = test::die_around(bed, die_radius);
  const auto law = make_contact_law("hertz");
  EquilibriumOptions options;
  options.relaxation_iterations = 0;
  options.max_iterations = 200;
  CompactionOptions compaction;
  compaction.steps = 1;
  compaction.final_relative_density = 0.75;
  compaction.max_bisections = 0;
  const std::vector<double> heights = punch_schedule(bed, die, compaction);
  const Frame frame = initial_frame(bed, die, *law, options);
  Frame next;
  StepReport report;
  EXPECT_FALSE(
      compaction_step(frame, bed.materials, heights[1], *law, compaction, options, next, report));
  const EquilibriumSummary& summary = report.equilibrium;
  EXPECT_EQ(summary.termination, Termination::stalled) << summary.message;
  EXPECT_LT(summary.iterations, options.max_iterations);
  EXPECT_GT(summary.max_net_force, summary.force_threshold);
  EXPECT_NE(summary.message.find("FIRE budget"), std::string::npos) << summary.message;
}

// The staggered nonlocal Newton (gNL frozen over a step) can converge linearly at a rate
// near 1 with every step accepted and uncapped: on the 100-sphere bed of
// `reproduce-paper.sh --spheres 100` (nonlocal, nu 0.35, the paper's 125 steps to rho = 1)
// step 67 (rho 0.5824 -> 0.5866) lowered the residual by 1.5 % per step, ran out of its
// 200 Newton steps in every bisection and failed the run. Slow steps now count like
// capped ones and hand the solve to FIRE. Every step to step 70 must converge.
TEST(Equilibrium, SlowStaggeredNewtonHandsOverToFire) {
  const int count = 100;
  const double die_radius = 0.5 * 0.01 * std::cbrt(count / 40000.0);
  Packing bed;
  bed.radii = Eigen::VectorXd::Constant(count, kRadius);
  bed.materials = {Material{.young_modulus = test::kYoungModulus, .poisson_ratio = 0.35}};
  bed.material.assign(count, 0);
  const DepositionOptions deposition{.die_radius = die_radius, .seed = 1};
  ASSERT_TRUE(deposit_ballistic(bed.radii, deposition, bed.positions).ok());
  const double low = (bed.positions.row(2).transpose() - bed.radii).minCoeff();
  const double high = (bed.positions.row(2).transpose() + bed.radii).maxCoeff();
  const Die die{.radius = die_radius, .z_lower = low, .z_upper = high};
  const auto law = make_contact_law("nonlocal");
  EquilibriumOptions options;
  options.threads = 1;
  options.coupled_tangent = false;  // the staggered model, whose Newton was slow
  CompactionOptions compaction;     // 125 steps to rho = 1, as the paper's configs
  const std::vector<double> heights = punch_schedule(bed, die, compaction);
  Frame frame = initial_frame(bed, die, *law, options);
  int slow_handovers = 0;
  double punch_force = 0.0;
  for (int step = 1; step <= 70; ++step) {
    Frame next;
    StepReport report;
    ASSERT_TRUE(compaction_step(frame, bed.materials, heights[step], *law, compaction, options,
                                next, report))
        << "step " << step << ": " << report.equilibrium.message;
    if (step == 67) slow_handovers = report.equilibrium.relaxation_phases;
    punch_force = report.upper_punch_force;
    frame = std::move(next);
  }
  EXPECT_GT(punch_force, 1.0) << "the bed must carry load (N) by step 70";
  EXPECT_GT(slow_handovers, 0) << "step 67 must reach FIRE";
}

// One step of the loose bed (rho about 0.40) from its unloaded first frame to rho, with
// a FIRE budget of `budget` iterations and up to `max_bisections` bisections.
StepReport one_step_from_unloaded_bed(double rho, int budget, int max_bisections = 0) {
  const double die_radius = 4.2 * kRadius;
  const Packing bed = test::loose_lattice(6, die_radius, 2.15, 0.06, 0.35, 7);
  const Die die = test::die_around(bed, die_radius);
  const auto law = make_contact_law("hertz");
  EquilibriumOptions options;
  options.relaxation_iterations = budget;
  CompactionOptions compaction;
  compaction.steps = 1;
  compaction.final_relative_density = rho;
  compaction.max_bisections = max_bisections;
  const std::vector<double> heights = punch_schedule(bed, die, compaction);
  const Frame frame = initial_frame(bed, die, *law, options);
  Frame next;
  StepReport report;
  compaction_step(frame, bed.materials, heights[1], *law, compaction, options, next, report);
  return report;
}

// Below jamming the harmonic relaxation goes on past its first window (here the whole
// FIRE budget of 50 iterations) while it removes overlaps, and alone reaches the
// absolute floor: no Newton step, no Hertz FIRE (the budget was spent).
TEST(Equilibrium, HarmonicRelaxationEarnsWindowsWhileItRemovesOverlaps) {
  const int budget = 50;
  const StepReport report = one_step_from_unloaded_bed(0.5, budget);
  const EquilibriumSummary& summary = report.equilibrium;
  ASSERT_TRUE(summary.converged()) << summary.message;
  EXPECT_TRUE(summary.floor_criterion);
  EXPECT_EQ(summary.iterations, 0);
  EXPECT_EQ(summary.relaxation_phases, 0);
  EXPECT_GT(summary.relaxation_iterations, budget);
}

// Past jamming the surrogate keeps a positive energy: it stops earning windows (else the
// solve would not end) and Newton finishes on the law's relative criterion.
TEST(Equilibrium, JammedBedLeavesTheHarmonicRelaxationForNewton) {
  const StepReport report = one_step_from_unloaded_bed(0.75, 50000);
  const EquilibriumSummary& summary = report.equilibrium;
  ASSERT_TRUE(summary.converged()) << summary.message;
  EXPECT_FALSE(summary.floor_criterion);
  EXPECT_GT(summary.iterations, 0);
  EXPECT_LE(summary.residual, 1e-9);
}

// A stop request ends a solve that has not converged as interrupted, without bisection
// (3 allowed: a bisected step would report 8 substeps); once withdrawn, the same step
// converges.
TEST(Equilibrium, StopRequestInterruptsWithoutBisection) {
  request_stop();
  const StepReport stopped = one_step_from_unloaded_bed(0.75, 50000, 3);
  clear_stop_request();
  EXPECT_EQ(stopped.equilibrium.termination, Termination::interrupted);
  EXPECT_FALSE(stopped.equilibrium.converged());
  EXPECT_EQ(stopped.substeps, 1);
  EXPECT_EQ(stopped.equilibrium.relaxation_iterations, 0);
  EXPECT_TRUE(one_step_from_unloaded_bed(0.75, 50000).equilibrium.converged());
}

// Compacts `bed` through the schedule step by step; the last frame, with the rebuilds
// summed over the steps and the last step's report.
struct Compacted {
  Frame frame;
  int rebuilds = 0;
  StepReport last_step;
};
Compacted compact(const Packing& bed, const Die& die, const ContactLaw& law,
                  const CompactionOptions& compaction, const EquilibriumOptions& options) {
  const std::vector<double> heights = punch_schedule(bed, die, compaction);
  Compacted result;
  result.frame = initial_frame(bed, die, law, options);
  for (int step = 1; step <= compaction.steps; ++step) {
    Frame next;
    EXPECT_TRUE(compaction_step(result.frame, bed.materials, heights[step], law, compaction,
                                options, next, result.last_step))
        << "step " << step;
    result.rebuilds += result.last_step.equilibrium.neighbour_rebuilds;
    result.frame = std::move(next);
  }
  return result;
}

// Compacts a small bed through jamming on 1 and 2 threads, with both tangents of the
// nonlocal law and with Hertz, and expects the same positions, contact forces and punch
// sums bit for bit.
void expect_thread_count_does_not_change_bits() {
  const double die_radius = 4.2 * kRadius;
  const Packing bed = test::loose_lattice(4, die_radius, 2.15, 0.06, 0.35, 3);
  const Die die = test::die_around(bed, die_radius);
  CompactionOptions compaction;
  compaction.steps = 4;
  compaction.final_relative_density = 0.78;  // the last step starts loaded
  struct Case {
    const char* law;
    bool coupled;
    EquilibriumStrategy strategy = EquilibriumStrategy::fire_newton;
  };
  for (const auto& [law_name, coupled, strategy] :
       {Case{"nonlocal", false}, Case{"nonlocal", true}, Case{"hertz", false},
        Case{"hertz", false, kLbfgs}, Case{"nonlocal", false, kLbfgs}}) {
    const auto law = make_contact_law(law_name);
    std::vector<Compacted> results;
    for (int threads : {1, 2}) {
      EquilibriumOptions options;
      options.threads = threads;
      options.coupled_tangent = coupled;
      options.strategy = strategy;
      results.push_back(compact(bed, die, *law, compaction, options));
    }
    omp_set_num_threads(omp_get_num_procs());
    const Frame &a = results[0].frame, &b = results[1].frame;
    const std::string which =
        fmt::format("{}, coupled {}, {}", law_name, coupled, to_string(strategy));
    EXPECT_GT(a.contacts.size(), 0) << which;
    if (strategy == kLbfgs) {
      EXPECT_GT(results[0].last_step.equilibrium.factorizations, 0) << which;
    }
    EXPECT_TRUE(a.packing.positions == b.packing.positions)
        << which << ": max difference "
        << (a.packing.positions - b.packing.positions).cwiseAbs().maxCoeff();
    EXPECT_TRUE(a.contacts.force == b.contacts.force) << which;
    EXPECT_EQ(results[0].last_step.upper_punch_force, results[1].last_step.upper_punch_force)
        << which;
    EXPECT_EQ(results[0].last_step.die_wall_force, results[1].last_step.die_wall_force) << which;
  }
}

// Reductions are chunked in a fixed order: 1 and 2 threads give the same bits.
TEST(Determinism, ThreadCountDoesNotChangeBits) {
  expect_thread_count_does_not_change_bits();
}

// The same with a grain so fine (chunks of 8, parallel from 16 items) that this bed of
// a few dozen spheres runs every parallel loop and sums in many chunks: with the
// production grain those branches start at 4,096 particles or contacts.
TEST(Determinism, ThreadCountDoesNotChangeBitsInAnyParallelBranch) {
  struct FineGrain {
    FineGrain() { detail::set_grain({.chunk = 8, .parallel_min = 16, .parallel_sum_min = 32}); }
    ~FineGrain() { detail::set_grain({}); }
  } fine;
  expect_thread_count_does_not_change_bits();
}

// Under Hertz the skin is a performance knob only: every sum runs over the closed
// contacts in an order that does not depend on the candidate list (open candidates add
// exact zeros), so skins of 0.3 R and 0.8 R, which rebuild the list at other times,
// give the same bits through jamming.
TEST(Determinism, NeighbourSkinDoesNotChangeHertzBits) {
  const double die_radius = 9.5 * kRadius;
  const Packing bed = test::loose_lattice(12, die_radius, 2.15, 0.06, 0.35, 5);
  const Die die = test::die_around(bed, die_radius);
  const auto law = make_contact_law("hertz");
  CompactionOptions compaction;
  compaction.steps = 5;
  compaction.final_relative_density = 0.72;
  std::vector<Compacted> results;
  for (double skin : {0.3, 0.8}) {
    EquilibriumOptions options;
    options.neighbour_skin = skin;
    results.push_back(compact(bed, die, *law, compaction, options));
  }
  EXPECT_NE(results[0].rebuilds, results[1].rebuilds);  // the lists did differ
  const Frame &a = results[0].frame, &b = results[1].frame;
  EXPECT_TRUE(a.packing.positions == b.packing.positions)
      << "max difference " << (a.packing.positions - b.packing.positions).cwiseAbs().maxCoeff();
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  EXPECT_GT(a.contacts.size(), 0);
  EXPECT_TRUE(a.contacts.force == b.contacts.force);
  // The sums over contacts (in chunks) too.
  const StepReport &last_a = results[0].last_step, &last_b = results[1].last_step;
  EXPECT_EQ(last_a.upper_punch_force, last_b.upper_punch_force);
  EXPECT_EQ(last_a.lower_punch_force, last_b.lower_punch_force);
  EXPECT_EQ(last_a.die_wall_force, last_b.die_wall_force);
  EXPECT_EQ(last_a.equilibrium.mean_contact_force, last_b.equilibrium.mean_contact_force);
}

// At the jamming point a packing is marginal: Hertz FIRE creeps through rearrangements
// for far longer than a fixed budget. 800 deposited spheres, 10 steps to rho 0.72: step 6
// (rho 0.557 -> 0.583) leaves the harmonic surrogate jammed, and Hertz FIRE then needs
// about 130,000 iterations to find its way to an unjammed state (the floor criterion).
// With a budget of 12,000 the solve used to stall there; the windows that make progress
// are given back, so it converges in one piece, past the budget, without bisection.
TEST(Equilibrium, CreepingRelaxationAtJammingIsNotCutOffByTheBudget) {
  Packing bed;
  bed.radii = Eigen::VectorXd::Constant(800, kRadius);
  bed.material.assign(800, 0);
  bed.materials = {Material{.young_modulus = 7e9, .poisson_ratio = 0.35}};
  const double die_radius = 0.5 * 0.004 * std::cbrt(0.4);
  ASSERT_TRUE(deposit_ballistic(bed.radii, DepositionOptions{.die_radius = die_radius, .seed = 1},
                                bed.positions)
                  .ok());
  const Die die = test::die_around(bed, die_radius);
  const auto law = make_contact_law("hertz");
  EquilibriumOptions options;
  options.relaxation_iterations = 12000;
  CompactionOptions compaction;
  compaction.steps = 10;
  compaction.final_relative_density = 0.72;
  compaction.max_bisections = 0;
  const std::vector<double> heights = punch_schedule(bed, die, compaction);
  Frame frame = initial_frame(bed, die, *law, options);
  StepReport report;
  for (int step = 1; step <= 6; ++step) {
    Frame next;
    ASSERT_TRUE(compaction_step(frame, bed.materials, heights[step], *law, compaction, options,
                                next, report))
        << "step " << step << ": " << report.equilibrium.message;
    frame = std::move(next);
  }
  const EquilibriumSummary& summary = report.equilibrium;
  EXPECT_LE(summary.max_net_force, summary.force_threshold);
  EXPECT_GT(summary.relaxation_iterations, 5 * options.relaxation_iterations);
  EXPECT_EQ(report.substeps, 1);
}

}  // namespace
}  // namespace gcm::solver
