#include "cli/number_option.hpp"

#include <fmt/format.h>

#include <exception>
#include <string>
#include <type_traits>

#include "cli/command_line.hpp"

namespace gcm::cli {

template <typename Number>
Number parse_number(std::string_view option, std::string_view text, Number low, Number high,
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
  if (used == 0 || used != text.size() || !(value >= low && value <= high)) {
    throw UsageError(fmt::format("{}: expected {}, got '{}'", option, expected, text));
  }
  return value;
}

template int parse_number<int>(std::string_view, std::string_view, int, int, std::string_view);
template double parse_number<double>(std::string_view, std::string_view, double, double,
                                     std::string_view);

}  // namespace gcm::cli
