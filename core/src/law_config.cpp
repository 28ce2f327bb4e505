#include "gcm/core/law_config.hpp"

#include <charconv>
#include <cmath>

namespace gcm {

std::string describe(const LawValue& value) {
  if (const bool* flag = std::get_if<bool>(&value)) return *flag ? "true" : "false";
  if (const auto* integer = std::get_if<std::int64_t>(&value)) return std::to_string(*integer);
  if (const auto* text = std::get_if<std::string>(&value)) return '"' + *text + '"';
  // Shortest round-trip digits, and ".0" on a whole number, as nlohmann-json prints them.
  const double number = std::get<double>(value);
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, number).ptr;
  std::string out(buffer, end);
  if (std::isfinite(number) && out.find_first_of(".e") == std::string::npos) out += ".0";
  return out;
}

const LawValue* LawConfig::find(std::string_view key) const {
  for (const LawSetting& setting : settings) {
    if (setting.key == key) return &setting.value;
  }
  return nullptr;
}

}  // namespace gcm
