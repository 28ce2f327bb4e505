#include "cli/program.hpp"

#include <fmt/format.h>

#include <exception>
#include <string>
#include <string_view>

#include "gcm/core/error.hpp"
#include "gcm/io/provenance.hpp"
#include "wait_policy.hpp"

namespace gcm::cli {
namespace {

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

}  // namespace

int run_program(const CommandLine& command_line, int argc, const char* const* argv,
                const std::function<int(const Arguments&)>& work) {
  const std::string_view program = command_line.program;
  try {
    const Arguments arguments = read_arguments(command_line, argc, argv);
    if (arguments.has("--help")) {
      fmt::print("{}", help_text(command_line));
      return 0;
    }
    if (arguments.has("--version")) {
      fmt::print("{} {} (commit {}, {})\nOpenMP wait policy: {}\n", program, io::gcm_version(),
                 io::gcm_git_commit(), io::compiler_description(), apps::wait_policy());
      return 0;
    }
    return work(arguments);
  } catch (const UsageError& error) {
    fmt::print(stderr, "{}: {} (see {} --help)\n", program, one_line(error.what()), program);
    return 2;
  } catch (const InputError& error) {
    fmt::print(stderr, "{}: {}\n", program, one_line(error.what()));
    return 2;
  } catch (const std::exception& error) {
    fmt::print(stderr, "{}: error: {}\n", program, one_line(error.what()));
    return 1;
  }
}

}  // namespace gcm::cli
