// gcm-deposit: writes a ballistic-deposition bed as a CSV packing (x,y,z,r,material),
// the generator of the example packings in data/. Radii and materials are drawn as
// gcm-simulate draws them (solver::draw_radii, draw_materials), so the same count,
// radius law, fractions, die and seed give the same bed as a ballistic config.
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cli/program.hpp"
#include "gcm/core/config.hpp"
#include "gcm/core/die.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/config_io.hpp"
#include "gcm/io/packing_io.hpp"
#include "gcm/solver/deposition.hpp"
#include "wait_policy.hpp"

namespace {

constexpr std::string_view kSynopsis =
    R"(usage: gcm-deposit --count N RADIUS --die-diameter D [--seed S]
                   [--material-fractions F0,F1,...] --out FILE.csv
       gcm-deposit --config FILE.json --out FILE.csv

Deposits N spheres ballistically, with restructuring (docs/physics.md §5), in a
cylindrical die of diameter D (m) on a lower punch at z = 0, and writes them as a
CSV packing (x,y,z,r,material; SI units) for gcm-simulate's "bed": {"method": "file"}.
Prints the deposition summary (time, overall and bulk packing fraction) to stderr.

RADIUS (m) is one of
  --radius R                                   every sphere of radius R
  --radius-distribution uniform   --radius-min A --radius-max B
  --radius-distribution normal    --radius-mean M --radius-std-dev S --radius-min A --radius-max B
  --radius-distribution lognormal (--radius-median M | --radius-mu MU) --radius-sigma S
                                  --radius-min A --radius-max B
  --radius-distribution table     --radius-table R0:F0,R1:F1,...
normal and lognormal are truncated to [A, B]; lognormal: ln R is normal with mean
ln M (= MU) and standard deviation S; table: radii with number fractions summing to 1.
)";

[[noreturn]] void bad(std::string_view flag, std::string_view what) {
  throw gcm::InputError(fmt::format("{}: {}", flag, what));
}

double parse_real(std::string_view flag, std::string_view text) {
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(std::string(text), &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    bad(flag, fmt::format("expected a finite number, got '{}'", text));
  }
  return value;
}

double parse_positive(std::string_view flag, std::string_view text) {
  const double value = parse_real(flag, text);
  if (!(value > 0.0) || value > 1e12) {
    bad(flag, fmt::format("expected a positive number, got '{}'", text));
  }
  return value;
}

std::uint64_t parse_unsigned(std::string_view flag, std::string_view text, std::uint64_t most) {
  std::uint64_t value = 0;
  if (text.empty()) bad(flag, "expected a non-negative integer, got ''");
  for (const char c : text) {
    const auto digit = static_cast<std::uint64_t>(c - '0');
    if (c < '0' || c > '9' || value > (most - digit) / 10) {
      bad(flag, fmt::format("expected an integer in [0, {}], got '{}'", most, text));
    }
    value = 10 * value + digit;
  }
  return value;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

std::vector<gcm::RadiusFraction> parse_table(std::string_view flag, std::string_view text) {
  std::vector<gcm::RadiusFraction> table;
  for (const std::string_view row : split(text, ',')) {
    const std::vector<std::string_view> pair = split(row, ':');
    if (pair.size() != 2) bad(flag, fmt::format("expected RADIUS:FRACTION, got '{}'", row));
    table.push_back(
        {.radius = parse_positive(flag, pair[0]), .fraction = parse_positive(flag, pair[1])});
  }
  return table;
}

// The flag of each RadiusDistribution field (the first word of its validate() messages).
const std::map<std::string, std::string, std::less<>> kRadiusFlags = {
    {"radius", "--radius"},      {"min", "--radius-min"},         {"max", "--radius-max"},
    {"mean", "--radius-mean"},   {"std_dev", "--radius-std-dev"}, {"median", "--radius-median"},
    {"sigma", "--radius-sigma"}, {"table", "--radius-table"}};

// The options; the help above describes those it does not list.
gcm::cli::CommandLine deposit_command_line() {
  gcm::cli::CommandLine command_line{
      .program = "gcm-deposit",
      .synopsis = kSynopsis,
      .options = {{"--seed", "S",
                   "unsigned 64-bit seed of the drop points, radii and materials\n"
                   "(default 1, as bed.seed)"},
                  {"--material-fractions", "...",
                   "number fractions of materials 0, 1, ... (the material column;\n"
                   "default: all material 0)"},
                  {"--config", "FILE.json",
                   "take particles.count, particles.radius, the material fractions,\n"
                   "die.diameter and bed.seed from a gcm-simulate config with\n"
                   "\"bed\": {\"method\": \"ballistic\"} (no other bed flags then)"},
                  {"--count", "N", ""},
                  {"--die-diameter", "D", ""},
                  {"--out", "FILE.csv", ""},
                  {"--radius-distribution", "NAME", ""},
                  {"--radius-mu", "MU", ""}},
      .epilogue = "",
      .help_column = 27,
      .most_positionals = 0};
  for (const auto& [field, flag] : kRadiusFlags) command_line.options.push_back({flag, "X", ""});
  return command_line;
}

// The radius flags each distribution takes.
std::vector<std::string_view> radius_flags(gcm::RadiusDistributionType type) {
  using gcm::RadiusDistributionType;
  switch (type) {
    case RadiusDistributionType::monodisperse:
      return {"--radius"};
    case RadiusDistributionType::uniform:
      return {"--radius-min", "--radius-max"};
    case RadiusDistributionType::normal:
      return {"--radius-mean", "--radius-std-dev", "--radius-min", "--radius-max"};
    case RadiusDistributionType::lognormal:
      return {"--radius-median", "--radius-mu", "--radius-sigma", "--radius-min", "--radius-max"};
    case RadiusDistributionType::table:
      return {"--radius-table"};
  }
  return {};
}

struct Request {
  int count = 0;
  gcm::RadiusDistribution radius;
  double die_diameter = 0.0;
  std::uint64_t seed = 1;
  std::vector<double> material_fractions{1.0};
};

// Builds the radius law from the --radius* flags given (flag -> text).
gcm::RadiusDistribution radius_from_flags(
    const std::map<std::string, std::string, std::less<>>& given) {
  using gcm::RadiusDistributionType;
  gcm::RadiusDistribution radius;
  const auto name = given.find("--radius-distribution");
  if (name == given.end()) {
    radius.type = RadiusDistributionType::monodisperse;
  } else {
    try {
      radius.type = gcm::radius_distribution_from_string(name->second);
    } catch (const gcm::InputError& error) {
      bad("--radius-distribution", error.what());
    }
  }
  const std::vector<std::string_view> allowed = radius_flags(radius.type);
  for (const auto& [flag, text] : given) {
    if (flag == "--radius-distribution") continue;
    bool ok = false;
    for (const std::string_view a : allowed) ok = ok || a == flag;
    if (!ok) {
      std::string takes;
      for (const std::string_view a : allowed)
        takes += (takes.empty() ? "" : ", ") + std::string(a);
      bad(flag, fmt::format("not used with --radius-distribution {} (it takes: {})",
                            gcm::to_string(radius.type), takes));
    }
  }
  const auto need = [&](std::string_view flag) -> const std::string& {
    const auto it = given.find(flag);
    if (it == given.end()) {
      bad(flag, fmt::format("required with --radius-distribution {}", gcm::to_string(radius.type)));
    }
    return it->second;
  };
  switch (radius.type) {
    case RadiusDistributionType::monodisperse:
      radius.radius = parse_positive("--radius", need("--radius"));
      break;
    case RadiusDistributionType::uniform:
      break;
    case RadiusDistributionType::normal:
      radius.mean = parse_real("--radius-mean", need("--radius-mean"));
      radius.std_dev = parse_positive("--radius-std-dev", need("--radius-std-dev"));
      break;
    case RadiusDistributionType::lognormal: {
      const bool has_mu = given.count("--radius-mu") != 0;
      if (has_mu && given.count("--radius-median") != 0) {
        bad("--radius-mu", "give --radius-median or --radius-mu (= ln(median / 1 m)), not both");
      }
      if (has_mu) {
        const double mu = parse_real("--radius-mu", need("--radius-mu"));
        radius.median = std::exp(mu);
        if (!(std::isfinite(radius.median) && radius.median > 0.0)) {
          bad("--radius-mu",
              fmt::format("exp(mu) must be a finite radius > 0 (m), got mu = {}", mu));
        }
      } else {
        radius.median = parse_positive("--radius-median", need("--radius-median"));
      }
      radius.sigma = parse_positive("--radius-sigma", need("--radius-sigma"));
      break;
    }
    case RadiusDistributionType::table:
      radius.table = parse_table("--radius-table", need("--radius-table"));
      break;
  }
  if (radius.type == RadiusDistributionType::uniform ||
      radius.type == RadiusDistributionType::normal ||
      radius.type == RadiusDistributionType::lognormal) {
    radius.min = parse_positive("--radius-min", need("--radius-min"));
    radius.max = parse_positive("--radius-max", need("--radius-max"));
  }
  if (const std::string problem = radius.validate(); !problem.empty()) {
    const std::string field = problem.substr(0, problem.find(' '));
    const auto flag = kRadiusFlags.find(field);
    if (flag != kRadiusFlags.end()) bad(flag->second, problem.substr(field.size() + 1));
    bad("--radius-distribution " + gcm::to_string(radius.type), problem);
  }
  return radius;
}

Request request_from_config(const std::string& file) {
  const gcm::SimulationConfig config = gcm::io::read_config(file);
  if (config.bed.method != gcm::BedMethod::ballistic) {
    throw gcm::InputError(fmt::format("{}: bed.method must be 'ballistic' for gcm-deposit", file));
  }
  Request request;
  request.count = config.particles.count;
  request.radius = config.particles.radius;
  request.die_diameter = config.die.diameter;
  request.seed = config.bed.seed;
  request.material_fractions.clear();
  for (const gcm::MaterialEntry& entry : config.particles.materials) {
    request.material_fractions.push_back(entry.fraction);
  }
  return request;
}

}  // namespace

int main(int argc, char** argv) {
  gcm::apps::use_passive_wait_policy(argv);
  static const gcm::cli::CommandLine command_line = deposit_command_line();
  return gcm::cli::run_program(command_line, argc, argv, [](const gcm::cli::Arguments& given) {
    std::map<std::string, std::string, std::less<>> radius_given;
    for (const auto& [arg, value] : given.given()) {
      if (arg.starts_with("--radius") && !radius_given.emplace(arg, value).second) {
        bad(arg, "given twice");
      }
    }
    const std::optional<std::string> config_file = given.value("--config");
    const std::optional<std::string> count_text = given.value("--count"),
                                     diameter_text = given.value("--die-diameter"),
                                     seed_text = given.value("--seed"),
                                     fractions_text = given.value("--material-fractions");
    const std::string out = given.value("--out").value_or("");
    if (out.empty()) throw gcm::InputError("--out is required");
    Request request;
    if (config_file) {
      if (count_text || diameter_text || seed_text || fractions_text || !radius_given.empty()) {
        throw gcm::InputError(
            "--config takes the bed from the config: no --count, --radius*, --die-diameter, "
            "--seed or --material-fractions with it");
      }
      request = request_from_config(*config_file);
    } else {
      if (!count_text || !diameter_text || radius_given.empty()) {
        throw gcm::InputError(
            "--count, a radius (--radius or --radius-distribution), --die-diameter and --out are "
            "required (or --config and --out)");
      }
      request.count = static_cast<int>(
          parse_unsigned("--count", *count_text, std::numeric_limits<int>::max() / 2));
      if (request.count < 1) bad("--count", "must be >= 1");
      request.radius = radius_from_flags(radius_given);
      request.die_diameter = parse_positive("--die-diameter", *diameter_text);
      if (seed_text) {
        request.seed =
            parse_unsigned("--seed", *seed_text, std::numeric_limits<std::uint64_t>::max());
      }
      if (fractions_text) {
        request.material_fractions.clear();
        double sum = 0.0;
        for (const std::string_view f : split(*fractions_text, ',')) {
          request.material_fractions.push_back(parse_positive("--material-fractions", f));
          sum += request.material_fractions.back();
        }
        if (std::abs(sum - 1.0) > 1e-9) {
          bad("--material-fractions",
              fmt::format("fractions must sum to 1 (within 1e-9), got {}", sum));
        }
      }
    }
    // The die rule of deposition (gcm/core/die.hpp), D/2 >= 3 R_max; the message is the config's.
    const double largest = request.radius.largest();
    if (!gcm::die_fits_deposition(0.5 * request.die_diameter, largest)) {
      bad("--die-diameter",
          fmt::format("must be at least {} particle diameters for ballistic deposition ({} x the "
                      "largest radius {} m = {} m), got {}",
                      gcm::kMinDepositionDieRadii, 2.0 * gcm::kMinDepositionDieRadii, largest,
                      2.0 * gcm::min_deposition_die_radius(largest), request.die_diameter));
    }
    gcm::Packing packing;
    packing.radii = gcm::solver::draw_radii(request.radius, request.count, request.seed);
    packing.material =
        gcm::solver::draw_materials(request.material_fractions, request.count, request.seed);
    // Placeholders: the CSV carries only the material index (gcm-simulate's config
    // supplies the materials).
    packing.materials.assign(request.material_fractions.size(),
                             gcm::Material{.young_modulus = 1.0, .poisson_ratio = 0.0});
    gcm::solver::DepositionOptions options;
    options.die_radius = 0.5 * request.die_diameter;
    options.seed = request.seed;
    const auto summary = gcm::solver::deposit_ballistic(packing.radii, options, packing.positions);
    if (summary.status == gcm::solver::DepositionStatus::invalid_input) {
      throw gcm::InputError(summary.message);
    }
    if (!summary.ok()) throw std::runtime_error(summary.brief_report());
    gcm::io::write_packing_csv(out, packing);
    fmt::print(stderr, "gcm-deposit: radius {}\ngcm-deposit: {}\n", request.radius.describe(),
               summary.brief_report());
    return 0;
  });
}
