#pragma once
// Line and field parsing for the text packing formats, with errors that name
// "FILE:LINE: column 'NAME': ...".
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gcm::io::detail {

/// One line of a text file: its 1-based number and its text without the line end
/// ("\n" or "\r\n").
struct TextLine {
  int number = 0;
  std::string_view text;
};

/// Splits `text` into lines. Throws InputError "SOURCE:LINE: NUL byte ..." when the text
/// holds a NUL byte (a binary file or a corrupt copy).
std::vector<TextLine> split_lines(std::string_view text, const std::string& source);

std::string_view trim(std::string_view text);
/// Fields separated by `separator`, each trimmed of spaces and tabs.
std::vector<std::string_view> split_on(std::string_view text, char separator);
/// Fields separated by runs of spaces and tabs.
std::vector<std::string_view> split_whitespace(std::string_view text);

/// "SOURCE:LINE", the location prefix of a message.
std::string location(const std::string& source, int line);

/// A finite double written in full in `field` (a leading '+' is allowed). Throws
/// InputError "LOCATION: column 'COLUMN': not a number 'FIELD'" (or not finite).
double parse_double_field(std::string_view field, const std::string& where,
                          std::string_view column);
/// An integer written in full in `field`. Throws InputError like parse_double_field.
std::int64_t parse_integer_field(std::string_view field, const std::string& where,
                                 std::string_view column);

}  // namespace gcm::io::detail
