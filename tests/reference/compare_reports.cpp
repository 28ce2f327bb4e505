// gcm_reference_compare COMMITTED_DIR FRESH_DIR [--rel R] [--abs A] [--max-lines N]
//
// Compares a fresh gcm-analyze report with the committed reference (reports/reference/,
// README "Reference tables"): every number of report.json within
//
//   |fresh - committed| <= abs + rel x max(|fresh|, |committed|)
//
// (defaults abs 1e-12, rel 1e-6) except integers (counts, steps, points, dof), which must
// be equal; every string equal except for the numbers in it (each within the same
// tolerance); the same keys, array lengths, types and nulls. And tables.md and tables.tex
// line by line, their numbers to the printed precision (the tolerance plus one unit in the
// last printed digit: a value on a rounding boundary may print either way).
//
// Not compared (they legitimately differ between two correct runs), at any depth:
//   generator                  gcm version and git commit (also masked in the tables)
//   seconds, analysis_seconds  wall times
//   FIT iterations, message    optimiser diagnostics (how the optimum was reached, e.g.
//                              "... after 12 iterations"); a FIT is an object with
//                              "status" and "parameters", whose status, values,
//                              intervals and statistics are compared
//   tables.md "## Notes"       the lines of that section are those FIT messages (and the
//                              runs' messages, compared in report.json): only their
//                              number is compared
//
// Prints one line per difference (JSON path, committed, fresh, difference), the fitted laws
// first, then the tables, then the frames, at most --max-lines (40) per section, then a
// summary. Exit status: 0 the same within the tolerance,
// 1 different, 2 bad usage or an unreadable file.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace {

using Json = nlohmann::ordered_json;

struct Tolerance {
  double abs = 1e-12;
  double rel = 1e-6;
};

// Differences are printed after the comparison, most telling first: the fitted laws (what
// the tables show), then the tables themselves, then everything else (frames, run data).
struct Differences {
  long count = 0;
  long numbers = 0;           // numbers compared
  double largest_rel = 0.0;   // largest relative difference among the numbers compared
  std::string largest_where;  // and where
  int max_lines = 40;         // per section
  std::vector<std::string> fits, tables, other;

  void report(const std::string& line) {
    ++count;
    const bool fit = line.find(".fits.") != std::string::npos;
    const bool table = line.starts_with("tables.");
    (fit ? fits : table ? tables : other).push_back(line);
  }

  void print() const {
    for (const auto* section : {&fits, &tables, &other}) {
      const char* title = section == &fits     ? "fitted laws (runs[].fits)"
                          : section == &tables ? "tables.md, tables.tex"
                                               : "frames and run data";
      if (section->empty()) continue;
      std::cout << fmt::format("-- {}: {} difference(s)\n", title, section->size());
      const auto shown =
          std::min<std::size_t>(section->size(), static_cast<std::size_t>(max_lines));
      for (std::size_t k = 0; k < shown; ++k) std::cout << (*section)[k] << "\n";
      if (shown < section->size()) {
        std::cout << fmt::format("   ... {} more in this section (--max-lines)\n",
                                 section->size() - shown);
      }
    }
  }
};

bool within(double a, double b, const Tolerance& t, double slack = 0.0) {
  if (a == b) return true;
  if (!std::isfinite(a) || !std::isfinite(b)) return false;
  return std::abs(a - b) <= t.abs + t.rel * std::max(std::abs(a), std::abs(b)) + slack;
}

void note_number(Differences& d, double a, double b, const std::string& where) {
  ++d.numbers;
  if (a == b || !std::isfinite(a) || !std::isfinite(b)) return;
  const double rel = std::abs(a - b) / std::max(std::abs(a), std::abs(b));
  if (rel > d.largest_rel) {
    d.largest_rel = rel;
    d.largest_where = where;
  }
}

std::string show(const Json& j) {
  if (j.is_number_float()) return fmt::format("{:.17g}", j.get<double>());
  std::string text = j.dump();
  if (text.size() > 120) text = text.substr(0, 117) + "...";
  return text;
}

std::string kind(const Json& j) {
  if (j.is_null()) return "null";
  if (j.is_boolean()) return "boolean";
  if (j.is_number()) return "number";
  if (j.is_string()) return "string";
  if (j.is_array()) return "array";
  return "object";
}

// ---- numbers inside text ---------------------------------------------------------------

struct Token {
  bool number = false;
  std::string text;
  double value = 0.0;
  double unit = 0.0;  // one unit in the last printed digit
};

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

// Splits text into numbers ([-]digits[.digits][e[+-]digits]) and the text between them.
// A minus sign is part of a number only when it does not follow a letter, digit or '_'
// ("rho_c-1" is not "rho_c" and -1; "= -0.5" is -0.5).
std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> tokens;
  std::string text;
  std::size_t k = 0;
  auto word_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  };
  while (k < s.size()) {
    std::size_t start = k;
    bool negative = false;
    if (s[k] == '-' && k + 1 < s.size() && is_digit(s[k + 1]) && (k == 0 || !word_char(s[k - 1]))) {
      negative = true;
      ++k;
    }
    // A number starts with a digit not glued to a preceding word ("Z_0", "frame2" stay text).
    if (k < s.size() && is_digit(s[k]) && (negative || k == 0 || !word_char(s[k - 1]))) {
      std::size_t end = k;
      while (end < s.size() && is_digit(s[end])) ++end;
      int decimals = 0;
      if (end + 1 < s.size() && s[end] == '.' && is_digit(s[end + 1])) {
        ++end;
        while (end < s.size() && is_digit(s[end])) {
          ++end;
          ++decimals;
        }
      }
      int exponent = 0;
      if (end < s.size() && (s[end] == 'e' || s[end] == 'E')) {
        std::size_t e = end + 1;
        if (e < s.size() && (s[e] == '+' || s[e] == '-')) ++e;
        if (e < s.size() && is_digit(s[e])) {
          std::size_t f = e;
          while (f < s.size() && is_digit(s[f])) ++f;
          exponent = std::stoi(std::string(s.substr(end + 1, f - end - 1)));
          end = f;
        }
      }
      if (!text.empty()) tokens.push_back({.text = std::move(text)});
      text.clear();
      const std::string number(s.substr(start, end - start));
      tokens.push_back({.number = true,
                        .text = number,
                        .value = std::strtod(number.c_str(), nullptr),
                        .unit = std::pow(10.0, exponent - decimals)});
      k = end;
      continue;
    }
    k = start;
    text += s[k];
    ++k;
  }
  if (!text.empty()) tokens.push_back({.text = std::move(text)});
  return tokens;
}

// Compares two texts token by token; `printed` adds one unit of the last printed digit.
// Returns an explanation of the first difference, or nothing.
std::optional<std::string> compare_text(std::string_view a, std::string_view b, const Tolerance& t,
                                        bool printed, Differences& d, const std::string& where) {
  if (a == b) return std::nullopt;
  const std::vector<Token> ta = tokenize(a), tb = tokenize(b);
  if (ta.size() != tb.size()) return std::string("the texts differ");
  for (std::size_t k = 0; k < ta.size(); ++k) {
    if (ta[k].number != tb[k].number) return std::string("the texts differ");
    if (!ta[k].number) {
      if (ta[k].text != tb[k].text) return std::string("the texts differ");
      continue;
    }
    const double slack = printed ? 1.0001 * std::max(ta[k].unit, tb[k].unit) : 0.0;
    note_number(d, ta[k].value, tb[k].value, where);
    if (!within(ta[k].value, tb[k].value, t, slack)) {
      return fmt::format("{} against {} (difference {:.3g})", ta[k].text, tb[k].text,
                         tb[k].value - ta[k].value);
    }
  }
  return std::nullopt;
}

// ---- JSON ------------------------------------------------------------------------------

const std::set<std::string> kIgnoredEverywhere{"generator", "seconds", "analysis_seconds"};
const std::set<std::string> kIgnoredInFits{"iterations", "message"};

bool is_fit(const Json& j) {
  return j.is_object() && j.contains("status") && j.contains("parameters");
}

void compare_json(const Json& a, const Json& b, const std::string& path, const Tolerance& t,
                  Differences& d) {
  const std::string where = path.empty() ? "(root)" : path;
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    note_number(d, x, y, where);
    // Integers are counts: one more contact or frame is a change, whatever its size.
    const bool integers = a.is_number_integer() && b.is_number_integer();
    if (integers ? a != b : !within(x, y, t)) {
      const double diff = y - x;
      const double scale = std::max(std::abs(x), std::abs(y));
      d.report(fmt::format("{}: committed {}, fresh {}, difference {:.3g} (relative {:.3g})", where,
                           show(a), show(b), diff, scale > 0.0 ? std::abs(diff) / scale : 0.0));
    }
    return;
  }
  if (kind(a) != kind(b)) {
    d.report(
        fmt::format("{}: committed {} {}, fresh {} {}", where, kind(a), show(a), kind(b), show(b)));
    return;
  }
  if (a.is_string()) {
    const auto sa = a.get<std::string>(), sb = b.get<std::string>();
    if (auto why = compare_text(sa, sb, t, false, d, where)) {
      d.report(fmt::format("{}: committed \"{}\", fresh \"{}\": {}", where, sa, sb, *why));
    }
    return;
  }
  if (a.is_boolean()) {
    if (a != b) d.report(fmt::format("{}: committed {}, fresh {}", where, show(a), show(b)));
    return;
  }
  if (a.is_array()) {
    if (a.size() != b.size()) {
      d.report(fmt::format("{}: committed {} elements, fresh {}", where, a.size(), b.size()));
    }
    const std::size_t n = std::min(a.size(), b.size());
    for (std::size_t k = 0; k < n; ++k) {
      compare_json(a[k], b[k], fmt::format("{}[{}]", path, k), t, d);
    }
    return;
  }
  if (a.is_object()) {
    const bool fit = is_fit(a) && is_fit(b);
    auto ignored = [&](const std::string& key) {
      return kIgnoredEverywhere.contains(key) || (fit && kIgnoredInFits.contains(key));
    };
    for (const auto& [key, value] : a.items()) {
      if (ignored(key)) continue;
      const std::string sub = path.empty() ? key : path + "." + key;
      if (!b.contains(key)) {
        d.report(fmt::format("{}: only in the committed report ({})", sub, show(value)));
        continue;
      }
      compare_json(value, b.at(key), sub, t, d);
    }
    for (const auto& [key, value] : b.items()) {
      if (ignored(key) || a.contains(key)) continue;
      const std::string sub = path.empty() ? key : path + "." + key;
      d.report(fmt::format("{}: only in the fresh report ({})", sub, show(value)));
    }
  }
}

// ---- files -----------------------------------------------------------------------------

std::string read_text(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", file));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t at = text.find(from); at != std::string::npos;
       at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
}

void compare_tables(const std::string& name, std::string a, std::string b,
                    const std::string& generator_a, const std::string& generator_b,
                    const Tolerance& t, Differences& d) {
  replace_all(a, generator_a, "<generator>");
  replace_all(b, generator_b, "<generator>");
  const std::vector<std::string> la = lines_of(a), lb = lines_of(b);
  if (la.size() != lb.size()) {
    d.report(fmt::format("{}: committed {} lines, fresh {}", name, la.size(), lb.size()));
  }
  const std::size_t n = std::min(la.size(), lb.size());
  bool notes = false;  // in tables.md's "## Notes": the fits' messages, not compared
  for (std::size_t k = 0; k < n; ++k) {
    if (la[k].starts_with("## ")) notes = la[k] == "## Notes";
    if (notes && la[k].starts_with("- ") && lb[k].starts_with("- ")) continue;
    const std::string where = fmt::format("{}:{}", name, k + 1);
    if (auto why = compare_text(la[k], lb[k], t, true, d, where)) {
      d.report(
          fmt::format("{}: {}\n    committed: {}\n    fresh:     {}", where, *why, la[k], lb[k]));
    }
  }
}

double parse_positive(std::string_view flag, const char* text) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(value >= 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(fmt::format("{}: expected a number >= 0, got '{}'", flag, text));
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  Tolerance tolerance;
  Differences differences;
  std::vector<std::string> dirs;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string_view arg = argv[k];
      auto value = [&]() -> const char* {
        if (k + 1 >= argc) throw std::invalid_argument(fmt::format("{} needs a value", arg));
        return argv[++k];
      };
      if (arg == "--rel") {
        tolerance.rel = parse_positive(arg, value());
      } else if (arg == "--abs") {
        tolerance.abs = parse_positive(arg, value());
      } else if (arg == "--max-lines") {
        differences.max_lines = static_cast<int>(std::min(parse_positive(arg, value()), 1e6));
      } else if (arg == "--help" || arg == "-h") {
        std::cout << "usage: gcm_reference_compare COMMITTED_DIR FRESH_DIR [--rel R] [--abs A] "
                     "[--max-lines N]\n";
        return 0;
      } else if (arg.starts_with("-")) {
        throw std::invalid_argument(fmt::format("unknown option '{}'", arg));
      } else {
        dirs.emplace_back(arg);
      }
    }
    if (dirs.size() != 2) throw std::invalid_argument("expected COMMITTED_DIR and FRESH_DIR");
  } catch (const std::exception& error) {
    std::cerr << "gcm_reference_compare: " << error.what() << "\n";
    return 2;
  }

  try {
    const Json committed = Json::parse(read_text(dirs[0] + "/report.json"));
    const Json fresh = Json::parse(read_text(dirs[1] + "/report.json"));
    std::cout << fmt::format(
        "comparing {0}/report.json, tables.md, tables.tex (committed) with {1}/ (fresh): "
        "|fresh - committed| <= {2:g} + {3:g} x max(|fresh|, |committed|)\n",
        dirs[0], dirs[1], tolerance.abs, tolerance.rel);
    compare_json(committed, fresh, "", tolerance, differences);
    const std::string ga = committed.value("generator", std::string());
    const std::string gb = fresh.value("generator", std::string());
    for (const char* name : {"tables.md", "tables.tex"}) {
      compare_tables(name, read_text(dirs[0] + "/" + name), read_text(dirs[1] + "/" + name), ga, gb,
                     tolerance, differences);
    }
  } catch (const std::exception& error) {
    std::cerr << "gcm_reference_compare: " << error.what() << "\n";
    return 2;
  }
  differences.print();
  std::cout << fmt::format(
      "{} numbers compared; largest relative difference {:.3g}{}\n", differences.numbers,
      differences.largest_rel,
      differences.largest_where.empty() ? "" : fmt::format(" ({})", differences.largest_where));
  if (differences.count > 0) {
    std::cout << fmt::format(
        "reference check FAILED: {} difference(s) beyond the tolerance. If the change is "
        "intended, regenerate the reference (scripts/reference.sh --regenerate) and commit "
        "it with the reason.\n",
        differences.count);
    return 1;
  }
  std::cout << "reference check passed\n";
  return 0;
}
