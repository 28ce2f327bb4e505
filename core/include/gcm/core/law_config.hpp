#pragma once
// The config's law section (docs/design.md §3.1) as it was written: the law's name and
// its other keys, uninterpreted. io reads and writes it; the law named by `type` parses
// its own keys (gcm/core/law_reader.hpp, from the solver's registry), since io may not
// depend on the solver and only the law knows what its keys mean.
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace gcm {

/// A JSON scalar: an integer literal, any other (finite) number, a boolean or a string.
using LawValue = std::variant<bool, std::int64_t, double, std::string>;

/// `value` as JSON writes it (2.0 as "2.0", strings quoted), for messages.
std::string describe(const LawValue& value);

struct LawSetting {
  std::string key;
  LawValue value;
  bool operator==(const LawSetting&) const = default;
};

struct LawConfig {
  /// A registered law's name (gcm::solver::contact_laws()), "hertz" by default.
  std::string type = "hertz";
  /// Every other key of the section, sorted by key; once resolved by the law
  /// (solver::resolved), its every key with the default filled in.
  std::vector<LawSetting> settings{};
  /// Where the section was read, "SOURCE: PATH" (e.g. "config.json: law"), so that the
  /// law's messages name the file and JSON path. Not part of the config's value.
  std::string where = "law";

  /// nullptr when the section has no such key.
  const LawValue* find(std::string_view key) const;
};

}  // namespace gcm
