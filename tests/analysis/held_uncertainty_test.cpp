// widen_by_held: the union of the conditional intervals at the held parameter's ends.
#include "gcm/analysis/held_uncertainty.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace gcm::analysis {
namespace {

using fitting::FitResult;
using fitting::FitStatus;

FitResult fit_with(double value, double low, double high, FitStatus status = FitStatus::converged) {
  FitResult fit;
  fit.status = status;
  fit.message = "converged";
  fit.parameters = {{.name = "x_c", .value = 0.5, .std_error = 0.0, .fixed = true},
                    {.name = "A",
                     .value = value,
                     .std_error = 0.05,
                     .ci95_low = low,
                     .ci95_high = high,
                     .ci95_percent = 50.0 * (high - low) / value}};
  return fit;
}

TEST(HeldUncertainty, IntervalsBecomeTheUnionOverTheEnds) {
  int refits = 0;
  const FitResult widened = widen_by_held(
      fit_with(1.0, 0.9, 1.1), {.name = "x_c", .low = 0.4, .high = 0.6}, [&](double x_c) {
        ++refits;
        return x_c < 0.5 ? fit_with(0.8, 0.7, 0.95) : fit_with(1.2, 1.0, 1.3);
      });
  EXPECT_EQ(refits, 2);
  const fitting::ParameterEstimate& a = *widened.find("A");
  EXPECT_DOUBLE_EQ(a.value, 1.0);       // the value stays the central fit's
  EXPECT_DOUBLE_EQ(a.std_error, 0.05);  // and so does its standard error
  EXPECT_DOUBLE_EQ(a.ci95_low, 0.7);
  EXPECT_DOUBLE_EQ(a.ci95_high, 1.3);
  EXPECT_DOUBLE_EQ(a.ci95_percent, 30.0);
  EXPECT_TRUE(widened.find("x_c")->fixed);
  EXPECT_NE(widened.message.find("intervals include x_c's [0.4, 0.6]"), std::string::npos);
}

TEST(HeldUncertainty, AFailedRefitLeavesTheIntervalsConditionalAndSaysSo) {
  const FitResult widened = widen_by_held(
      fit_with(1.0, 0.9, 1.1), {.name = "x_c", .low = 0.4, .high = 0.6}, [](double x_c) {
        return x_c < 0.5 ? fit_with(0.8, 0.7, 0.95)
                         : fit_with(fitting::kNaN, fitting::kNaN, fitting::kNaN,
                                    FitStatus::too_few_points);
      });
  EXPECT_DOUBLE_EQ(widened.find("A")->ci95_low, 0.9);
  EXPECT_DOUBLE_EQ(widened.find("A")->ci95_high, 1.1);
  EXPECT_NE(widened.message.find("conditional on x_c (the refit at x_c = 0.6 did not converge: "
                                 "too_few_points)"),
            std::string::npos)
      << widened.message;
}

TEST(HeldUncertainty, AFailedCentralFitOrAnEmptyIntervalIsNotRefitted) {
  int refits = 0;
  auto count = [&](double) {
    ++refits;
    return fit_with(1.0, 0.0, 2.0);
  };
  const FitResult failed = widen_by_held(fit_with(1.0, 0.9, 1.1, FitStatus::no_convergence),
                                         {.name = "x_c", .low = 0.4, .high = 0.6}, count);
  const FitResult point =
      widen_by_held(fit_with(1.0, 0.9, 1.1), {.name = "x_c", .low = 0.5, .high = 0.5}, count);
  EXPECT_EQ(refits, 0);
  EXPECT_DOUBLE_EQ(point.find("A")->ci95_high, 1.1);
  EXPECT_EQ(failed.message, "converged");
}

}  // namespace
}  // namespace gcm::analysis
