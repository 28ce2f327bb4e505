#pragma once
// What every program does around its work: read the command line, answer --help and
// --version, and turn a failure into one stderr line and the exit status
// (docs/design.md §4).
#include <functional>

#include "cli/command_line.hpp"

namespace gcm::cli {

/// Reads the command line by `command_line`; prints the help or the version (program,
/// version, commit, compiler, OpenMP wait policy) and returns 0 when asked, else returns
/// `work(arguments)`. What `work` or the reading throws becomes one line on stderr,
/// "PROGRAM: MESSAGE" (control characters escaped), and the exit status: UsageError 2
/// (the line adds "(see PROGRAM --help)"), InputError 2, any other exception 1 (the
/// message after "error: ").
int run_program(const CommandLine& command_line, int argc, const char* const* argv,
                const std::function<int(const Arguments&)>& work);

}  // namespace gcm::cli
