#pragma once
// Why a power law y - y_c = A (x - x_c)^b with x_c held found no optimum, from the data.
//
// On the 40,000-sphere beds the neighbours law N - N_c = N_0 (Z - Z_c)^epsilon fails the
// same way every time: the iteration runs to b -> 0 with A -> inf and y_c -> -inf, the
// family's limit y = a + c ln(x - x_c) (c = A b): the data are straighter in ln(x - x_c)
// than any power law with a finite exponent (logarithmic data give exactly that failure,
// tests/analysis/laws_test.cpp). The diagnosis fits that limit (linear least squares, which
// always has a solution) and asks whether it describes the data with a runs test on its
// residuals' signs in increasing x (Wald & Wolfowitz 1940): a model that leaves only noise
// has about 1 + 2 n+ n- / n runs; far fewer (z < -1.96) means a systematic misfit that
// neither law removes, for example a bed that orders and changes its law as it densifies.
#include <span>
#include <string>

namespace gcm::analysis {

struct LogarithmicLimit {
  bool valid = false;  ///< at least 3 points with x > x_c and x not all equal
  int points = 0;
  double a = 0.0;             ///< y at x - x_c = 1
  double c = 0.0;             ///< dy / d ln(x - x_c)
  double c_half_width = 0.0;  ///< 95 % (Student t on points - 2)
  double r2 = 0.0;
  int runs = 0;  ///< runs of equal residual signs in increasing x
  double expected_runs = 0.0;
  double runs_z = 0.0;  ///< (runs - expected) / sd; NaN when every residual has one sign
};

/// Fits y = a + c ln(x - x_c) to the points with x > x_c and tests its residuals. O(n log n).
LogarithmicLimit fit_logarithmic_limit(std::span<const double> x, std::span<const double> y,
                                       double x_c);

/// "diagnosis: ..." for a failed power law with x_c held: the limit's fit and what the runs
/// test says; names as they appear in the law (e.g. "N", "Z", "Z_c").
std::string diagnose_power_law(std::span<const double> x, std::span<const double> y, double x_c,
                               const std::string& y_name, const std::string& x_name,
                               const std::string& shift_name);

}  // namespace gcm::analysis
