// gcm-simulate --config FILE --out DIR [--resume] [--threads N] [--quiet] [--heartbeat S]
#include "simulate_main.hpp"

#include <fmt/format.h>

#include <csignal>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>

#include "gcm/core/error.hpp"
#include "gcm/io/config_io.hpp"
#include "gcm/io/provenance.hpp"
#include "gcm/solver/stop_request.hpp"
#include "progress.hpp"
#include "simulation.hpp"
#include "wait_policy.hpp"

namespace {

constexpr std::string_view kUsage =
    R"(usage: gcm-simulate --config FILE --out DIR [--resume] [--threads N] [--quiet]
                    [--heartbeat SECONDS]

Compacts a bed of elastic spheres in a rigid die through a series of static
equilibria and writes one frame per load step to DIR (run.json, frames/*.h5).

  --config FILE  simulation config (JSON, SI units; see README "Config reference")
  --out DIR      run directory, created; refused if it already holds a run
  --resume       continue the run in DIR from its last complete frame
  --threads N    worker threads (default: the config's solver.threads, 0 = all cores)
  --quiet        no progress output
  --heartbeat S  when stderr is not a terminal, a line every S seconds (default 60,
                 0 = at every solver report) while a step is in progress; on a
                 terminal the bar follows the step twice a second
  --help         this text
  --version      version and build

SIGINT or SIGTERM stops the run within one solver iteration: run.json says so and
the frames written stay complete (--resume continues); a second one kills at once.

Exit status: 0 complete, 1 a step failed or the run was interrupted (run.json says
why) or an I/O error, 2 bad input (config, packing file, command line).
)";

struct UsageError : gcm::InputError {
  using gcm::InputError::InputError;
};

// The value of `option`, a whole number (int) or a decimal (double) in [low, high]; the
// whole text must be the number. `expected` says what is allowed, for the message.
template <typename Number>
Number parse_option(std::string_view option, std::string_view text, Number low, Number high,
                    std::string_view expected) {
  std::size_t used = 0;
  Number value{};
  try {
    if constexpr (std::is_same_v<Number, int>) {
      value = std::stoi(std::string(text), &used);
    } else {
      value = std::stod(std::string(text), &used);
    }
  } catch (const std::exception&) {
    used = 0;
  }
  // Written so that NaN fails too.
  if (used != text.size() || !(value >= low && value <= high)) {
    throw UsageError(fmt::format("{}: expected {}, got '{}'", option, expected, text));
  }
  return value;
}

// Every message is ONE stderr line, which scripts may rely on: control characters that
// user input can carry into a message (a JSON key holding "\n", a CSV field with a
// stray '\r') are escaped.
std::string one_line(std::string_view text) {
  std::string line;
  line.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte == '\n') {
      line += "\\n";
    } else if (byte == '\r') {
      line += "\\r";
    } else if (byte < 0x20 || byte == 0x7f) {
      line += fmt::format("\\x{:02x}", byte);
    } else {
      line += c;
    }
  }
  return line;
}

// SIGINT and SIGTERM ask the solver to stop (it ends within one iteration, run.json
// says "failed" with why, and the frames so far stay complete); a second one of the same
// signal kills at once.
void on_stop_signal(int number) {
  gcm::solver::request_stop();
  std::signal(number, SIG_DFL);
}

}  // namespace

namespace gcm::apps {

int simulate_main(int argc, char** argv) {
  gcm::apps::use_passive_wait_policy(argv);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  gcm::apps::SimulationRequest request;
  std::string config_file;
  bool quiet = false;
  double heartbeat = 60.0;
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
        fmt::print("gcm-simulate {} (commit {}, {})\nOpenMP wait policy: {}\n",
                   gcm::io::gcm_version(), gcm::io::gcm_git_commit(),
                   gcm::io::compiler_description(), gcm::apps::wait_policy());
        return 0;
      } else if (arg == "--config") {
        config_file = value();
      } else if (arg == "--out") {
        request.out = value();
      } else if (arg == "--threads") {
        request.threads =
            parse_option("--threads", value(), 1, 1024, "a whole number from 1 to 1024");
      } else if (arg == "--resume") {
        request.resume = true;
      } else if (arg == "--quiet") {
        quiet = true;
      } else if (arg == "--heartbeat") {
        heartbeat = parse_option("--heartbeat", value(), 0.0, 86400.0, "seconds from 0 to 86400");
      } else {
        throw UsageError(fmt::format("unknown argument '{}'", arg));
      }
    }
    if (config_file.empty()) throw UsageError("--config FILE is required");
    if (request.out.empty()) throw UsageError("--out DIR is required");
    std::error_code error;
    if (std::filesystem::exists(request.out, error) &&
        !std::filesystem::is_directory(request.out, error)) {
      throw gcm::InputError(
          fmt::format("--out {}: exists and is not a directory", request.out.string()));
    }
    request.config = gcm::io::read_config(config_file);
    gcm::apps::Progress progress(quiet, heartbeat);
    return gcm::apps::run_simulation(request, progress);
  } catch (const UsageError& error) {
    fmt::print(stderr, "gcm-simulate: {} (see gcm-simulate --help)\n", one_line(error.what()));
    return 2;
  } catch (const gcm::InputError& error) {
    fmt::print(stderr, "gcm-simulate: {}\n", one_line(error.what()));
    return 2;
  } catch (const std::exception& error) {
    fmt::print(stderr, "gcm-simulate: error: {}\n", one_line(error.what()));
    return 1;
  }
}

}  // namespace gcm::apps
