#pragma once
// Strict reading of a law's own keys from its config section (gcm/core/law_config.hpp),
// with the messages of the config reader: "SOURCE: law.KEY: what is wrong[, got VALUE]".
// A law's factory (solver registry) reads its options with it.
//
//   const LawReader reader(section, {"stiffness"});  // refuses any other key
//   reader.read("stiffness", options.stiffness);
//   reader.check(options.validate());                // "stiffness must be > 0"
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "gcm/core/law_config.hpp"

namespace gcm {

class LawReader {
 public:
  /// Throws InputError for a key of `section` outside `keys` (naming the allowed ones).
  LawReader(const LawConfig& section, std::initializer_list<std::string_view> keys);

  /// Reads `key` into `target` when present (otherwise `target` keeps its default).
  /// Numbers accept integer literals; integers refuse fractional ones (2.0, 1e3) and
  /// values outside int; booleans are never numbers. Throws InputError naming the key.
  bool read(std::string_view key, double& target) const;
  bool read(std::string_view key, int& target) const;
  bool read(std::string_view key, bool& target) const;

  /// Reports an options validate() message ("field must be ...") against the section:
  /// "SOURCE: law.field: must be ..., got VALUE". No-op when empty.
  void check(const std::string& problem) const;
  /// Throws InputError "SOURCE: law.KEY: what".
  [[noreturn]] void fail(std::string_view key, std::string_view what) const;

 private:
  const LawConfig& section_;
  std::vector<std::string_view> keys_;
};

}  // namespace gcm
