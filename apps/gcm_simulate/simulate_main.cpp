// gcm-simulate --config FILE --out DIR [--resume] [--threads N] [--quiet] [--heartbeat S]
#include "simulate_main.hpp"

#include <fmt/format.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "cli/number_option.hpp"
#include "cli/program.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/config_io.hpp"
#include "gcm/solver/stop_request.hpp"
#include "progress.hpp"
#include "simulation.hpp"
#include "wait_policy.hpp"

namespace {

constexpr std::string_view kSynopsis =
    R"(usage: gcm-simulate --config FILE --out DIR [--resume] [--threads N] [--quiet]
                    [--heartbeat SECONDS]

Compacts a bed of elastic spheres in a rigid die through a series of static
equilibria and writes one frame per load step to DIR (run.json, frames/*.h5).
)";

constexpr std::string_view kEpilogue =
    R"(SIGINT or SIGTERM stops the run within one solver iteration: run.json says so and
the frames written stay complete (--resume continues); a second one kills at once.

Exit status: 0 complete, 1 a step failed or the run was interrupted (run.json says
why) or an I/O error, 2 bad input (config, packing file, command line).
)";

const gcm::cli::CommandLine kCommandLine{
    .program = "gcm-simulate",
    .synopsis = kSynopsis,
    .options = {{"--config", "FILE",
                 "simulation config (JSON, SI units; see README \"Config reference\")"},
                {"--out", "DIR", "run directory, created; refused if it already holds a run"},
                {"--resume", "", "continue the run in DIR from its last complete frame"},
                {"--threads", "N",
                 "worker threads (default: the config's solver.threads, 0 = all cores)"},
                {"--quiet", "", "no progress output"},
                {"--heartbeat", "S",
                 "when stderr is not a terminal, a line every S seconds (default 60,\n"
                 "0 = at every solver report) while a step is in progress; on a\n"
                 "terminal the bar follows the step twice a second"}},
    .epilogue = kEpilogue,
    .help_column = 17,
    .most_positionals = 0};

// SIGINT and SIGTERM ask the solver to stop (it ends within one iteration, run.json
// says "failed" with why, and the frames so far stay complete); a second one of the same
// signal kills at once.
void on_stop_signal(int number) {
  gcm::solver::request_stop();
  std::signal(number, SIG_DFL);
}

// The run the command line asks for, after its checks (throws UsageError, InputError).
int simulate(const gcm::cli::Arguments& arguments) {
  gcm::apps::SimulationRequest request;
  const std::string config_file = arguments.value("--config").value_or("");
  request.out = arguments.value("--out").value_or("");
  if (const auto threads = arguments.value("--threads")) {
    request.threads =
        gcm::cli::parse_number("--threads", *threads, 1, 1024, "a whole number from 1 to 1024");
  }
  request.resume = arguments.has("--resume");
  double heartbeat = 60.0;
  if (const auto seconds = arguments.value("--heartbeat")) {
    heartbeat =
        gcm::cli::parse_number("--heartbeat", *seconds, 0.0, 86400.0, "seconds from 0 to 86400");
  }
  if (config_file.empty()) throw gcm::cli::UsageError("--config FILE is required");
  if (request.out.empty()) throw gcm::cli::UsageError("--out DIR is required");
  std::error_code error;
  if (std::filesystem::exists(request.out, error) &&
      !std::filesystem::is_directory(request.out, error)) {
    throw gcm::InputError(
        fmt::format("--out {}: exists and is not a directory", request.out.string()));
  }
  request.config = gcm::io::read_config(config_file);
  gcm::apps::Progress progress(arguments.has("--quiet"), heartbeat);
  return gcm::apps::run_simulation(request, progress);
}

}  // namespace

namespace gcm::apps {

int simulate_main(int argc, char** argv) {
  gcm::apps::use_passive_wait_policy(argv);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  return gcm::cli::run_program(kCommandLine, argc, argv, simulate);
}

}  // namespace gcm::apps
