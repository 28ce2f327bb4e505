// gnuplot data and scripts for the report's figures, and their rendering.
#include "gcm/analysis/plots.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <numbers>
#include <string_view>

#include "gcm/core/atomic_file.hpp"
#include "gcm/core/error.hpp"
#include "gcm/fitting/power_law.hpp"

namespace gcm::analysis {
namespace {

using fitting::FitResult;

constexpr double kMegapascal = 1e6;
constexpr int kCurvePoints = 300;

std::string num(double v) {
  return std::isfinite(v) ? fmt::format("{:.10g}", v) : "NaN";
}

// A gnuplot string literal in double quotes. The text is enhanced text on purpose (ρ_c,
// α_{PP}); only the quote and the backslash are escaped.
std::string gp_string(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string label(const RunAnalysis& run) {
  const std::string law = law_title(run.info);
  return fmt::format("{}, ν = {:.4g}", law, run.poisson_ratio);
}

// In a plot of every run: the run's path too when another run has its law and nu.
std::string label(const Report& report, const RunAnalysis& run) {
  for (const RunAnalysis& other : report.runs) {
    if (&other != &run && other.info.law == run.info.law &&
        other.poisson_ratio == run.poisson_ratio) {
      return fmt::format("{} [{}]", label(run), run.info.path);
    }
  }
  return label(run);
}

// One plot: its data blocks and the clauses of its plot command.
class Plot {
 public:
  Plot(std::string name, std::string title) : name_(std::move(name)), title_(std::move(title)) {}

  /// Starts a data block; returns its gnuplot index.
  int block(const std::string& columns) {
    close_block();
    if (!rows_.empty()) data_ += "\n\n";
    data_ += fmt::format("# index {}: {}\n", rows_.size(), columns);
    rows_.push_back(0);
    written_ = false;
    return static_cast<int>(rows_.size()) - 1;
  }
  /// Appends a row; it counts as plottable when its first two values are finite.
  void row(std::initializer_list<double> values) {
    std::string line;
    for (double v : values) {
      // Two appends, not " " + num(v): GCC 12 -O2 misreports the temporary (-Wrestrict).
      if (!line.empty()) line += ' ';
      line += num(v);
    }
    data_ += line + "\n";
    written_ = true;
    const auto* v = values.begin();
    if (values.size() >= 2 && std::isfinite(v[0]) && std::isfinite(v[1])) ++rows_.back();
  }
  /// Adds lines before the plot command (an empty one adds nothing).
  void setting(const std::string& line) {
    if (!line.empty()) settings_ += line + "\n";
  }
  /// Image width in pixels (a key outside the graph needs room).
  void width(int pixels) { width_ = pixels; }
  /// Plots with splot (three columns of coordinates) instead of plot.
  void three_d() { command_ = "splot "; }
  /// Adds a clause of the plot command; dropped when its block has no rows (gnuplot
  /// refuses to plot an empty block).
  void clause(int index, const std::string& spec) {
    if (rows_[static_cast<std::size_t>(index)] == 0) return;
    clauses_.push_back(fmt::format("'{}.dat' index {} {}", name_, index, spec));
  }
  bool empty() const { return clauses_.empty(); }
  const std::string& name() const { return name_; }
  const std::string& data() {
    close_block();
    return data_;
  }

  std::string script(const std::string& png_terminal) const {
    std::string s = fmt::format(
        "# {}\n# Data: {}.dat. Redraw in this directory with: gnuplot {}.gp\n"
        "if (!exists(\"suffix\")) suffix = \"\"\n"
        "set encoding utf8\n"
        "set terminal {} size {},650 enhanced font \",12\"\n"
        "set output \"{}.png\".suffix\n"
        "set title {}\nset key top left box opaque\nset grid\n",
        title_, name_, name_, png_terminal, width_, name_, gp_string(title_));
    s += settings_;
    s += command_;
    for (std::size_t k = 0; k < clauses_.size(); ++k) {
      if (k > 0) s += ", \\\n     ";
      s += clauses_[k];
    }
    s += fmt::format(
        "\nset terminal svg size {},650 dynamic enhanced font \",12\"\n"
        "set output \"{}.svg\".suffix\nreplot\nunset output\n",
        width_, name_);
    return s;
  }

 private:
  std::string name_, title_, data_, settings_;
  // gnuplot does not count a block without data lines, which would shift every later
  // index: an empty block gets one undefined row.
  void close_block() {
    if (!rows_.empty() && !written_) data_ += "NaN NaN\n";
    written_ = true;
  }

  std::vector<std::string> clauses_;
  std::string command_ = "plot ";
  std::vector<int> rows_;  // plottable rows per block
  bool written_ = true;    // the current block has a data line
  int width_ = 900;
};

double shifted(const FitResult& fit, double x) {
  const std::vector<double> p = fit.values();
  if (!fit.ok() || p.size() != 4) return fitting::kNaN;
  return fitting::shifted_power_law_model().value(x, p);
}

double two_term(const FitResult& fit, double x) {
  const std::vector<double> p = fit.values();
  if (!fit.ok() || p.size() != 5) return fitting::kNaN;
  return fitting::two_term_power_law_model().value(x, p);
}

double pressure_model(const RunAnalysis& run, const FitResult& fit, double rho) {
  return run.info.traits.nonlocal_term ? two_term(fit, rho) : shifted(fit, rho);
}

// Uniform grid on (low, high]: a power law's left end is at its singular point.
std::vector<double> grid(double low, double high, int points = kCurvePoints) {
  std::vector<double> x;
  if (!(high > low)) return x;
  for (int k = 1; k <= points; ++k) x.push_back(low + (high - low) * k / points);
  return x;
}

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// How far the drawn values reach along one axis (finite values only): the axis ranges
// follow what a plot draws, never a fixed window.
class Extent {
 public:
  void add(double v) {
    if (!std::isfinite(v)) return;
    low_ = std::min(low_, v);
    high_ = std::max(high_, v);
  }
  /// For a log axis: values <= 0 are not drawn there.
  void add_positive(double v) {
    if (v > 0.0) add(v);
  }
  bool empty() const { return !(low_ <= high_); }
  double low() const { return low_; }
  double high() const { return high_; }

 private:
  double low_ = kInfinity;
  double high_ = -kInfinity;
};

// "set Xrange [a:b]" of a linear axis: the extent widened by 3 % of its span on each side
// (points on the border stay visible) and rounded outward to a tenth of the span's decade
// (0.44 rather than 0.4417), then kept within [floor, ceiling] (e.g. 0 for a quantity that
// cannot be negative). Empty for an empty extent (gnuplot's autoscale).
std::string linear_range(std::string_view axis, const Extent& e, double floor = -kInfinity,
                         double ceiling = kInfinity) {
  if (e.empty()) return {};
  double span = e.high() - e.low();
  if (!(span > 0.0)) span = e.low() != 0.0 ? 0.1 * std::abs(e.low()) : 1.0;
  const double step = std::pow(10.0, std::floor(std::log10(span)) - 1.0);
  const double low = std::max(std::floor((e.low() - 0.03 * span) / step) * step, floor);
  const double high = std::min(std::ceil((e.high() + 0.03 * span) / step) * step, ceiling);
  return fmt::format("set {}range [{}:{}]", axis, num(low), num(high));
}

// "set Xrange [1eA:1eB]" of a log axis: the decades the extent (positive values) touches,
// not one more (a value on a power of ten is the end of its decade).
std::string log_range(std::string_view axis, const Extent& e) {
  if (e.empty()) return {};
  const int low = static_cast<int>(std::floor(std::log10(e.low()) + 1e-9));
  const int high = std::max(static_cast<int>(std::ceil(std::log10(e.high()) - 1e-9)), low + 1);
  return fmt::format("set {}range [1e{}:1e{}]", axis, low, high);
}

bool jammed(const RunAnalysis& run, std::size_t frame) {
  const std::vector<int>& w = run.laws.jammed.frames;
  return std::find(w.begin(), w.end(), static_cast<int>(frame)) != w.end();
}

double max_density(const RunAnalysis& run) {
  double m = 0.0;
  for (const FrameAnalysis& f : run.frames) m = std::max(m, f.relative_density);
  return m;
}

// The plots that hold every run (coordination, neighbours, pressures) carry two to four
// key lines per run: with several runs a key inside the graph covers the data (the
// jamming onset, the upper pressure curves, the whole log-log graph), so it goes outside,
// on the right, and the image widens to keep the graph's size.
void key_outside_for_several_runs(Plot& plot, const Report& report, int width) {
  if (report.runs.size() < 2) return;
  plot.setting("set key outside right top box");
  plot.width(width);
}

Plot coordination_plot(const Report& report) {
  Plot plot("coordination", "Mechanical coordination number against relative density");
  plot.setting("set xlabel \"relative density ρ\"\nset ylabel \"Z̄ (bulk, rattlers included)\"");
  key_outside_for_several_runs(plot, report, 1350);
  Extent x, y;
  for (std::size_t r = 0; r < report.runs.size(); ++r) {
    const RunAnalysis& run = report.runs[r];
    const int lc = static_cast<int>(r) + 1;
    // One block per kind of frame, so that each clause plots only its own points.
    struct Kind {
      const char* what;
      int point_type;
      int block = 0;
    };
    Kind kinds[] = {{"jammed, fitted", 7}, {"not jammed", 6}, {"unconverged, not fitted", 2}};
    for (int kind = 0; kind < 3; ++kind) {
      kinds[kind].block = plot.block(std::string("rho Z (") + kinds[kind].what + ")");
      for (std::size_t k = 0; k < run.frames.size(); ++k) {
        const FrameAnalysis& f = run.frames[k];
        const int which = !f.converged ? 2 : jammed(run, k) ? 0 : 1;
        if (which != kind) continue;
        plot.row({f.relative_density, f.coordination.mean});
        if (std::isfinite(f.coordination.mean)) {
          x.add(f.relative_density);
          y.add(f.coordination.mean);
        }
      }
    }
    for (const Kind& kind : kinds) {
      plot.clause(kind.block,
                  fmt::format("using 1:2 with points pt {} lc {} title {}", kind.point_type, lc,
                              gp_string(fmt::format("{} ({})", label(report, run), kind.what))));
    }
    const FitResult& fit = run.laws.coordination;
    if (fit.ok()) {
      const int curve = plot.block("rho Z_fit");
      for (double rho : grid(fit.value("rho_c"), max_density(run))) {
        plot.row({rho, shifted(fit, rho)});
        y.add(shifted(fit, rho));
      }
      plot.clause(curve,
                  fmt::format("using 1:2 with lines lw 2 lc {} title {}", lc,
                              gp_string(fmt::format("fit: ρ_c = {:.4f}, Z̄_c = {:.3f}, θ = {:.3f}",
                                                    fit.value("rho_c"), fit.value("Z_c"),
                                                    fit.value("theta")))));
    }
  }
  plot.setting(linear_range("x", x, 0.0));
  plot.setting(linear_range("y", y, 0.0));
  return plot;
}

Plot neighbours_plot(const Report& report) {
  Plot plot("neighbours", "Mean number of closest neighbours N̄ = Z̄/p against Z̄ (jammed frames)");
  plot.setting("set xlabel \"Z̄\"\nset ylabel \"N̄\"");
  key_outside_for_several_runs(plot, report, 1200);
  Extent x, y;
  for (std::size_t r = 0; r < report.runs.size(); ++r) {
    const RunAnalysis& run = report.runs[r];
    const int lc = static_cast<int>(r) + 1;
    const int data = plot.block("Z N p");
    double z_max = 0.0;
    for (int k : run.laws.jammed.frames) {
      const FrameAnalysis& f = run.frames[static_cast<std::size_t>(k)];
      if (!f.binomial.valid) continue;
      plot.row({f.coordination.mean, f.binomial.mean_neighbours, f.binomial.p});
      z_max = std::max(z_max, f.coordination.mean);
      if (std::isfinite(f.binomial.mean_neighbours)) {
        x.add(f.coordination.mean);
        y.add(f.binomial.mean_neighbours);
      }
    }
    plot.clause(data, fmt::format("using 1:2 with points pt 7 lc {} title {}", lc,
                                  gp_string(label(report, run))));
    const FitResult& fit = run.laws.neighbours;
    if (fit.ok()) {
      const int curve = plot.block("Z N_fit");
      for (double z : grid(fit.value("Z_c"), z_max)) {
        plot.row({z, shifted(fit, z)});
        if (std::isfinite(shifted(fit, z))) {
          x.add(z);
          y.add(shifted(fit, z));
        }
      }
      plot.clause(curve,
                  fmt::format("using 1:2 with lines lw 2 lc {} title {}", lc,
                              gp_string(fmt::format("fit: N̄_c = {:.3f}, ε = {:.3f}",
                                                    fit.value("N_c"), fit.value("epsilon")))));
    }
  }
  plot.setting(linear_range("x", x, 0.0));
  plot.setting(linear_range("y", y, 0.0));
  return plot;
}

// How far each run has crystallised (bond_order.hpp): the crystal-like fraction of the
// bulk and of the wall layer against rho, converged frames only.
Plot structure_plot(const Report& report) {
  const BondOrderOptions& order = report.options.bond_order;
  Plot plot("structure", fmt::format("Crystal-like particles (q{}, {} neighbours) against "
                                     "relative density",
                                     order.degree, order.neighbours));
  plot.setting("set xlabel \"relative density ρ\"\nset ylabel \"crystal-like fraction\"");
  key_outside_for_several_runs(plot, report, 1300);
  Extent x, y;
  for (std::size_t r = 0; r < report.runs.size(); ++r) {
    const RunAnalysis& run = report.runs[r];
    const int lc = static_cast<int>(r) + 1;
    const int data = plot.block("rho crystal_fraction boundary_crystal_fraction mean_q6");
    for (const FrameAnalysis& f : run.frames) {
      if (!f.converged) continue;
      plot.row({f.relative_density, f.structure.crystal_fraction,
                f.structure.boundary_crystal_fraction, f.structure.mean_bond_order});
      for (double fraction :
           {f.structure.crystal_fraction, f.structure.boundary_crystal_fraction}) {
        if (!std::isfinite(fraction)) continue;
        x.add(f.relative_density);
        y.add(fraction);
      }
    }
    plot.clause(data, fmt::format("using 1:2 with linespoints pt 7 lc {} title {}", lc,
                                  gp_string(label(report, run) + " (bulk)")));
    plot.clause(data, fmt::format("using 1:3 with linespoints pt 6 dt 2 lc {} title {}", lc,
                                  gp_string(label(report, run) + " (within Gap of a wall)")));
  }
  plot.setting(linear_range("x", x, 0.0));
  plot.setting(linear_range("y", y, 0.0, 1.0));
  return plot;
}

Plot sensitivity_plot(const RunAnalysis& run, std::size_t r, bool eps) {
  Plot plot(fmt::format("sensitivity_{}_run{}", eps ? "eps" : "gap", r),
            fmt::format("Sensitivity of Z̄ to {} ({})",
                        eps ? "ε_{tol} (Gap fixed)" : "Gap (ε_{tol} fixed)", label(run)));
  plot.setting("set xlabel \"relative density ρ\"\nset ylabel \"Z̄\"");
  if (run.frames.empty()) return plot;
  Extent x, y;
  const auto& first =
      eps ? run.frames.front().sensitivity.eps_tol : run.frames.front().sensitivity.gap;
  for (std::size_t v = 0; v < first.size(); ++v) {
    const int data = plot.block(eps ? "rho Z(eps_tol)" : "rho Z(gap)");
    for (const FrameAnalysis& f : run.frames) {
      if (!f.converged) continue;
      const auto& points = eps ? f.sensitivity.eps_tol : f.sensitivity.gap;
      plot.row({f.relative_density, points[v].mean});
      if (std::isfinite(points[v].mean)) {
        x.add(f.relative_density);
        y.add(points[v].mean);
      }
    }
    const std::string title = eps ? fmt::format("ε_{{tol}} = {:g} %", first[v].value * 100.0)
                                  : fmt::format("Gap = {:g} R", first[v].value);
    plot.clause(data, fmt::format("using 1:2 with linespoints pt {} lc {} title \"{}\"",
                                  static_cast<int>(v) + 4, static_cast<int>(v) + 1, title));
  }
  plot.setting(linear_range("x", x, 0.0));
  plot.setting(linear_range("y", y, 0.0));
  return plot;
}

Plot binomial_plot(const RunAnalysis& run, std::size_t r) {
  Plot plot(fmt::format("binomial_run{}", r),
            fmt::format("Local coordination number and its binomial model ({})", label(run)));
  plot.setting(
      "set xlabel \"Z\"\nset ylabel \"fraction of bulk particles\"\n"
      "set style fill transparent solid 0.35 noborder\nset boxwidth 0.4");
  std::vector<int> frames = representative_frames(run);
  if (frames.size() > 2) frames = {frames.front(), frames.back()};
  // Z from the lowest to the highest value a box or the model shows (a model probability
  // below 1e-3 is not seen on this axis), one unit beyond for the boxes' width.
  constexpr double kVisible = 1e-3;
  Extent z_shown, y;
  for (std::size_t q = 0; q < frames.size(); ++q) {
    const FrameAnalysis& f = run.frames[static_cast<std::size_t>(frames[q])];
    const int lc = static_cast<int>(q) + 1;
    const int data = plot.block("Z fraction binomial_pmf");
    const std::size_t top = std::max(f.coordination.histogram.size(), f.binomial.pmf.size());
    for (std::size_t z = 0; z < top; ++z) {
      const double fraction =
          z < f.coordination.histogram.size()
              ? static_cast<double>(f.coordination.histogram[z]) / f.coordination.bulk_particles
              : 0.0;
      const double pmf = z < f.binomial.pmf.size() ? f.binomial.pmf[z] : 0.0;
      plot.row({static_cast<double>(z), fraction, f.binomial.valid ? pmf : fitting::kNaN});
      if (std::isfinite(fraction) && fraction > 0.0) {
        z_shown.add(static_cast<double>(z));
        y.add(fraction);
      }
      if (f.binomial.valid && pmf >= kVisible) {
        z_shown.add(static_cast<double>(z));
        y.add(pmf);
      }
    }
    const double shift = q == 0 ? -0.2 : 0.2;
    plot.clause(data, fmt::format("using ($1 + {}):2 with boxes lc {} title {}", shift, lc,
                                  gp_string(fmt::format("ρ = {:.4f}, Z̄ = {:.3f}",
                                                        f.relative_density, f.coordination.mean))));
    if (f.binomial.valid) {
      plot.clause(
          data,
          fmt::format("using 1:3 with linespoints pt 7 lw 2 lc {} title {}", lc,
                      gp_string(fmt::format("B({}, {:.4f})", f.binomial.trials, f.binomial.p))));
    }
  }
  if (!z_shown.empty()) {
    plot.setting(
        fmt::format("set xrange [{}:{}]", num(z_shown.low() - 1.0), num(z_shown.high() + 1.0)));
  }
  y.add(0.0);
  plot.setting(linear_range("y", y, 0.0));
  return plot;
}

// The log pressure plot leaves out the frames nearer rho_c than this: a rho_c held at a
// frame's density (laws.hpp) puts that frame at rho - rho_c ~ 1e-9, and its one point
// would stretch the axis over empty decades. The key counts the frames left out.
constexpr double kLogDensityFloor = 1e-4;

// Linear: pressure against rho, as in the paper. Log: against rho - rho_c on log-log axes,
// where a power law is a straight line of slope beta (runs without rho_c are left out).
Plot pressure_plot(const Report& report, bool log) {
  Plot plot(log ? "pressure_log" : "pressure",
            log ? "Punch (solid) and die-wall (dashed) pressure against ρ - ρ_c"
                : "Punch (solid) and die-wall (dashed) pressure against relative density");
  plot.setting(log ? "set xlabel \"ρ - ρ_c\"\nset ylabel \"pressure (MPa)\"\n"
                     "set logscale xy\nset format x \"10^{%L}\"\nset format y \"10^{%L}\""
                   : "set xlabel \"relative density ρ\"\nset ylabel \"pressure (MPa)\"");
  key_outside_for_several_runs(plot, report, 1750);
  // The log plot's axes span the decades of the points and of the curves over the
  // points' densities; the linear plot's x the densities, its y from 0.
  Extent x_extent, y_extent;
  auto draw = [&](double x, double p) {
    if (log && !(x > 0.0 && p > 0.0)) return;
    if (!std::isfinite(x) || !std::isfinite(p)) return;
    x_extent.add(x);
    y_extent.add(p);
  };
  for (std::size_t r = 0; r < report.runs.size(); ++r) {
    const RunAnalysis& run = report.runs[r];
    const int lc = static_cast<int>(r) + 1;
    const double rho_c = run.laws.coordination.value("rho_c");
    if (log && !std::isfinite(rho_c)) continue;
    const double shift = log ? rho_c : 0.0;
    Extent run_x;  // this run's points, where its curves are drawn on the log plot
    for (bool punch : {true, false}) {
      const int data = plot.block(fmt::format("{} {}_MPa (converged frames)",
                                              log ? "rho-rho_c" : "rho", punch ? "punch" : "wall"));
      int near_rho_c = 0;
      for (const FrameAnalysis& f : run.frames) {
        const double p = punch ? f.pressure.punch : f.pressure.die_wall;
        const double x = f.relative_density - shift;
        if (!f.converged || (log && !(p > 0.0 && x > 0.0))) continue;
        if (log && x < kLogDensityFloor) {
          ++near_rho_c;
          continue;
        }
        plot.row({x, p / kMegapascal});
        draw(x, p / kMegapascal);
        run_x.add(x);
      }
      std::string title = fmt::format("{}, {}", punch ? "punch" : "wall", label(report, run));
      if (near_rho_c > 0) {
        title += fmt::format(
            " ({} at ρ - ρ_c < {:g} not shown)",
            near_rho_c == 1 ? std::string("1 frame") : fmt::format("{} frames", near_rho_c),
            kLogDensityFloor);
      }
      plot.clause(data, fmt::format("using 1:2 with points pt {} lc {} title {}", punch ? 7 : 6, lc,
                                    gp_string(title)));
    }
    for (bool punch : {true, false}) {
      const FitResult& fit = punch ? run.laws.pressure_punch : run.laws.pressure_wall;
      if (!fit.ok()) continue;
      const int curve = plot.block(log ? "rho-rho_c fit_MPa" : "rho fit_MPa");
      const double top = max_density(run);
      if (log) {
        // Geometric spacing over the run's points: the curve is compared where there is
        // data (from far below the first point it only added empty decades).
        if (run_x.empty()) continue;
        const double low = run_x.low(), high = std::max(run_x.high(), top - rho_c);
        for (int k = 0; k <= kCurvePoints; ++k) {
          const double x = low * std::pow(high / low, k / static_cast<double>(kCurvePoints));
          const double p = pressure_model(run, fit, rho_c + x) / kMegapascal;
          plot.row({x, p});
          draw(x, p);
        }
      } else {
        for (double x : grid(rho_c, top)) {
          const double p = pressure_model(run, fit, x) / kMegapascal;
          plot.row({x, p});
          draw(x, p);
        }
      }
      std::string title = fmt::format("fit: K_H = {:.4g} MPa, β_H = {:.4g}",
                                      fit.value("K_H") / kMegapascal, fit.value("beta_H"));
      if (fit.find("K_NL") != nullptr) {
        title += fmt::format(", K_{{NL}} = {:.4g} MPa, β_{{NL}} = {:.4g}",
                             fit.value("K_NL") / kMegapascal, fit.value("beta_NL"));
      }
      plot.clause(curve, fmt::format("using 1:2 with lines lw 2 dt {} lc {} title {}",
                                     punch ? 1 : 2, lc, gp_string(title)));
    }
  }
  if (log) {
    plot.setting(log_range("x", x_extent));
    plot.setting(log_range("y", y_extent));
  } else {
    y_extent.add(0.0);
    plot.setting(linear_range("x", x_extent, 0.0));
    plot.setting(linear_range("y", y_extent, 0.0));
  }
  return plot;
}

double mueth(double f) {
  return 3.0 * (1.0 - 0.75 * std::exp(-f * f)) * std::exp(-1.5 * f);
}

Plot distribution_plot(const RunAnalysis& run, std::size_t r, bool pp, bool forces) {
  const std::string network = pp ? "pp" : "pw";
  Plot plot(fmt::format("{}_{}_run{}", forces ? "forces" : "radii", network, r),
            fmt::format("{} {} distribution ({})", pp ? "Particle-particle" : "Particle-wall",
                        forces ? "contact-force" : "contact-radius", label(run)));
  if (forces) {
    plot.setting(
        "set xlabel \"f̄ = f / f_{av}\"\nset ylabel \"P(f̄)\"\nset logscale y\n"
        "set format y \"10^{%L}\"\nset key top right");
  } else {
    plot.setting(
        "set xlabel \"ā = a / a_{av}\"\nset ylabel \"P(ā)\"\n"
        "set key outside right top box");
    plot.width(1250);
  }
  double x_max = 0.0;
  // The axes span the histograms' nonzero bins (edges, and densities: the decades of
  // P(f), from 0 for P(a)); the curves are drawn over them, not fitted into them.
  Extent x, y;
  if (!forces) y.add(0.0);
  for (int k : representative_frames(run)) {
    const FrameAnalysis& f = run.frames[static_cast<std::size_t>(k)];
    const NetworkAnalysis& n = pp ? f.pp : f.pw;
    const Histogram& h = forces ? n.force_histogram : n.radius_histogram;
    const DistributionFit& fit = forces ? n.force_fit : n.radius_fit;
    const int data = plot.block("x density count");
    for (int b = 0; b < h.bins(); ++b) {
      if (h.counts[static_cast<std::size_t>(b)] == 0) continue;
      plot.row({h.centre(b), h.density[static_cast<std::size_t>(b)],
                static_cast<double>(h.counts[static_cast<std::size_t>(b)])});
      x.add(b * h.bin_width);
      x.add((b + 1) * h.bin_width);
      y.add_positive(h.density[static_cast<std::size_t>(b)]);
    }
    const int colour = data / 2 + 1;
    plot.clause(data, fmt::format("using 1:2 with points pt {} lc {} title {}", pp ? 6 : 4, colour,
                                  gp_string(fmt::format("ρ = {:.4f} ({} contacts)",
                                                        f.relative_density, n.count))));
    const double top = h.bins() * h.bin_width;
    x_max = std::max(x_max, top);
    const int curve = plot.block("x likelihood_fit histogram_lsq_fit");
    for (double v : grid(0.0, top)) {
      plot.row({v, fitted_density(fit, v), fitted_histogram_density(fit, v)});
    }
    if (fit.likelihood.ok()) {
      const ShapeParameters s = shape_parameters(fit.form, fit.likelihood.values());
      plot.clause(curve,
                  fmt::format("using 1:2 with lines lw 2 lc {} title {}", colour,
                              gp_string(fmt::format("ML fit: α = {:.3f}, γ = {:.3f}, λ = {:.3f}",
                                                    s.alpha, s.gamma, s.lambda))));
    }
  }
  if (forces && !pp && x_max > 0.0) {
    const int data = plot.block("f Mueth_1998");
    for (double v : grid(0.0, x_max)) plot.row({v, mueth(v)});
    plot.clause(data,
                "using 1:2 with lines lw 2 dt 3 lc rgb \"black\" title "
                "\"Mueth et al. 1998: 3.0 (1 - 0.75 e^{-f^2}) e^{-1.5 f}\"");
  }
  plot.setting(linear_range("x", x, 0.0));
  plot.setting(forces ? log_range("y", y) : linear_range("y", y, 0.0));
  return plot;
}

Plot parameters_plot(const RunAnalysis& run, std::size_t r) {
  Plot plot(fmt::format("force_parameters_run{}", r),
            fmt::format("Force-distribution parameters against relative density ({})", label(run)));
  plot.setting(
      "set xlabel \"relative density ρ\"\nset ylabel \"parameter\"\n"
      "set key outside right top box");
  plot.width(1150);
  struct Series {
    bool pp;
    const char* name;
    const char* title;
    int point_type;
  };
  const Series series[] = {{true, "alpha", "α_{PP}", 7},
                           {true, "gamma", "γ_{PP}", 5},
                           {false, "alpha", "α_{PW}", 6},
                           {false, "lambda", "λ_{PW}", 4}};
  // y spans the estimates and their intervals, an interval cut at twice the largest
  // estimate (a poorly determined one runs off the graph rather than flattening the rest);
  // every parameter is positive, so y starts at 0 at the lowest.
  Extent x, estimates, intervals;
  for (std::size_t s = 0; s < std::size(series); ++s) {
    const Series& one = series[s];
    const int data = plot.block(fmt::format("rho {} ci95_low ci95_high ({} likelihood fit)",
                                            one.name, one.pp ? "PP" : "PW"));
    for (int k : run.laws.jammed.frames) {
      const FrameAnalysis& f = run.frames[static_cast<std::size_t>(k)];
      const FitResult& fit = (one.pp ? f.pp : f.pw).force_fit.likelihood;
      const fitting::ParameterEstimate* p = fit.ok() ? fit.find(one.name) : nullptr;
      if (p == nullptr) continue;
      // An estimate on a bound has no interval: drawn without a bar rather than dropped.
      const double low = std::isfinite(p->ci95_low) ? p->ci95_low : p->value;
      const double high = std::isfinite(p->ci95_high) ? p->ci95_high : p->value;
      plot.row({f.relative_density, p->value, low, high});
      if (std::isfinite(p->value)) {
        x.add(f.relative_density);
        estimates.add(p->value);
        intervals.add(low);
        intervals.add(high);
      }
    }
    plot.clause(data, fmt::format("using 1:2:3:4 with yerrorbars pt {} lc {} title \"{}\"",
                                  one.point_type, s + 1, one.title));
  }
  const FitResult& law = run.laws.alpha_pp;
  if (law.ok()) {
    const int curve = plot.block("rho alpha_pp_law");
    for (double rho : grid(law.value("rho_c"), max_density(run))) {
      plot.row({rho, shifted(law, rho)});
      if (std::isfinite(shifted(law, rho))) {
        x.add(rho);
        estimates.add(shifted(law, rho));
      }
    }
    plot.clause(curve,
                fmt::format("using 1:2 with lines lw 2 lc 1 title {}",
                            gp_string(fmt::format("α_{{PP}} - 1 = {:.3f} (ρ - ρ_c)^{{{:.3f}}}",
                                                  law.value("A"), law.value("kappa")))));
  }
  Extent y = estimates;
  if (!estimates.empty()) {
    y.add(std::max(intervals.low(), 0.0));
    y.add(std::min(intervals.high(), 2.0 * estimates.high()));
  }
  plot.setting(linear_range("x", x, 0.0));
  plot.setting(linear_range("y", y, 0.0));
  return plot;
}

// The strong force network of the run's chosen frame (RunAnalysis::force_chains) in 3D,
// mm: each contact above the frame's mean force a segment between the two centres (a wall
// contact: to its point on the wall), coloured by f / f_mean and drawn thicker in four
// classes of it, inside the outline of the die. The axes are the die's.
Plot force_chains_plot(const RunAnalysis& run, std::size_t r) {
  const ForceChains& c = run.force_chains;
  std::string at = fmt::format("ρ = {:.4f}, step {}", c.relative_density, c.step);
  if (c.max_density < c.target_density) {
    at += fmt::format(", the densest frame (the run does not reach ρ = {:g})", c.target_density);
  }
  if (!c.converged) at += ", not converged";
  Plot plot(fmt::format("force_chains_run{}", r),
            fmt::format("Strong force network at {} ({})", at, label(run)));
  if (c.frame < 0 || !std::isfinite(c.mean_force)) return plot;
  plot.three_d();
  plot.width(1100);
  constexpr double kMillimetre = 1e3;
  const Die& die = c.die;
  double top_ratio = std::max(c.ratio, 1.0);
  for (const ChainSegment& s : c.segments) top_ratio = std::max(top_ratio, s.force / c.mean_force);
  plot.setting(fmt::format(
      "set xlabel \"x (mm)\"\nset ylabel \"y (mm)\"\nset zlabel \"z (mm)\" rotate parallel\n"
      "set view 62, 30, 1.3\nset view equal xyz\nset xyplane 0\nset key outside right top box\n"
      "set palette defined (0 \"#2c7bb6\", 1 \"#abd9e9\", 2 \"#fdae61\", 3 \"#d7191c\")\n"
      "set cblabel \"f / f_{{mean}}\"\n"
      "set label 1 \"{} of {} contacts above {:g} f_{{mean}}, f_{{mean}} = {:.4g} N (the frame's "
      "mean pair force)\" at screen 0.5, 0.04 center\n"
      "set cbrange [{}:{}]\nset xrange [{}:{}]\nset yrange [{}:{}]\nset zrange [{}:{}]",
      c.segments.size(), c.contacts, c.ratio, c.mean_force, num(std::min(c.ratio, top_ratio)),
      num(top_ratio), num(-die.radius * kMillimetre), num(die.radius * kMillimetre),
      num(-die.radius * kMillimetre), num(die.radius * kMillimetre), num(die.z_lower * kMillimetre),
      num(die.z_upper * kMillimetre)));
  struct Class {
    double low, high, line_width;
  };
  const Class classes[] = {
      {1.0, 2.0, 1.0}, {2.0, 3.0, 2.0}, {3.0, 5.0, 3.0}, {5.0, kInfinity, 4.5}};
  for (const Class& one : classes) {
    const int data = plot.block(
        "x0_mm y0_mm z0_mm x1_mm y1_mm z1_mm force_over_mean force_N i j (j < 0: a wall, -1 lower "
        "punch, -2 upper punch, -3 die wall)");
    int count = 0;
    for (const ChainSegment& s : c.segments) {
      const double ratio = s.force / c.mean_force;
      if (!(ratio > one.low && ratio <= one.high)) continue;
      plot.row({s.from[0] * kMillimetre, s.from[1] * kMillimetre, s.from[2] * kMillimetre,
                s.to[0] * kMillimetre, s.to[1] * kMillimetre, s.to[2] * kMillimetre, ratio, s.force,
                static_cast<double>(s.i), static_cast<double>(s.j)});
      ++count;
    }
    const std::string range = std::isfinite(one.high)
                                  ? fmt::format("({:g}, {:g}]", one.low, one.high)
                                  : fmt::format("> {:g}", one.low);
    plot.clause(data, fmt::format("using 1:2:3:($4-$1):($5-$2):($6-$3):7 with vectors nohead lw {} "
                                  "lc palette title \"f / f_{{mean}} in {}: {}\"",
                                  one.line_width, range, count));
  }
  // The die: its two rims and four generatrices.
  const int outline = plot.block("x0_mm y0_mm z0_mm x1_mm y1_mm z1_mm (die outline)");
  constexpr int kRim = 96;
  const double radius = die.radius * kMillimetre;
  for (double z : {die.z_lower * kMillimetre, die.z_upper * kMillimetre}) {
    for (int k = 0; k < kRim; ++k) {
      const double a = 2.0 * std::numbers::pi * k / kRim,
                   b = 2.0 * std::numbers::pi * (k + 1) / kRim;
      plot.row({radius * std::cos(a), radius * std::sin(a), z, radius * std::cos(b),
                radius * std::sin(b), z});
    }
  }
  for (int k = 0; k < 4; ++k) {
    const double a = std::numbers::pi / 2.0 * k;
    plot.row({radius * std::cos(a), radius * std::sin(a), die.z_lower * kMillimetre,
              radius * std::cos(a), radius * std::sin(a), die.z_upper * kMillimetre});
  }
  if (!plot.empty()) {
    plot.clause(outline,
                "using 1:2:3:($4-$1):($5-$2):($6-$3) with vectors nohead lw 1 lc rgb \"gray70\" "
                "title \"die\"");
  }
  return plot;
}

// fork + exec in `dir`, stderr to `error_file`; returns the exit status (-1: not run).
int run_in(const std::filesystem::path& dir, const std::vector<std::string>& argv,
           const std::filesystem::path& error_file) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    if (::chdir(dir.c_str()) != 0) ::_exit(127);
    const int err = ::open(error_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (err >= 0) {
      ::dup2(err, 2);
      ::close(err);
    }
    const int null = ::open("/dev/null", O_RDWR);
    if (null >= 0) {
      ::dup2(null, 0);
      ::dup2(null, 1);
      ::close(null);
    }
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string first_error_line(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find("rror") != std::string::npos || line.find("line ") == 0) return line;
    if (!line.empty()) last = line;
  }
  return last.empty() ? "gnuplot failed without a message" : last;
}

}  // namespace

std::optional<std::filesystem::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  const std::string_view all(path);
  for (std::size_t start = 0; start <= all.size();) {
    const std::size_t end = std::min(all.find(':', start), all.size());
    const std::string_view entry = all.substr(start, end - start);
    // An empty entry means the current directory (POSIX).
    const std::filesystem::path dir =
        entry.empty() ? std::filesystem::path(".") : std::filesystem::path(entry);
    const std::filesystem::path candidate = dir / program;
    std::error_code error;
    if (::access(candidate.c_str(), X_OK) == 0 &&
        std::filesystem::is_regular_file(candidate, error)) {
      return candidate;
    }
    start = end + 1;
  }
  return std::nullopt;
}

std::string detect_png_terminal(const std::filesystem::path& gnuplot) {
  const std::filesystem::path scratch = std::filesystem::temp_directory_path();
  const std::filesystem::path err =
      scratch / fmt::format("gcm-analyze-terminal-{}.err", static_cast<long>(::getpid()));
  const int status = run_in(scratch, {gnuplot.string(), "-e", "set terminal pngcairo"}, err);
  std::error_code ignored;
  std::filesystem::remove(err, ignored);
  return status == 0 ? "pngcairo" : "png";
}

std::vector<std::string> write_plot_scripts(const Report& report, const std::filesystem::path& dir,
                                            const std::string& png_terminal) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) {
    throw IoError(
        fmt::format("{}: cannot create the plot directory ({})", dir.string(), error.message()));
  }
  std::vector<Plot> plots;
  plots.push_back(coordination_plot(report));
  plots.push_back(neighbours_plot(report));
  plots.push_back(structure_plot(report));
  plots.push_back(pressure_plot(report, false));
  plots.push_back(pressure_plot(report, true));
  for (std::size_t r = 0; r < report.runs.size(); ++r) {
    const RunAnalysis& run = report.runs[r];
    plots.push_back(sensitivity_plot(run, r, true));
    plots.push_back(sensitivity_plot(run, r, false));
    plots.push_back(binomial_plot(run, r));
    for (bool pp : {true, false}) {
      plots.push_back(distribution_plot(run, r, pp, true));
      plots.push_back(distribution_plot(run, r, pp, false));
    }
    plots.push_back(parameters_plot(run, r));
    plots.push_back(force_chains_plot(run, r));
  }
  std::vector<std::string> names;
  for (Plot& plot : plots) {
    if (plot.empty()) continue;  // nothing to draw (e.g. a run without frames)
    write_file_atomically(dir / (plot.name() + ".dat"), plot.data());
    write_file_atomically(dir / (plot.name() + ".gp"), plot.script(png_terminal));
    names.push_back(plot.name());
  }
  return names;
}

PlotRendering render_plots(const std::filesystem::path& gnuplot, const std::filesystem::path& dir,
                           const std::vector<std::string>& names) {
  PlotRendering out;
  for (const std::string& name : names) {
    const std::filesystem::path err = dir / (name + ".err.tmp");
    const int status = run_in(dir, {gnuplot.string(), "-e", "suffix='.tmp'", name + ".gp"}, err);
    std::error_code ignored;
    bool ok = status == 0;
    for (const char* ext : {".png", ".svg"}) {
      const std::filesystem::path image = dir / (name + ext);
      std::filesystem::path temporary = image;
      temporary += ".tmp";
      if (ok && std::filesystem::exists(temporary, ignored)) {
        std::filesystem::rename(temporary, image, ignored);
        if (ignored) ok = false;
      } else {
        ok = false;
        std::filesystem::remove(temporary, ignored);
      }
    }
    if (ok) {
      out.rendered.push_back(name);
    } else {
      out.failed.push_back(fmt::format(
          "{}: {}", name,
          status < 0 ? std::string("gnuplot could not be run") : first_error_line(err)));
    }
    std::filesystem::remove(err, ignored);
  }
  return out;
}

}  // namespace gcm::analysis
