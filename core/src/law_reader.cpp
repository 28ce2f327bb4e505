#include "gcm/core/law_reader.hpp"

#include <algorithm>
#include <limits>

#include "gcm/core/error.hpp"

namespace gcm {

LawReader::LawReader(const LawConfig& section, std::initializer_list<std::string_view> keys)
    : section_(section), keys_(keys) {
  for (const LawSetting& setting : section_.settings) {
    if (std::find(keys_.begin(), keys_.end(), setting.key) != keys_.end()) continue;
    std::string allowed = "type";
    for (const std::string_view key : keys_) allowed += ", " + std::string(key);
    fail(setting.key, "unknown key for law '" + section_.type + "' (allowed: " + allowed + ")");
  }
}

bool LawReader::read(std::string_view key, double& target) const {
  const LawValue* value = section_.find(key);
  if (value == nullptr) return false;
  if (const auto* integer = std::get_if<std::int64_t>(value)) {
    target = static_cast<double>(*integer);
  } else if (const double* number = std::get_if<double>(value)) {
    target = *number;
  } else {
    fail(key, "must be a number, got " + describe(*value));
  }
  return true;
}

bool LawReader::read(std::string_view key, int& target) const {
  const LawValue* value = section_.find(key);
  if (value == nullptr) return false;
  const auto* integer = std::get_if<std::int64_t>(value);
  if (integer == nullptr) fail(key, "must be an integer, got " + describe(*value));
  constexpr auto kMin = std::numeric_limits<int>::min();
  constexpr auto kMax = std::numeric_limits<int>::max();
  if (*integer < kMin || *integer > kMax) {
    fail(key, "must be an integer in [" + std::to_string(kMin) + ", " + std::to_string(kMax) +
                  "], got " + describe(*value));
  }
  target = static_cast<int>(*integer);
  return true;
}

bool LawReader::read(std::string_view key, bool& target) const {
  const LawValue* value = section_.find(key);
  if (value == nullptr) return false;
  const bool* flag = std::get_if<bool>(value);
  if (flag == nullptr) fail(key, "must be true or false, got " + describe(*value));
  target = *flag;
  return true;
}

void LawReader::check(const std::string& problem) const {
  if (problem.empty()) return;
  // validate() messages start with the field name: "tolerance must be in (0, 1e-3]".
  const auto space = problem.find(' ');
  const std::string field = problem.substr(0, space);
  if (space != std::string::npos && std::find(keys_.begin(), keys_.end(), field) != keys_.end()) {
    std::string what = problem.substr(space + 1);
    if (const LawValue* value = section_.find(field)) what += ", got " + describe(*value);
    fail(field, what);
  }
  throw InputError(section_.where + ": " + problem);
}

void LawReader::fail(std::string_view key, std::string_view what) const {
  throw InputError(section_.where + "." + std::string(key) + ": " + std::string(what));
}

}  // namespace gcm
