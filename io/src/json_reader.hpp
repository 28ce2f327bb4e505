#pragma once
// Strict reading of JSON documents (configs, run.json): every error is an InputError
// "SOURCE: JSON.PATH: what is wrong[, got VALUE]". Internal to io: nlohmann-json must
// not appear in public headers.
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace gcm::io::detail {

using Json = nlohmann::json;
/// Keeps keys in insertion order, so that written files read in a sensible order.
using OrderedJson = nlohmann::ordered_json;

/// Where a value sits: its file (for the message) and its JSON path ("a.b[0].c"; empty
/// for the document root).
class JsonPath {
 public:
  explicit JsonPath(std::string source, std::string path = {})
      : source_(std::move(source)), path_(std::move(path)) {}
  JsonPath key(std::string_view name) const;
  JsonPath element(std::size_t index) const;
  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }
  /// Throws InputError "SOURCE: PATH: what" ("SOURCE: top level: what" at the root).
  [[noreturn]] void fail(std::string_view what) const;

 private:
  std::string source_;
  std::string path_;
};

/// Parses JSON text (RFC 8259, no comments). Syntax errors name the line and column;
/// duplicate keys and numbers that overflow a double name their JSON path.
Json parse_strict(std::string_view text, const std::string& source);

/// A value as written in JSON, shortened for error messages.
std::string describe(const Json& value);

// Typed conversions; each fails naming the path and the offending value. Integer
// fields refuse fractional literals (1e3, 2.0); float fields accept integer literals;
// booleans are never numbers.
double to_double(const Json& value, const JsonPath& where);  ///< finite
int to_int(const Json& value, const JsonPath& where);
std::uint64_t to_uint64(const Json& value, const JsonPath& where);
bool to_bool(const Json& value, const JsonPath& where);
std::string to_string(const Json& value, const JsonPath& where);
std::vector<double> to_doubles(const Json& value, const JsonPath& where);

/// What an ObjectReader does with keys outside its allowed list.
enum class UnknownKeys {
  reject,  ///< user-written files (configs): a typo must not pass silently
  ignore,  ///< machine-written files (run.json): later versions may add keys
};

/// One JSON object read against a fixed list of allowed keys. Unknown keys are
/// refused on construction (with a "did you mean" suggestion), so that a typo is
/// reported before the "missing" error it would otherwise cause.
class ObjectReader {
 public:
  ObjectReader(const Json& object, JsonPath where, std::initializer_list<std::string_view> allowed,
               UnknownKeys unknown = UnknownKeys::reject);

  const JsonPath& where() const { return where_; }
  JsonPath path_of(std::string_view key) const { return where_.key(key); }
  /// nullptr when absent.
  const Json* find(std::string_view key) const;
  /// Fails "missing" (plus `hint`) when absent.
  const Json& require(std::string_view key, std::string_view hint = {}) const;
  bool allows(std::string_view key) const;

  /// Reads `key` into `target` when present (otherwise `target` keeps its default).
  template <class T>
  bool read(std::string_view key, T& target) const {
    const Json* value = find(key);
    if (value == nullptr) return false;
    convert(*value, path_of(key), target);
    return true;
  }
  template <class T>
  void read_required(std::string_view key, T& target, std::string_view hint = {}) const {
    convert(require(key, hint), path_of(key), target);
  }

  /// Reports a message of a core validate() ("field_name must be ...") against this
  /// object: "SOURCE: PATH.field_name: must be ..., got VALUE". No-op when empty.
  void check(const std::string& problem) const;

 private:
  static void convert(const Json& value, const JsonPath& where, double& target) {
    target = to_double(value, where);
  }
  static void convert(const Json& value, const JsonPath& where, int& target) {
    target = to_int(value, where);
  }
  static void convert(const Json& value, const JsonPath& where, std::uint64_t& target) {
    target = to_uint64(value, where);
  }
  static void convert(const Json& value, const JsonPath& where, bool& target) {
    target = to_bool(value, where);
  }
  static void convert(const Json& value, const JsonPath& where, std::string& target) {
    target = to_string(value, where);
  }
  static void convert(const Json& value, const JsonPath& where, std::vector<double>& target) {
    target = to_doubles(value, where);
  }

  const Json& object_;
  JsonPath where_;
  std::vector<std::string> allowed_;
};

}  // namespace gcm::io::detail
