// tables.md and tables.tex, laid out like the paper's Figure 2(b) and 4(b) tables.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gcm/analysis/ensemble.hpp"
#include "gcm/analysis/report.hpp"

namespace gcm::analysis {
namespace {

using fitting::FitResult;

constexpr double kMegapascal = 1e6;

// One table cell: value and "+- percent", or a dash and why.
struct Cell {
  std::string value;
  std::string percent;  // empty when there is none (held, not fitted)
};

std::string percent_text(double percent) {
  if (!std::isfinite(percent)) return {};
  return percent < 0.1 ? fmt::format("{:.2f}%", percent) : fmt::format("{:.1f}%", percent);
}

Cell cell(const FitResult& fit, const std::string& name, double scale = 1.0) {
  const fitting::ParameterEstimate* p = fit.find(name);
  if (p == nullptr || !fit.ok() || !std::isfinite(p->value)) return {"---", {}};
  const std::string value = fmt::format("{:.4g}", p->value / scale);
  if (p->fixed) return {value + " (held)", {}};
  return {value, percent_text(p->ci95_percent)};
}

std::string markdown(const Cell& c) {
  return c.percent.empty() ? c.value : fmt::format("{} ±{}", c.value, c.percent);
}

// LaTeX: "\pm" in math mode, "%" escaped.
std::string latex_percent(const Cell& c) {
  if (c.percent.empty()) return {};
  const std::string number = c.percent.substr(0, c.percent.size() - 1);  // drop the '%'
  return fmt::format("$\\pm{}\\%$", number);
}

std::string latex_value(const Cell& c) {
  if (c.value == "---") return "---";
  std::string v = c.value;
  const auto held = v.find(" (held)");
  if (held != std::string::npos) return fmt::format("${}$ (held)", v.substr(0, held));
  return fmt::format("${}$", v);
}

std::string latex_label(const RunAnalysis& run) {
  const std::string law = law_title(run.info);
  return fmt::format("{}, $\\nu={:.4g}$", law, run.poisson_ratio);
}

// Why a cell is "---": one line per fit that did not converge.
void collect_notes(std::vector<std::string>& notes, const RunAnalysis& run, const std::string& name,
                   const FitResult& fit) {
  if (!fit.ok()) {
    notes.push_back(fmt::format("{}: {} fit {}: {}", run_label(run), name,
                                fitting::to_string(fit.status), fit.message));
  }
}

// A converged coordination fit whose rho_c is held, or whose interval is its bracket, did not
// get rho_c from a free refit: that failed (typically it left the bracket) and rho_c is the
// profile optimum (laws.hpp). The table's "(held)" or bracket interval needs that
// explanation: the fit's message, which gives the optimum, the bracket and the reason.
void note_rho_c_at_its_bracket(std::vector<std::string>& notes, const RunAnalysis& run) {
  const FitResult& fit = run.laws.coordination;
  const fitting::ParameterEstimate* rho_c = fit.find("rho_c");
  if (fit.ok() && rho_c != nullptr && (rho_c->fixed || std::isnan(rho_c->std_error))) {
    notes.push_back(fmt::format("{}: coordination fit: {}", run_label(run), fit.message));
  }
}

const std::vector<std::string> kCoordinationColumns{"rho_c", "Z_c", "Z_0", "theta"};
const std::vector<std::string> kNeighbourColumns{"N_c", "N_0", "epsilon"};

std::vector<Cell> coordination_cells(const RunAnalysis& run) {
  std::vector<Cell> cells;
  for (const std::string& name : kCoordinationColumns) {
    cells.push_back(cell(run.laws.coordination, name));
  }
  for (const std::string& name : kNeighbourColumns) {
    cells.push_back(cell(run.laws.neighbours, name));
  }
  return cells;
}

// K_H, beta_H, eq. 4 (punch only), K_NL, beta_NL.
std::vector<Cell> pressure_cells(const RunAnalysis& run, const FitResult& fit, bool punch) {
  const bool hertz = !run.info.traits.nonlocal_term;
  std::vector<Cell> cells{cell(fit, "K_H", kMegapascal), cell(fit, "beta_H")};
  cells.push_back(punch
                      ? Cell{fmt::format("{:.4g}", run.hertz_stiffness_estimate / kMegapascal), {}}
                      : Cell{"---", {}});
  if (hertz) {
    cells.push_back({"---", {}});
    cells.push_back({"---", {}});
  } else {
    cells.push_back(cell(fit, "K_NL", kMegapascal));
    cells.push_back(cell(fit, "beta_NL"));
  }
  return cells;
}

}  // namespace

std::string run_label(const RunAnalysis& run) {
  const std::string law = law_title(run.info);
  return fmt::format("{}, nu = {:.4g}", law, run.poisson_ratio);
}

// Pressures are tabulated in MPa, like the paper; every other parameter in its own unit.
double table_scale(const std::string& name) {
  return name.rfind("K_", 0) == 0 ? kMegapascal : 1.0;
}

// The realisations of each ensemble: mean, spread and the fit's own interval side by side.
std::string ensembles_markdown(const Report& report) {
  const std::vector<Ensemble> ensembles = find_ensembles(report.runs);
  if (ensembles.empty()) return {};
  std::string out = fmt::format(
      "\n## Realisations: the spread over bed seeds beside the fit's interval\n\n"
      "Runs whose configs differ only in the bed's seed. s: the sample standard deviation over "
      "the realisations; mean ± t s / sqrt(n) (95 %); one realisation: ± t s sqrt(1 + 1/n), the "
      "95 % prediction interval a single run is compared with; fit: the median over the runs of "
      "the fit's own 95 % half-width. K_H and K_NL in MPa. Parameters every run held at "
      "another fit's value or at a constant are left out (report.json has them).\n");
  for (const Ensemble& e : ensembles) {
    std::string seeds;
    for (std::uint64_t seed : e.seeds)
      seeds += fmt::format("{}{}", seeds.empty() ? "" : ", ", seed);
    out += fmt::format("\n### {} ({} runs, seeds {})\n\n",
                       run_label(report.runs[static_cast<std::size_t>(e.runs[0])]), e.runs.size(),
                       seeds);
    out +=
        "| Fit | Parameter | n | mean | s | mean ± (95 %) | one realisation ± (95 %) | fit ± (95 "
        "%, median) | s / fit half-width |\n";
    out += "|---|---|---|---|---|---|---|---|---|\n";
    std::vector<std::string> shown;
    for (const ParameterSpread& p : e.parameters) {
      // A parameter every member held is a copy of an earlier fit's (rho_c in the
      // pressure fits) or a constant of the model (sigma_c = 0): report.json has it.
      const bool copied = std::find(shown.begin(), shown.end(), p.name) != shown.end();
      if (p.held == p.realisations && (copied || p.std_dev == 0.0)) continue;
      shown.push_back(p.name);
      const double scale = table_scale(p.name);
      const auto number = [](double v) {
        return std::isfinite(v) ? fmt::format("{:.4g}", v) : std::string("---");
      };
      out += fmt::format("| {} | {} | {}{} | {} | {} | {} | {} | {} | {} |\n", p.fit, p.name,
                         p.realisations, p.held > 0 ? fmt::format(" ({} held)", p.held) : "",
                         number(p.mean / scale), number(p.std_dev / scale),
                         number(p.mean_half_width / scale), number(p.prediction_half_width / scale),
                         number(p.fit_half_width / scale), number(p.std_dev / p.fit_half_width));
    }
  }
  return out;
}

std::string tables_markdown(const Report& report) {
  std::string out;
  std::vector<std::string> notes;
  out += "# gcm-analyze tables\n\n";
  out += fmt::format(
      "Generated by {}. eps_tol = {:g} ({:g} %), Gap = {:g} R. Values are best fits with the "
      "half-width of the 95 % confidence interval in percent of the value; (held) marks a "
      "parameter held at the value of another fit, or a rho_c held at the optimum of its "
      "profile because the free fit failed (see the notes). A law that holds rho_c or Z_c "
      "carries its interval: the union of the law's intervals with it at either end. A rho_c "
      "at the edge of its bracket has the bracket between the last unjammed and the first "
      "jammed frame as its interval (see the notes).\n\n",
      report.generator, report.options.eps_tol, report.options.eps_tol * 100.0,
      report.options.gap_radii);

  out += "## Coordination: Z - Z_c = Z_0 (rho - rho_c)^theta, N - N_c = N_0 (Z - Z_c)^epsilon\n\n";
  out += "| System | rho_c | Z_c | Z_0 | theta | N_c | N_0 | epsilon |\n";
  out += "|---|---|---|---|---|---|---|---|\n";
  for (const RunAnalysis& run : report.runs) {
    out += fmt::format("| {}", run_label(run));
    for (const Cell& c : coordination_cells(run)) out += fmt::format(" | {}", markdown(c));
    out += " |\n";
    collect_notes(notes, run, "coordination", run.laws.coordination);
    note_rho_c_at_its_bracket(notes, run);
    collect_notes(notes, run, "neighbours", run.laws.neighbours);
  }

  out += "\n## Pressure: sigma = K_H (rho - rho_c)^beta_H [+ K_NL (rho - rho_c)^beta_NL], MPa\n\n";
  out += "| Pressure | K_H | beta_H | E/(2 pi (1-nu^2)) | K_NL | beta_NL |\n";
  out += "|---|---|---|---|---|---|\n";
  for (const RunAnalysis& run : report.runs) {
    for (bool punch : {true, false}) {
      const FitResult& fit = punch ? run.laws.pressure_punch : run.laws.pressure_wall;
      out += fmt::format("| {} ({})", punch ? "Punch" : "Wall", run_label(run));
      for (const Cell& c : pressure_cells(run, fit, punch))
        out += fmt::format(" | {}", markdown(c));
      out += " |\n";
      collect_notes(notes, run, punch ? "pressure_punch" : "pressure_wall", fit);
    }
  }

  out += "\n## Force network: alpha_PP - 1 = A (rho - rho_c)^kappa\n\n";
  out += "| System | A | kappa |\n|---|---|---|\n";
  for (const RunAnalysis& run : report.runs) {
    out += fmt::format("| {} | {} | {} |\n", run_label(run), markdown(cell(run.laws.alpha_pp, "A")),
                       markdown(cell(run.laws.alpha_pp, "kappa")));
    collect_notes(notes, run, "alpha_pp", run.laws.alpha_pp);
  }

  for (const RunAnalysis& run : report.runs) {
    const std::vector<int> frames = representative_frames(run);
    if (frames.empty()) continue;
    const FrameAnalysis& first = run.frames[static_cast<std::size_t>(frames.front())];
    out += fmt::format(
        "\n## Sensitivity of Z-bar ({}): eps_tol at Gap = {:g} R, Gap at eps_tol = {:g} %\n\n",
        run_label(run), report.options.gap_radii, report.options.eps_tol * 100.0);
    std::string header = "| rho", rule = "|---";
    for (const SensitivityPoint& p : first.sensitivity.eps_tol) {
      header += fmt::format(" | eps_tol {:g} %", p.value * 100.0);
      rule += "|---";
    }
    for (const SensitivityPoint& p : first.sensitivity.gap) {
      header += fmt::format(" | Gap {:g} R", p.value);
      rule += "|---";
    }
    out += header + " |\n" + rule + "|\n";
    for (int k : frames) {
      const FrameAnalysis& f = run.frames[static_cast<std::size_t>(k)];
      out += fmt::format("| {:.4f}", f.relative_density);
      for (const SensitivityPoint& p : f.sensitivity.eps_tol)
        out += fmt::format(" | {:.3f}", p.mean);
      for (const SensitivityPoint& p : f.sensitivity.gap) out += fmt::format(" | {:.3f}", p.mean);
      out += " |\n";
    }
  }

  out += ensembles_markdown(report);

  out += "\n## Runs\n\n";
  out +=
      "| System | Path | Role | Status | Frames | Unconverged | Jammed frames | Hertz reference "
      "|\n";
  out += "|---|---|---|---|---|---|---|---|\n";
  for (const RunAnalysis& run : report.runs) {
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", run_label(run), run.info.path,
                       to_string(run.info.role), run.info.status, run.frames.size(),
                       run.unconverged_frames(), run.laws.jammed.frames.size(),
                       run.laws.hertz_reference.empty() ? "---" : run.laws.hertz_reference);
    if (!run.info.message.empty()) {
      notes.push_back(
          fmt::format("{}: run {}: {}", run_label(run), run.info.status, run.info.message));
    }
  }
  if (!notes.empty()) {
    out += "\n## Notes\n\n";
    for (const std::string& note : notes) out += fmt::format("- {}\n", note);
  }
  return out;
}

std::string tables_latex(const Report& report) {
  std::string out;
  out +=
      fmt::format("% Generated by {}. eps_tol = {:g}, Gap = {:g} R; +- is the 95 % half-width.\n",
                  report.generator, report.options.eps_tol, report.options.gap_radii);
  out += "% Coordination (paper Figure 2(b)).\n";
  out += "\\begin{tabular}{c|c|ccc|ccc}\n";
  out +=
      "    System & $\\rho_c$ & $\\bar{Z}_c$ & $\\bar{Z}_0$ & $\\theta$ & $\\bar{N}_c$ & "
      "$\\bar{N}_0$ & $\\varepsilon$ \\\\\n";
  for (const RunAnalysis& run : report.runs) {
    const std::vector<Cell> cells = coordination_cells(run);
    out += fmt::format("    \\hline\n    {}", latex_label(run));
    for (const Cell& c : cells) out += fmt::format(" & {}", latex_value(c));
    out += " \\\\\n    ";
    for (const Cell& c : cells) out += fmt::format(" & {}", latex_percent(c));
    out += " \\\\\n";
  }
  out += "\\end{tabular}\n\n";

  out += "% Pressure, MPa (paper Figure 4(b)).\n";
  out += "\\begin{tabular}{c|cc|c|cc}\n";
  out +=
      "    Pressure & $K_{\\textrm{\\tiny{H}}}$ & $\\beta_{\\textrm{\\tiny{H}}}$ & "
      "$E/2\\pi(1-\\nu^2)$ & $K_{\\textrm{\\tiny{NL}}}$ & $\\beta_{\\textrm{\\tiny{NL}}}$ \\\\\n";
  for (const RunAnalysis& run : report.runs) {
    for (bool punch : {true, false}) {
      const FitResult& fit = punch ? run.laws.pressure_punch : run.laws.pressure_wall;
      const std::vector<Cell> cells = pressure_cells(run, fit, punch);
      out += std::string("    \\hline\n    ") + (punch ? "Punch" : "Wall");
      for (const Cell& c : cells) out += fmt::format(" & {}", latex_value(c));
      out += fmt::format(" \\\\\n    ({})", latex_label(run));
      for (const Cell& c : cells) out += fmt::format(" & {}", latex_percent(c));
      out += " \\\\\n";
    }
  }
  out += "\\end{tabular}\n";
  return out;
}

}  // namespace gcm::analysis
