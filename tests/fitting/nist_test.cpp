// NIST StRD nonlinear regression problems (public domain,
// https://www.itl.nist.gov/div898/strd/nls/nls_main.shtml): data, starting values,
// certified parameters, standard deviations and residual sums of squares, embedded.
// A fit is scored like Ceres' examples/nist.cc by the log relative error
// LRE = -log10(|estimate - certified| / |certified|), i.e. the number of correct
// significant digits. The certified values carry 11 digits; we ask for >= 6 on every
// parameter, standard error and RSS.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "gcm/fitting/least_squares.hpp"
#include "test_util.hpp"

namespace gcm::fitting {
namespace {

// Required correct significant digits (the brief: at least 6).
constexpr double kRequiredDigits = 6.0;

struct NistProblem {
  std::string name;
  std::string difficulty;
  std::vector<double> x, y;
  std::vector<std::vector<double>> starts;  // NIST start 1, start 2
  std::vector<double> certified;
  std::vector<double> certified_stderr;
  double certified_rss;
  Model model;
};

using testing_util::log_relative_error;

std::vector<double> sequence(int count) {
  std::vector<double> x;
  for (int i = 1; i <= count; ++i) x.push_back(i);
  return x;
}

NistProblem misra1a() {
  NistProblem p;
  p.name = "Misra1a";
  p.difficulty = "lower";
  p.y = {10.07, 14.73, 17.94, 23.93, 29.61, 35.18, 40.02,
         44.82, 50.76, 55.05, 61.01, 66.40, 75.47, 81.78};
  p.x = {77.6,  114.9, 141.1, 190.8, 239.9, 289.0, 332.8,
         378.4, 434.8, 477.3, 536.8, 593.1, 689.1, 760.0};
  p.starts = {{500.0, 1e-4}, {250.0, 5e-4}};
  p.certified = {2.3894212918E+02, 5.5015643181E-04};
  p.certified_stderr = {2.7070075241E+00, 7.2668688436E-06};
  p.certified_rss = 1.2455138894E-01;
  p.model.parameter_names = {"b1", "b2"};
  p.model.value = [](double x, std::span<const double> b) {
    return b[0] * (1.0 - std::exp(-b[1] * x));
  };
  p.model.gradient = [](double x, std::span<const double> b, std::span<double> g) {
    const double e = std::exp(-b[1] * x);
    g[0] = 1.0 - e;
    g[1] = b[0] * x * e;
  };
  return p;
}

NistProblem mgh09() {
  NistProblem p;
  p.name = "MGH09";
  p.difficulty = "higher";
  p.y = {1.957000E-01, 1.947000E-01, 1.735000E-01, 1.600000E-01, 8.440000E-02, 6.270000E-02,
         4.560000E-02, 3.420000E-02, 3.230000E-02, 2.350000E-02, 2.460000E-02};
  p.x = {4.000000E+00, 2.000000E+00, 1.000000E+00, 5.000000E-01, 2.500000E-01, 1.670000E-01,
         1.250000E-01, 1.000000E-01, 8.330000E-02, 7.140000E-02, 6.250000E-02};
  p.starts = {{25.0, 39.0, 41.5, 39.0}, {0.25, 0.39, 0.415, 0.39}};
  p.certified = {1.9280693458E-01, 1.9128232873E-01, 1.2305650693E-01, 1.3606233068E-01};
  p.certified_stderr = {1.1435312227E-02, 1.9633220911E-01, 8.0842031232E-02, 9.0025542308E-02};
  p.certified_rss = 3.0750560385E-04;
  p.model.parameter_names = {"b1", "b2", "b3", "b4"};
  p.model.value = [](double x, std::span<const double> b) {
    return b[0] * (x * x + x * b[1]) / (x * x + x * b[2] + b[3]);
  };
  p.model.gradient = [](double x, std::span<const double> b, std::span<double> g) {
    const double num = x * x + x * b[1], den = x * x + x * b[2] + b[3];
    g[0] = num / den;
    g[1] = b[0] * x / den;
    g[2] = -b[0] * num * x / (den * den);
    g[3] = -b[0] * num / (den * den);
  };
  return p;
}

NistProblem thurber() {
  NistProblem p;
  p.name = "Thurber";
  p.difficulty = "higher";
  p.y = {80.574,   84.248,   87.264,   87.195,   89.076,   89.608,   89.868,   90.101,
         92.405,   95.854,   100.696,  101.060,  401.672,  390.724,  567.534,  635.316,
         733.054,  759.087,  894.206,  990.785,  1090.109, 1080.914, 1122.643, 1178.351,
         1260.531, 1273.514, 1288.339, 1327.543, 1353.863, 1414.509, 1425.208, 1421.384,
         1442.962, 1464.350, 1468.705, 1447.894, 1457.628};
  p.x = {-3.067, -2.981, -2.921, -2.912, -2.840, -2.797, -2.702, -2.699, -2.633, -2.481,
         -2.363, -2.322, -1.501, -1.460, -1.274, -1.212, -1.100, -1.046, -0.915, -0.714,
         -0.566, -0.545, -0.400, -0.309, -0.109, -0.103, 0.010,  0.119,  0.377,  0.790,
         0.963,  1.006,  1.115,  1.572,  1.841,  2.047,  2.200};
  p.starts = {{1000.0, 1000.0, 400.0, 40.0, 0.7, 0.3, 0.03},
              {1300.0, 1500.0, 500.0, 75.0, 1.0, 0.4, 0.05}};
  p.certified = {1.2881396800E+03, 1.4910792535E+03, 5.8323836877E+02, 7.5416644291E+01,
                 9.6629502864E-01, 3.9797285797E-01, 4.9727297349E-02};
  p.certified_stderr = {4.6647963344E+00, 3.9571156086E+01, 2.8698696102E+01, 5.5675370270E+00,
                        3.1333340687E-02, 1.4984928198E-02, 6.5842344623E-03};
  p.certified_rss = 5.6427082397E+03;
  p.model.parameter_names = {"b1", "b2", "b3", "b4", "b5", "b6", "b7"};
  p.model.value = [](double x, std::span<const double> b) {
    return (b[0] + b[1] * x + b[2] * x * x + b[3] * x * x * x) /
           (1.0 + b[4] * x + b[5] * x * x + b[6] * x * x * x);
  };
  p.model.gradient = [](double x, std::span<const double> b, std::span<double> g) {
    const double num = b[0] + b[1] * x + b[2] * x * x + b[3] * x * x * x;
    const double den = 1.0 + b[4] * x + b[5] * x * x + b[6] * x * x * x;
    g[0] = 1.0 / den;
    g[1] = x / den;
    g[2] = x * x / den;
    g[3] = x * x * x / den;
    g[4] = -x * num / (den * den);
    g[5] = -x * x * num / (den * den);
    g[6] = -x * x * x * num / (den * den);
  };
  return p;
}

NistProblem boxbod() {
  NistProblem p;
  p.name = "BoxBOD";
  p.difficulty = "higher";
  p.y = {109.0, 149.0, 149.0, 191.0, 213.0, 224.0};
  p.x = {1.0, 2.0, 3.0, 5.0, 7.0, 10.0};
  p.starts = {{1.0, 1.0}, {100.0, 0.75}};
  p.certified = {2.1380940889E+02, 5.4723748542E-01};
  p.certified_stderr = {1.2354515176E+01, 1.0455993237E-01};
  p.certified_rss = 1.1680088766E+03;
  p.model.parameter_names = {"b1", "b2"};
  p.model.value = [](double x, std::span<const double> b) {
    return b[0] * (1.0 - std::exp(-b[1] * x));
  };
  p.model.gradient = [](double x, std::span<const double> b, std::span<double> g) {
    const double e = std::exp(-b[1] * x);
    g[0] = 1.0 - e;
    g[1] = b[0] * x * e;
  };
  return p;
}

NistProblem eckerle4() {
  NistProblem p;
  p.name = "Eckerle4";
  p.difficulty = "higher";
  p.y = {0.0001575, 0.0001699, 0.0002350, 0.0003102, 0.0004917, 0.0008710, 0.0017418,
         0.0046400, 0.0065895, 0.0097302, 0.0149002, 0.0237310, 0.0401683, 0.0712559,
         0.1264458, 0.2073413, 0.2902366, 0.3445623, 0.3698049, 0.3668534, 0.3106727,
         0.2078154, 0.1164354, 0.0616764, 0.0337200, 0.0194023, 0.0117831, 0.0074357,
         0.0022732, 0.0008800, 0.0004579, 0.0002345, 0.0001586, 0.0001143, 0.0000710};
  p.x = {400.0, 405.0, 410.0, 415.0, 420.0, 425.0, 430.0, 435.0, 436.5, 438.0, 439.5, 441.0,
         442.5, 444.0, 445.5, 447.0, 448.5, 450.0, 451.5, 453.0, 454.5, 456.0, 457.5, 459.0,
         460.5, 462.0, 463.5, 465.0, 470.0, 475.0, 480.0, 485.0, 490.0, 495.0, 500.0};
  p.starts = {{1.0, 10.0, 500.0}, {1.5, 5.0, 450.0}};
  p.certified = {1.5543827178E+00, 4.0888321754E+00, 4.5154121844E+02};
  p.certified_stderr = {1.5408051163E-02, 4.6803020753E-02, 4.6800518816E-02};
  p.certified_rss = 1.4635887487E-03;
  p.model.parameter_names = {"b1", "b2", "b3"};
  p.model.value = [](double x, std::span<const double> b) {
    const double u = (x - b[2]) / b[1];
    return b[0] / b[1] * std::exp(-0.5 * u * u);
  };
  p.model.gradient = [](double x, std::span<const double> b, std::span<double> g) {
    const double d = x - b[2];
    const double e = std::exp(-0.5 * d * d / (b[1] * b[1]));
    g[0] = e / b[1];
    g[1] = -b[0] * e / (b[1] * b[1]) + b[0] * e * d * d / std::pow(b[1], 4.0);
    g[2] = b[0] * e * d / std::pow(b[1], 3.0);
  };
  return p;
}

NistProblem rat43() {
  NistProblem p;
  p.name = "Rat43";
  p.difficulty = "higher";
  p.y = {16.08,  33.83,  65.80,  97.20,  191.55, 326.20, 386.87, 520.53,
         590.03, 651.92, 724.93, 699.56, 689.96, 637.56, 717.41};
  p.x = sequence(15);
  p.starts = {{100.0, 10.0, 1.0, 1.0}, {700.0, 5.0, 0.75, 1.3}};
  p.certified = {6.9964151270E+02, 5.2771253025E+00, 7.5962938329E-01, 1.2792483859E+00};
  p.certified_stderr = {1.6302297817E+01, 2.0828735829E+00, 1.9566123451E-01, 6.8761936385E-01};
  p.certified_rss = 8.7864049080E+03;
  p.model.parameter_names = {"b1", "b2", "b3", "b4"};
  p.model.value = [](double x, std::span<const double> b) {
    return b[0] / std::pow(1.0 + std::exp(b[1] - b[2] * x), 1.0 / b[3]);
  };
  p.model.gradient = [](double x, std::span<const double> b, std::span<double> g) {
    const double e = std::exp(b[1] - b[2] * x);
    const double t1 = 1.0 + e;
    const double t2 = std::pow(t1, -1.0 / b[3]);
    g[0] = t2;
    g[1] = -b[0] / b[3] * e * t2 / t1;
    g[2] = b[0] / b[3] * x * e * t2 / t1;
    g[3] = b[0] / (b[3] * b[3]) * std::log(t1) * t2;
  };
  return p;
}

std::vector<NistProblem> all_problems() {
  return {misra1a(), mgh09(), thurber(), boxbod(), eckerle4(), rat43()};
}

struct Case {
  std::string problem;
  int start;  // 1 or 2
  bool analytic;
  TrustRegionMethod method;
};

std::string case_name(const testing::TestParamInfo<Case>& info) {
  return info.param.problem + "_start" + std::to_string(info.param.start) +
         (info.param.analytic ? "_analytic" : "_numeric") +
         (info.param.method == TrustRegionMethod::levenberg_marquardt ? "_lm" : "_geodesic");
}

class NistTest : public testing::TestWithParam<Case> {};

// NIST's start 1 is deliberately far from the optimum. From these (start, method)
// pairs the method does not reach it: BoxBOD with plain LM walks to b2 -> infinity, where
// the model is flat in b2; Rat43 with geodesic acceleration stalls in a degenerate region.
// There the fit must say so (no_convergence or singular), never report a wrong optimum
// as converged. The other method succeeds from the same start, and both from start 2.
bool known_hard(const Case& c) {
  return c.start == 1 &&
         ((c.problem == "BoxBOD" && c.method == TrustRegionMethod::levenberg_marquardt) ||
          (c.problem == "Rat43" && c.method == TrustRegionMethod::levenberg_marquardt_geodesic));
}

// Every parameter, standard error and the RSS to >= kRequiredDigits significant digits.
TEST_P(NistTest, ReproducesCertifiedValues) {
  const Case c = GetParam();
  NistProblem p;
  for (NistProblem& candidate : all_problems()) {
    if (candidate.name == c.problem) p = std::move(candidate);
  }
  ASSERT_FALSE(p.x.empty());
  if (!c.analytic) p.model.gradient = nullptr;
  LeastSquaresOptions options;
  options.method = c.method;
  const FitResult r =
      fit_least_squares({.model = p.model,
                         .x = p.x,
                         .y = p.y,
                         .initial = p.starts[static_cast<std::size_t>(c.start - 1)]},
                        options);
  if (known_hard(c)) {
    EXPECT_TRUE(r.status == FitStatus::no_convergence || r.status == FitStatus::singular)
        << r.brief_report();
    EXPECT_TRUE(r.covariance.size() == 0) << "no intervals without a proper optimum";
    std::printf("[ NIST ] %-9s start %d %-8s %-9s honest failure: %s\n", p.name.c_str(), c.start,
                c.analytic ? "analytic" : "numeric",
                c.method == TrustRegionMethod::levenberg_marquardt ? "LM" : "geodesic",
                to_string(r.status).c_str());
    return;
  }
  ASSERT_EQ(r.status, FitStatus::converged) << r.brief_report();

  double worst_value = 99.0, worst_error = 99.0;
  for (std::size_t j = 0; j < p.certified.size(); ++j) {
    double value = r.parameters[j].value;
    // Eckerle4: (b1, b2) and (-b1, -b2) give the same curve; NIST certifies the positive pair.
    if (p.name == "Eckerle4" && j < 2 && r.parameters[1].value < 0.0) value = -value;
    const double lre_value = log_relative_error(value, p.certified[j]);
    const double lre_error = log_relative_error(r.parameters[j].std_error, p.certified_stderr[j]);
    EXPECT_GE(lre_value, kRequiredDigits) << p.name << " b" << j + 1 << " = " << value;
    EXPECT_GE(lre_error, kRequiredDigits) << p.name << " sd(b" << j + 1 << ")";
    worst_value = std::min(worst_value, lre_value);
    worst_error = std::min(worst_error, lre_error);
  }
  const double lre_rss = log_relative_error(r.chi2, p.certified_rss);
  EXPECT_GE(lre_rss, kRequiredDigits);
  EXPECT_EQ(r.dof, static_cast<int>(p.x.size() - p.certified.size()));
  std::printf("[ NIST ] %-9s start %d %-8s %-9s LRE values %.1f, stderr %.1f, RSS %.1f (%d it)\n",
              p.name.c_str(), c.start, c.analytic ? "analytic" : "numeric",
              c.method == TrustRegionMethod::levenberg_marquardt ? "LM" : "geodesic", worst_value,
              worst_error, lre_rss, r.iterations);
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const NistProblem& p : all_problems()) {
    for (int start : {1, 2}) {
      for (bool analytic : {true, false}) {
        for (TrustRegionMethod method : {TrustRegionMethod::levenberg_marquardt_geodesic,
                                         TrustRegionMethod::levenberg_marquardt}) {
          cases.push_back({p.name, start, analytic, method});
        }
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Certified, NistTest, testing::ValuesIn(all_cases()), case_name);

}  // namespace
}  // namespace gcm::fitting
