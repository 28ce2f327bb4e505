#include "cli/command_line.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace gcm::cli {
namespace {

// Every program has these two; they end the reading (command_line.hpp).
constexpr Option kHelp{.name = "--help", .value = "", .help = "this text"};
constexpr Option kVersion{.name = "--version", .value = "", .help = "version and build"};

const Option* find_option(const CommandLine& command_line, std::string_view name) {
  const auto found = std::find_if(command_line.options.begin(), command_line.options.end(),
                                  [&](const Option& option) { return option.name == name; });
  return found == command_line.options.end() ? nullptr : &*found;
}

// "  --out DIR      output directory": the name and value, the help from `column` on.
std::string option_lines(const Option& option, std::size_t column) {
  const std::string label = option.value.empty()
                                ? fmt::format("  {}", option.name)
                                : fmt::format("  {} {}", option.name, option.value);
  std::string lines;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = option.help.find('\n', start);
    const std::string_view head = start == 0 ? std::string_view(label) : std::string_view();
    lines.append(head).append(std::max(column, head.size() + 1) - head.size(), ' ');
    lines.append(option.help.substr(start, end - start)).append(1, '\n');
    if (end == std::string_view::npos) return lines;
    start = end + 1;
  }
}

}  // namespace

bool Arguments::has(std::string_view name) const {
  return std::any_of(given_.begin(), given_.end(),
                     [&](const auto& entry) { return entry.first == name; });
}

std::optional<std::string> Arguments::value(std::string_view name) const {
  const auto last = std::find_if(given_.rbegin(), given_.rend(),
                                 [&](const auto& entry) { return entry.first == name; });
  if (last == given_.rend()) return std::nullopt;
  return last->second;
}

std::vector<std::string> Arguments::values(std::string_view name) const {
  std::vector<std::string> all;
  for (const auto& [given, value] : given_) {
    if (given == name) all.push_back(value);
  }
  return all;
}

Arguments read_arguments(const CommandLine& command_line, int argc, const char* const* argv) {
  Arguments arguments;
  for (int k = 1; k < argc; ++k) {
    const std::string_view arg = argv[k];
    if (arg == kHelp.name || arg == "-h" || arg == kVersion.name) {
      arguments.given_.emplace_back(arg == kVersion.name ? kVersion.name : kHelp.name, "");
      return arguments;
    }
    if (!arg.starts_with('-')) {
      if (arguments.positionals_.size() >= command_line.most_positionals) {
        throw UsageError(fmt::format("unknown argument '{}'", arg));
      }
      arguments.positionals_.emplace_back(arg);
      continue;
    }
    const Option* option = find_option(command_line, arg);
    if (option == nullptr) throw UsageError(fmt::format("unknown argument '{}'", arg));
    std::string value;
    if (!option->value.empty()) {
      if (k + 1 >= argc) throw UsageError(fmt::format("{} needs a value", arg));
      value = argv[++k];
    }
    arguments.given_.emplace_back(arg, std::move(value));
  }
  return arguments;
}

std::string help_text(const CommandLine& command_line) {
  std::string text(command_line.synopsis);
  text += '\n';
  for (const Option& option : command_line.options) {
    if (!option.help.empty()) text += option_lines(option, command_line.help_column);
  }
  text += option_lines(kHelp, command_line.help_column);
  text += option_lines(kVersion, command_line.help_column);
  if (!command_line.epilogue.empty()) text.append(1, '\n').append(command_line.epilogue);
  return text;
}

}  // namespace gcm::cli
