// gcm-analyze RUN_DIR... --out DIR [--eps-tol X] [--gap-radii K] [--hertz-reference RUN_DIR]
//             [--threads N] [--no-plots] [--quiet]
#include <fmt/format.h>

#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "gcm/analysis/plots.hpp"
#include "gcm/analysis/report.hpp"
#include "gcm/analysis/run_analysis.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/provenance.hpp"
#include "progress.hpp"
#include "run_source.hpp"
#include "wait_policy.hpp"

namespace {

constexpr std::string_view kUsage =
    R"(usage: gcm-analyze RUN_DIR... --out DIR [--eps-tol X] [--gap-radii K]
                   [--hertz-reference RUN_DIR] [--threads N] [--no-plots] [--quiet]

Turns compaction runs (directories written by gcm-simulate) into the statistics and
fitted laws of the paper: coordination number and its binomial model, punch and wall
pressures, force and contact-radius networks, and the power laws with 95 % intervals.
Writes DIR/report.json, DIR/tables.md, DIR/tables.tex and DIR/plots/ (gnuplot).

  --out DIR                 output directory, created if needed
  --eps-tol X               mechanical contact when (g + gNL)/2R > X (default 5e-5)
  --gap-radii K             bulk: centre at least K mean radii from every wall (default 4)
  --hertz-reference RUN_DIR Hertz run whose K_H, beta_H the nonlocal pressure fits of the
                            same Poisson ratio hold (repeatable); without one, a Hertz
                            RUN_DIR of the same nu is used, else K_H, beta_H are fitted free
  --threads N               worker threads for the per-frame statistics (default: all cores)
  --no-plots                write report and tables only
  --quiet                   no progress output
  --help                    this text
  --version                 version and build

Unconverged frames are analysed, flagged in the report and left out of every fit; a
failed or unfinished run is analysed up to its last recorded frame.

Exit status: 0 done, 1 an I/O error or a plot gnuplot could not draw,
2 bad input (command line, missing or corrupt run directory or frame).
)";

struct UsageError : gcm::InputError {
  using gcm::InputError::InputError;
};

double parse_number(std::string_view flag, std::string_view text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(std::string(text), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty()) {
    throw UsageError(fmt::format("{}: expected a number, got '{}'", flag, text));
  }
  return value;
}

bool same_directory(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code error;
  const bool equivalent = std::filesystem::equivalent(a, b, error);
  return !error && equivalent;
}

}  // namespace

int main(int argc, char** argv) {
  gcm::apps::use_passive_wait_policy(argv);
  namespace analysis = gcm::analysis;
  std::vector<std::filesystem::path> run_dirs, references;
  std::filesystem::path out;
  analysis::AnalysisOptions options;
  bool quiet = false, plots = true;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string_view arg = argv[k];
      auto value = [&]() -> std::string_view {
        if (k + 1 >= argc) throw UsageError(fmt::format("{} needs a value", arg));
        return argv[++k];
      };
      if (arg == "--help" || arg == "-h") {
        fmt::print("{}", kUsage);
        return 0;
      } else if (arg == "--version") {
        fmt::print("gcm-analyze {} (commit {}, {})\nOpenMP wait policy: {}\n",
                   gcm::io::gcm_version(), gcm::io::gcm_git_commit(),
                   gcm::io::compiler_description(), gcm::apps::wait_policy());
        return 0;
      } else if (arg == "--out") {
        out = value();
      } else if (arg == "--eps-tol") {
        options.eps_tol = parse_number(arg, value());
      } else if (arg == "--gap-radii") {
        options.gap_radii = parse_number(arg, value());
      } else if (arg == "--hertz-reference") {
        references.emplace_back(value());
      } else if (arg == "--threads") {
        const double threads = parse_number(arg, value());
        if (threads != static_cast<int>(threads) || threads < 1 || threads > 1024) {
          throw UsageError("--threads: expected a whole number from 1 to 1024");
        }
        options.threads = static_cast<int>(threads);
      } else if (arg == "--no-plots") {
        plots = false;
      } else if (arg == "--quiet") {
        quiet = true;
      } else if (arg.starts_with("-")) {
        throw UsageError(fmt::format("unknown option '{}'", arg));
      } else {
        run_dirs.emplace_back(arg);
      }
    }
    if (run_dirs.empty()) throw UsageError("at least one RUN_DIR is required");
    if (out.empty()) throw UsageError("--out DIR is required");
    if (std::string bad = options.validate(); !bad.empty()) {
      // The two options a user can set map to these fields.
      if (bad.starts_with("eps_tol")) bad = fmt::format("--eps-tol: {}", bad.substr(8));
      if (bad.starts_with("gap_radii")) bad = fmt::format("--gap-radii: {}", bad.substr(10));
      throw UsageError(bad);
    }

    // Open every run first: a bad run.json stops the analysis before any long work.
    std::vector<gcm::apps::RunSource> sources;
    for (const auto& dir : run_dirs)
      sources.push_back(gcm::apps::open_run(dir, analysis::RunRole::analysed));
    for (const auto& dir : references) {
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

    gcm::apps::AnalysisProgress progress(quiet);
    analysis::Report report;
    report.generator = fmt::format("gcm-analyze {} (commit {})", gcm::io::gcm_version(),
                                   gcm::io::gcm_git_commit());
    report.options = options;
    const int run_count = static_cast<int>(sources.size());
    for (int r = 0; r < run_count; ++r) {
      const gcm::apps::RunSource& source = sources[static_cast<std::size_t>(r)];
      if (source.info.status == "failed") {
        progress.message(fmt::format(
            "gcm-analyze: warning: {}: the run failed ({}); analysing its {} recorded frames",
            source.info.path, source.info.message, source.frame_count()));
      } else if (source.info.status == "running") {
        progress.message(fmt::format(
            "gcm-analyze: note: {}: the run is not finished; analysing its {} frames so far",
            source.info.path, source.frame_count()));
      }
      report.runs.push_back(analysis::analyze_run(
          source.info, source.frame_count(), [&](int k) { return source.load(k); }, options,
          [&](const analysis::FrameProgress& p) { progress.frame(r + 1, run_count, p); }));
      progress.finish();
      if (const int bad = report.runs.back().unconverged_frames(); bad > 0) {
        progress.message(fmt::format(
            "gcm-analyze: warning: {}: {} frame(s) did not converge: flagged in the report and "
            "left out of the fits",
            source.info.path, bad));
      }
    }
    analysis::fit_all_laws(report.runs, options);
    if (!references.empty()) {
      for (const auto& run : report.runs) {
        if (run.info.traits.wants_hertz_reference() && run.laws.hertz_reference.empty()) {
          progress.message(fmt::format(
              "gcm-analyze: warning: {}: no --hertz-reference with nu = {:.4g}: K_H and beta_H "
              "fitted free",
              run.info.path, run.poisson_ratio));
        }
      }
    }

    analysis::write_report(report, out);
    int status = 0;
    std::string plot_summary = "no plots (--no-plots)";
    if (plots) {
      const auto gnuplot = analysis::find_on_path("gnuplot");
      const std::string terminal = gnuplot ? analysis::detect_png_terminal(*gnuplot) : "pngcairo";
      const std::vector<std::string> names =
          analysis::write_plot_scripts(report, out / "plots", terminal);
      if (!gnuplot) {
        fmt::print(stderr,
                   "gcm-analyze: gnuplot is not on PATH: wrote {} plot scripts and data to {} but "
                   "no images (install gnuplot-nox, then run gnuplot NAME.gp there)\n",
                   names.size(), (out / "plots").string());
        plot_summary = "plot scripts without images (no gnuplot)";
      } else {
        const analysis::PlotRendering drawn =
            analysis::render_plots(*gnuplot, out / "plots", names);
        for (const std::string& failure : drawn.failed) {
          fmt::print(stderr, "gcm-analyze: plot {}\n", failure);
        }
        if (!drawn.failed.empty()) status = 1;
        plot_summary = fmt::format("{} plots ({}, svg)", drawn.rendered.size(), terminal);
      }
    }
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
    return status;
  } catch (const UsageError& error) {
    fmt::print(stderr, "gcm-analyze: {}\n(see gcm-analyze --help)\n", error.what());
    return 2;
  } catch (const gcm::InputError& error) {
    fmt::print(stderr, "gcm-analyze: {}\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    fmt::print(stderr, "gcm-analyze: error: {}\n", error.what());
    return 1;
  }
}
