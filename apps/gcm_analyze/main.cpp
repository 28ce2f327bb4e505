// gcm-analyze RUN_DIR... --out DIR [--eps-tol X] [--gap-radii K] [--hertz-reference RUN_DIR]
//             [--chains-density RHO] [--chains-ratio X] [--threads N] [--no-plots] [--quiet]
#include <fmt/format.h>

#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "cli/number_option.hpp"
#include "cli/program.hpp"
#include "gcm/analysis/plots.hpp"
#include "gcm/analysis/report.hpp"
#include "gcm/analysis/run_analysis.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/provenance.hpp"
#include "progress.hpp"
#include "run_source.hpp"
#include "wait_policy.hpp"

namespace {

namespace analysis = gcm::analysis;

constexpr std::string_view kSynopsis =
    R"(usage: gcm-analyze RUN_DIR... --out DIR [--eps-tol X] [--gap-radii K]
                   [--hertz-reference RUN_DIR] [--chains-density RHO] [--chains-ratio X]
                   [--threads N] [--no-plots] [--quiet]

Turns compaction runs (directories written by gcm-simulate) into the statistics and
fitted laws of the paper: coordination number and its binomial model, punch and wall
pressures, force and contact-radius networks, and the power laws with 95 % intervals.
Writes DIR/report.json, DIR/tables.md, DIR/tables.tex and DIR/plots/ (gnuplot).
)";

constexpr std::string_view kEpilogue =
    R"(Unconverged frames are analysed, flagged in the report and left out of every fit; a
failed or unfinished run is analysed up to its last recorded frame.

Exit status: 0 done, 1 an I/O error or a plot gnuplot could not draw,
2 bad input (command line, missing or corrupt run directory or frame).
)";

const gcm::cli::CommandLine kCommandLine{
    .program = "gcm-analyze",
    .synopsis = kSynopsis,
    .options = {{"--out", "DIR", "output directory, created if needed"},
                {"--eps-tol", "X", "mechanical contact when (g + gNL)/2R > X (default 5e-5)"},
                {"--gap-radii", "K",
                 "bulk: centre at least K mean radii from every wall (default 4)"},
                {"--hertz-reference", "RUN_DIR",
                 "Hertz run whose K_H, beta_H the nonlocal pressure fits of the\n"
                 "same Poisson ratio hold (repeatable); without one, a Hertz\n"
                 "RUN_DIR of the same nu is used, else K_H, beta_H are fitted free"},
                {"--chains-density", "RHO",
                 "plot the strong force network of the converged frame nearest\n"
                 "this relative density, the densest when the run stays below\n"
                 "it (default 0.8)"},
                {"--chains-ratio", "X",
                 "the network's contacts: above X times the frame's mean pair\n"
                 "force (default 2.5, the paper's figure)"},
                {"--threads", "N",
                 "worker threads for the per-frame statistics (default: all cores)"},
                {"--no-plots", "", "write report and tables only"},
                {"--quiet", "", "no progress output"}},
    .epilogue = kEpilogue,
    .help_column = 28,
    .most_positionals = gcm::cli::kAnyNumber};

// What the command line asks for.
struct Request {
  std::vector<std::filesystem::path> run_dirs;
  std::vector<std::filesystem::path> references;  ///< --hertz-reference, in order
  std::filesystem::path out;
  analysis::AnalysisOptions options;
  bool quiet = false;
  bool plots = true;
};

double parse_real(std::string_view option, std::string_view text) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  return gcm::cli::parse_number(option, text, -kInfinity, kInfinity, "a number");
}

// The request of the command line, checked (throws UsageError).
Request read_request(const gcm::cli::Arguments& arguments) {
  Request request;
  for (const std::string& dir : arguments.positionals()) request.run_dirs.emplace_back(dir);
  for (const std::string& dir : arguments.values("--hertz-reference")) {
    request.references.emplace_back(dir);
  }
  request.out = arguments.value("--out").value_or("");
  analysis::AnalysisOptions& options = request.options;
  if (const auto text = arguments.value("--eps-tol"))
    options.eps_tol = parse_real("--eps-tol", *text);
  if (const auto text = arguments.value("--gap-radii")) {
    options.gap_radii = parse_real("--gap-radii", *text);
  }
  if (const auto text = arguments.value("--chains-density")) {
    options.chains_density = parse_real("--chains-density", *text);
  }
  if (const auto text = arguments.value("--chains-ratio")) {
    options.chains_ratio = parse_real("--chains-ratio", *text);
  }
  if (const auto text = arguments.value("--threads")) {
    options.threads =
        gcm::cli::parse_number("--threads", *text, 1, 1024, "a whole number from 1 to 1024");
  }
  request.plots = !arguments.has("--no-plots");
  request.quiet = arguments.has("--quiet");
  if (request.run_dirs.empty()) throw gcm::cli::UsageError("at least one RUN_DIR is required");
  if (request.out.empty()) throw gcm::cli::UsageError("--out DIR is required");
  if (std::string bad = options.validate(); !bad.empty()) {
    // The options a user can set map to these fields.
    if (bad.starts_with("eps_tol")) bad = fmt::format("--eps-tol: {}", bad.substr(8));
    if (bad.starts_with("gap_radii")) bad = fmt::format("--gap-radii: {}", bad.substr(10));
    if (bad.starts_with("chains_density")) {
      bad = fmt::format("--chains-density: {}", bad.substr(15));
    }
    if (bad.starts_with("chains_ratio")) bad = fmt::format("--chains-ratio: {}", bad.substr(13));
    throw gcm::cli::UsageError(bad);
  }
  return request;
}

bool same_directory(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code error;
  const bool equivalent = std::filesystem::equivalent(a, b, error);
  return !error && equivalent;
}

// Every run of the request opened, the Hertz references among them marked: a bad
// run.json stops the analysis before any long work.
std::vector<gcm::apps::RunSource> open_sources(const Request& request) {
  std::vector<gcm::apps::RunSource> sources;
  for (const auto& dir : request.run_dirs) {
    sources.push_back(gcm::apps::open_run(dir, analysis::RunRole::analysed));
  }
  for (const auto& dir : request.references) {
    gcm::apps::RunSource* existing = nullptr;
    for (auto& s : sources) {
      if (same_directory(s.dir, dir)) existing = &s;
    }
    if (existing == nullptr) {
      sources.push_back(gcm::apps::open_run(dir, analysis::RunRole::hertz_reference));
      existing = &sources.back();
    }
    existing->info.role = analysis::RunRole::hertz_reference;
    if (!existing->info.traits.is_hertz()) {
      throw gcm::InputError(fmt::format("--hertz-reference {}: the run's law is '{}', not hertz",
                                        dir.string(), existing->info.law));
    }
  }
  return sources;
}

// The statistics of every frame of `source` (run `run` of `run_count`), with a note
// on a run that failed or is not finished and a warning on unconverged frames.
analysis::RunAnalysis analyze_source(const gcm::apps::RunSource& source, int run, int run_count,
                                     const analysis::AnalysisOptions& options,
                                     gcm::apps::AnalysisProgress& progress) {
  if (source.info.status == "failed") {
    progress.message(fmt::format(
        "gcm-analyze: warning: {}: the run failed ({}); analysing its {} recorded frames",
        source.info.path, source.info.message, source.frame_count()));
  } else if (source.info.status == "running") {
    progress.message(fmt::format(
        "gcm-analyze: note: {}: the run is not finished; analysing its {} frames so far",
        source.info.path, source.frame_count()));
  }
  analysis::RunAnalysis analysed = analysis::analyze_run(
      source.info, source.frame_count(), [&](int k) { return source.load(k); }, options,
      [&](const analysis::FrameProgress& p) { progress.frame(run, run_count, p); });
  progress.finish();
  if (const int bad = analysed.unconverged_frames(); bad > 0) {
    progress.message(fmt::format(
        "gcm-analyze: warning: {}: {} frame(s) did not converge: flagged in the report and "
        "left out of the fits",
        source.info.path, bad));
  }
  return analysed;
}

// The report of every source with its fitted laws; warns about the runs that wanted a
// Hertz reference of their Poisson ratio when references were given but none fits.
analysis::Report analyze_sources(const std::vector<gcm::apps::RunSource>& sources,
                                 const Request& request, gcm::apps::AnalysisProgress& progress) {
  analysis::Report report;
  report.generator =
      fmt::format("gcm-analyze {} (commit {})", gcm::io::gcm_version(), gcm::io::gcm_git_commit());
  report.options = request.options;
  const int run_count = static_cast<int>(sources.size());
  for (int r = 0; r < run_count; ++r) {
    report.runs.push_back(analyze_source(sources[static_cast<std::size_t>(r)], r + 1, run_count,
                                         request.options, progress));
  }
  analysis::fit_all_laws(report.runs, request.options);
  if (request.references.empty()) return report;
  for (const auto& run : report.runs) {
    if (run.info.traits.wants_hertz_reference() && run.laws.hertz_reference.empty()) {
      progress.message(fmt::format(
          "gcm-analyze: warning: {}: no --hertz-reference with nu = {:.4g}: K_H and beta_H "
          "fitted free",
          run.info.path, run.poisson_ratio));
    }
  }
  return report;
}

// What the plots step did: the exit status it asks for and a phrase for the summary.
struct PlotOutcome {
  int status = 0;
  std::string summary;
};

// The plot scripts and data under out/plots, and their images when gnuplot is on PATH.
PlotOutcome write_plots(const analysis::Report& report, const std::filesystem::path& out) {
  const auto gnuplot = analysis::find_on_path("gnuplot");
  const std::string terminal = gnuplot ? analysis::detect_png_terminal(*gnuplot) : "pngcairo";
  const std::vector<std::string> names =
      analysis::write_plot_scripts(report, out / "plots", terminal);
  if (!gnuplot) {
    fmt::print(stderr,
               "gcm-analyze: gnuplot is not on PATH: wrote {} plot scripts and data to {} but "
               "no images (install gnuplot-nox, then run gnuplot NAME.gp there)\n",
               names.size(), (out / "plots").string());
    return {.status = 0, .summary = "plot scripts without images (no gnuplot)"};
  }
  const analysis::PlotRendering drawn = analysis::render_plots(*gnuplot, out / "plots", names);
  for (const std::string& failure : drawn.failed) {
    fmt::print(stderr, "gcm-analyze: plot {}\n", failure);
  }
  return {.status = drawn.failed.empty() ? 0 : 1,
          .summary = fmt::format("{} plots ({}, svg)", drawn.rendered.size(), terminal)};
}

// One line per run (frames, jammed frames, the coordination fit), then what was written.
void print_summary(const analysis::Report& report, const std::filesystem::path& out,
                   std::string_view plot_summary, gcm::apps::AnalysisProgress& progress) {
  for (const auto& run : report.runs) {
    const auto& z = run.laws.coordination;
    progress.message(
        fmt::format("{} [{}]: {} frames, {} jammed; coordination fit {}{}",
                    analysis::run_label(run), run.info.path, run.frames.size(),
                    run.laws.jammed.frames.size(), gcm::fitting::to_string(z.status),
                    z.ok() ? fmt::format(" (rho_c = {:.4f}, Z_c = {:.3f}, theta = {:.3f})",
                                         z.value("rho_c"), z.value("Z_c"), z.value("theta"))
                           : ""));
  }
  progress.message(fmt::format("wrote {}/report.json, tables.md, tables.tex and {}", out.string(),
                               plot_summary));
}

// The analysis the command line asks for; returns the exit status.
int analyze(const gcm::cli::Arguments& arguments) {
  const Request request = read_request(arguments);
  const std::vector<gcm::apps::RunSource> sources = open_sources(request);
  gcm::apps::AnalysisProgress progress(request.quiet);
  const analysis::Report report = analyze_sources(sources, request, progress);
  analysis::write_report(report, request.out);
  const PlotOutcome plots = request.plots
                                ? write_plots(report, request.out)
                                : PlotOutcome{.status = 0, .summary = "no plots (--no-plots)"};
  print_summary(report, request.out, plots.summary, progress);
  return plots.status;
}

}  // namespace

int main(int argc, char** argv) {
  gcm::apps::use_passive_wait_policy(argv);
  return gcm::cli::run_program(kCommandLine, argc, argv, analyze);
}
