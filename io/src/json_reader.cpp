#include "json_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "gcm/core/error.hpp"

namespace gcm::io::detail {
namespace {

// nlohmann prefixes its messages with "[json.exception.parse_error.101] "; users do not
// need the library's error code.
std::string without_library_prefix(const std::string& message) {
  if (message.starts_with("[json.exception.")) {
    const auto end = message.find("] ");
    if (end != std::string::npos) return message.substr(end + 2);
  }
  return message;
}

// The position of the value being parsed, tracked through the parser callback so that
// errors the parser itself cannot place (duplicate keys, overflow) name a JSON path.
struct Level {
  bool array = false;
  std::string key;        // object: the key of the member being parsed
  std::size_t index = 0;  // array: the index of the element being parsed
  std::set<std::string> keys;
};

std::string path_of(const std::vector<Level>& levels) {
  std::string path;
  for (const Level& level : levels) {
    if (level.array) {
      path += '[';
      path += std::to_string(level.index);
      path += ']';
    } else if (!level.key.empty()) {
      if (!path.empty()) path += ".";
      path += level.key;
    }
  }
  return path;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

JsonPath JsonPath::key(std::string_view name) const {
  return JsonPath(source_, path_.empty() ? std::string(name) : path_ + "." + std::string(name));
}

JsonPath JsonPath::element(std::size_t index) const {
  return JsonPath(source_, path_ + "[" + std::to_string(index) + "]");
}

void JsonPath::fail(std::string_view what) const {
  throw InputError(source_ + ": " + (path_.empty() ? std::string("top level") : path_) + ": " +
                   std::string(what));
}

Json parse_strict(std::string_view text, const std::string& source) {
  std::vector<Level> levels;
  const Json::parser_callback_t track = [&](int /*depth*/, Json::parse_event_t event,
                                            Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        levels.emplace_back();
        break;
      case Json::parse_event_t::array_start:
        levels.emplace_back().array = true;
        break;
      case Json::parse_event_t::key: {
        Level& level = levels.back();
        level.key = parsed.get<std::string>();
        if (!level.keys.insert(level.key).second) {
          JsonPath(source, path_of(levels)).fail("duplicate key");
        }
        break;
      }
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        levels.pop_back();
        if (!levels.empty() && levels.back().array) ++levels.back().index;
        break;
      case Json::parse_event_t::value:
        if (!levels.empty() && levels.back().array) ++levels.back().index;
        break;
    }
    return true;
  };
  try {
    return Json::parse(text.data(), text.data() + text.size(), track, /*allow_exceptions=*/true,
                       /*ignore_comments=*/false);
  } catch (const Json::out_of_range& error) {
    // Number overflow (1e999): JSON cannot hold inf, so neither can a gcm file.
    JsonPath(source, path_of(levels))
        .fail(without_library_prefix(error.what()) + " (numbers must be finite doubles)");
  } catch (const Json::exception& error) {
    throw InputError(source + ": invalid JSON: " + without_library_prefix(error.what()));
  }
}

std::string describe(const Json& value) {
  constexpr std::size_t kMaxLength = 60;
  std::string text = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  if (text.size() > kMaxLength) text = text.substr(0, kMaxLength - 3) + "...";
  return text;
}

double to_double(const Json& value, const JsonPath& where) {
  if (!value.is_number()) where.fail("must be a number, got " + describe(value));
  const double number = value.get<double>();
  if (!std::isfinite(number)) where.fail("must be a finite number, got " + describe(value));
  return number;
}

int to_int(const Json& value, const JsonPath& where) {
  if (!value.is_number_integer()) where.fail("must be an integer, got " + describe(value));
  constexpr auto kMin = std::numeric_limits<int>::min();
  constexpr auto kMax = std::numeric_limits<int>::max();
  const bool in_range =
      value.is_number_unsigned()
          ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(kMax)
          : value.get<std::int64_t>() >= kMin && value.get<std::int64_t>() <= kMax;
  if (!in_range) {
    where.fail("must be an integer in [" + std::to_string(kMin) + ", " + std::to_string(kMax) +
               "], got " + describe(value));
  }
  return static_cast<int>(value.get<std::int64_t>());
}

std::uint64_t to_uint64(const Json& value, const JsonPath& where) {
  if (!value.is_number_integer()) {
    where.fail("must be a non-negative integer, got " + describe(value));
  }
  if (!value.is_number_unsigned() && value.get<std::int64_t>() < 0) {
    where.fail("must be a non-negative integer, got " + describe(value));
  }
  return value.get<std::uint64_t>();
}

bool to_bool(const Json& value, const JsonPath& where) {
  if (!value.is_boolean()) where.fail("must be true or false, got " + describe(value));
  return value.get<bool>();
}

std::string to_string(const Json& value, const JsonPath& where) {
  if (!value.is_string()) where.fail("must be a string, got " + describe(value));
  return value.get<std::string>();
}

std::vector<double> to_doubles(const Json& value, const JsonPath& where) {
  if (!value.is_array()) where.fail("must be an array of numbers, got " + describe(value));
  std::vector<double> numbers;
  numbers.reserve(value.size());
  for (std::size_t k = 0; k < value.size(); ++k) {
    numbers.push_back(to_double(value[k], where.element(k)));
  }
  return numbers;
}

ObjectReader::ObjectReader(const Json& object, JsonPath where,
                           std::initializer_list<std::string_view> allowed, UnknownKeys unknown)
    : object_(object), where_(std::move(where)), allowed_(allowed.begin(), allowed.end()) {
  if (!object_.is_object()) where_.fail("must be a JSON object, got " + describe(object_));
  if (unknown == UnknownKeys::ignore) return;
  for (const auto& item : object_.items()) {
    if (allows(item.key())) continue;
    std::string what = "unknown key (allowed: ";
    for (std::size_t k = 0; k < allowed_.size(); ++k) what += (k ? ", " : "") + allowed_[k];
    what += ")";
    constexpr std::size_t kMaxTypoDistance = 2;
    for (const std::string& candidate : allowed_) {
      if (edit_distance(item.key(), candidate) <= kMaxTypoDistance) {
        what += "; did you mean '" + candidate + "'?";
        break;
      }
    }
    path_of(item.key()).fail(what);
  }
}

bool ObjectReader::allows(std::string_view key) const {
  return std::find(allowed_.begin(), allowed_.end(), key) != allowed_.end();
}

const Json* ObjectReader::find(std::string_view key) const {
  const auto found = object_.find(key);
  return found == object_.end() ? nullptr : &*found;
}

const Json& ObjectReader::require(std::string_view key, std::string_view hint) const {
  const Json* value = find(key);
  if (value == nullptr) {
    path_of(key).fail(hint.empty() ? std::string("missing")
                                   : "missing (" + std::string(hint) + ")");
  }
  return *value;
}

void ObjectReader::check(const std::string& problem) const {
  if (problem.empty()) return;
  // Core validate() messages start with the field name: "poisson_ratio must be in (-1, 0.5)".
  const auto space = problem.find(' ');
  if (space != std::string::npos && allows(problem.substr(0, space))) {
    const std::string field = problem.substr(0, space);
    std::string what = problem.substr(space + 1);
    if (const Json* value = find(field)) what += ", got " + describe(*value);
    path_of(field).fail(what);
  }
  where_.fail(problem);
}

}  // namespace gcm::io::detail
