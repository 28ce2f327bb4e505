#pragma once
// The command-line reader the programs share: each program describes its options in one
// table, and the reader gives every program the same grammar and the same messages.
//
// Grammar: "--name VALUE" for an option that takes a value (the next argument, whatever
// it looks like; "--name=VALUE" is not read), "--name" for a switch, anything else not
// starting with '-' is a positional argument. --help (-h) and --version belong to every
// program and end the reading, so "--help" anywhere before a mistake still shows the
// help. An option given twice keeps every value (the last is the one that counts, except
// where the program takes repeats). Errors: "unknown argument 'X'", "X needs a value".
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gcm/core/error.hpp"

namespace gcm::cli {

/// A mistake on the command line: exit status 2, and the message points to --help.
struct UsageError : InputError {
  using InputError::InputError;
};

/// One option of a program.
struct Option {
  std::string_view name;   ///< "--out"
  std::string_view value;  ///< what it takes, for the help ("DIR"); empty for a switch
  /// Its lines in the help's option list ('\n' between lines); empty when the help
  /// describes it elsewhere (then it is not listed).
  std::string_view help;
};

/// A program's command line: its name, options and help.
struct CommandLine {
  std::string_view program;  ///< "gcm-simulate": the start of every message
  /// The help up to the option list (the usage lines and what the program does).
  std::string_view synopsis;
  std::vector<Option> options;  ///< besides --help and --version, which every program has
  /// The help after the option list (empty: the help ends with the list).
  std::string_view epilogue;
  /// The column at which the option list's help text starts.
  std::size_t help_column = 17;
  /// How many positional arguments the program takes at most.
  std::size_t most_positionals = 0;
};

/// Any number of positional arguments (most_positionals).
inline constexpr std::size_t kAnyNumber = std::numeric_limits<std::size_t>::max();

/// What a command line gave, in the order given.
class Arguments {
 public:
  /// True when `name` was given (a switch or an option with its value).
  bool has(std::string_view name) const;
  /// The value of the last `name` given, if any.
  std::optional<std::string> value(std::string_view name) const;
  /// Every value of `name`, in the order given.
  std::vector<std::string> values(std::string_view name) const;
  /// Every option given, as {name, value} (a switch's value is empty), in order.
  const std::vector<std::pair<std::string, std::string>>& given() const { return given_; }
  /// The positional arguments, in order.
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  friend Arguments read_arguments(const CommandLine& command_line, int argc,
                                  const char* const* argv);
  std::vector<std::pair<std::string, std::string>> given_;
  std::vector<std::string> positionals_;
};

/// Reads argv[1], ..., argv[argc - 1] by `command_line`'s table; stops after --help, -h
/// (recorded as --help) or --version. Throws UsageError.
Arguments read_arguments(const CommandLine& command_line, int argc, const char* const* argv);

/// The --help text: synopsis, option list (each listed option's "  NAME VALUE" and its
/// help at help_column, then --help and --version), epilogue.
std::string help_text(const CommandLine& command_line);

}  // namespace gcm::cli
