#include "text_fields.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "gcm/core/error.hpp"

namespace gcm::io::detail {
namespace {

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

[[noreturn]] void fail_field(const std::string& where, std::string_view column,
                             std::string_view problem, std::string_view field) {
  throw InputError(where + ": column '" + std::string(column) + "': " + std::string(problem) +
                   " '" + std::string(field) + "'");
}

// from_chars does not accept the '+' that printf-style writers may emit.
std::string_view without_plus(std::string_view field) {
  if (field.size() > 1 && field.front() == '+' && field[1] != '-') field.remove_prefix(1);
  return field;
}

}  // namespace

std::vector<TextLine> split_lines(std::string_view text, const std::string& source) {
  std::vector<TextLine> lines;
  int number = 1;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (line.find('\0') != std::string_view::npos) {
      throw InputError(location(source, number) + ": NUL byte (a binary file, not CSV or a dump?)");
    }
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(TextLine{.number = number, .text = line});
    ++number;
    start = end + 1;
  }
  return lines;
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && is_blank(text.front())) text.remove_prefix(1);
  while (!text.empty() && is_blank(text.back())) text.remove_suffix(1);
  return text;
}

std::vector<std::string_view> split_on(std::string_view text, char separator) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    if (end == std::string_view::npos) {
      fields.push_back(trim(text.substr(start)));
      return fields;
    }
    fields.push_back(trim(text.substr(start, end - start)));
    start = end + 1;
  }
}

std::vector<std::string_view> split_whitespace(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t k = 0;
  while (k < text.size()) {
    while (k < text.size() && is_blank(text[k])) ++k;
    const std::size_t start = k;
    while (k < text.size() && !is_blank(text[k])) ++k;
    if (k > start) fields.push_back(text.substr(start, k - start));
  }
  return fields;
}

std::string location(const std::string& source, int line) {
  return source + ":" + std::to_string(line);
}

double parse_double_field(std::string_view field, const std::string& where,
                          std::string_view column) {
  const std::string_view digits = without_plus(field);
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) {
    fail_field(where, column, "out of the range of a double", field);
  }
  if (error != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    fail_field(where, column, "not a number", field);
  }
  if (!std::isfinite(value)) fail_field(where, column, "not finite", field);
  return value;
}

std::int64_t parse_integer_field(std::string_view field, const std::string& where,
                                 std::string_view column) {
  const std::string_view digits = without_plus(field);
  std::int64_t value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range)
    fail_field(where, column, "integer too large", field);
  if (error != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
    fail_field(where, column, "not an integer", field);
  }
  return value;
}

}  // namespace gcm::io::detail
