#include "gcm/io/config_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>
#include <variant>
#include <vector>

#include "atomic_file.hpp"
#include "config_json.hpp"
#include "gcm/core/die.hpp"
#include "gcm/core/error.hpp"

namespace gcm::io {
namespace detail {
namespace {

namespace fs = std::filesystem;

/// Material number fractions must sum to 1 within this (they are typed by hand).
constexpr double kFractionSumTolerance = 1e-9;
/// Upper bound on a generated bed: random close packing ...
constexpr double kMaxPackingFraction = 0.64;
/// ... in a column this many particle diameters high (see config_io.hpp).
constexpr double kMaxColumnDiameters = 1000.0;

// Core from_string functions throw InputError naming the allowed values; the path is
// added here.
template <class Parse>
auto parse_enum(const ObjectReader& reader, std::string_view key, const std::string& name,
                Parse parse) {
  try {
    return parse(name);
  } catch (const InputError& error) {
    reader.path_of(key).fail(error.what());
  }
}

void read_material(const Json& value, const JsonPath& where, MaterialEntry& entry) {
  const ObjectReader reader(value, where, {"young_modulus", "poisson_ratio", "fraction"});
  reader.read_required("young_modulus", entry.material.young_modulus);
  reader.read_required("poisson_ratio", entry.material.poisson_ratio);
  reader.read("fraction", entry.fraction);
  reader.check(entry.material.validate());
  if (!(entry.fraction > 0.0 && entry.fraction <= 1.0)) reader.check("fraction must be in (0, 1]");
}

void read_bed(const ObjectReader& top, const fs::path& base_dir, BedConfig& bed) {
  const Json* value = top.find("bed");
  if (value == nullptr) return;
  const ObjectReader reader(*value, top.path_of("bed"),
                            {"method", "seed", "path", "z_lower", "z_upper", "dump_step"});
  std::string method = to_string(bed.method);
  reader.read("method", method);
  bed.method = parse_enum(reader, "method", method, bed_method_from_string);
  if (bed.method == BedMethod::ballistic) {
    for (const char* key : {"path", "z_lower", "z_upper", "dump_step"}) {
      if (reader.find(key) != nullptr) reader.path_of(key).fail("only with bed.method 'file'");
    }
    reader.read("seed", bed.seed);
    return;
  }
  if (reader.find("seed") != nullptr)
    reader.path_of("seed").fail("only with bed.method 'ballistic'");
  std::string path;
  reader.read_required("path", path, "required with bed.method 'file'");
  if (path.empty()) reader.path_of("path").fail("must name a CSV, LAMMPS dump or LAMMPS data file");
  std::error_code error;
  const fs::path base = fs::absolute(base_dir, error);
  if (error)
    reader.path_of("path").fail("cannot resolve against " + base_dir.string() + ": " +
                                error.message());
  bed.path = (base / path).lexically_normal();
  double z = 0.0;
  if (reader.read("z_lower", z)) bed.z_lower = z;
  if (reader.read("z_upper", z)) bed.z_upper = z;
  if (bed.z_lower && bed.z_upper && !(*bed.z_lower < *bed.z_upper)) {
    reader.path_of("z_upper").fail(
        fmt::format("must be > bed.z_lower = {} m, got {}", *bed.z_lower, *bed.z_upper));
  }
  // to_uint64 refuses negative and fractional steps, naming bed.dump_step.
  std::uint64_t step = 0;
  if (reader.read("dump_step", step)) bed.dump_step = step;
}

// The keys each radius distribution takes besides "distribution" (lognormal: median or mu).
std::vector<std::string_view> radius_keys(RadiusDistributionType type) {
  switch (type) {
    case RadiusDistributionType::monodisperse:
      return {"radius"};
    case RadiusDistributionType::uniform:
      return {"min", "max"};
    case RadiusDistributionType::normal:
      return {"mean", "std_dev", "min", "max"};
    case RadiusDistributionType::lognormal:
      return {"median", "mu", "sigma", "min", "max"};
    case RadiusDistributionType::table:
      return {"table"};
  }
  return {};
}

std::string joined(const std::vector<std::string_view>& keys) {
  std::string out;
  for (const std::string_view key : keys) {
    if (!out.empty()) out += ", ";
    out += key;
  }
  return out;
}

void read_radius_table(const ObjectReader& reader, RadiusDistribution& radius) {
  const Json& list = reader.require("table", "required with distribution 'table'");
  const JsonPath where = reader.path_of("table");
  if (!list.is_array()) {
    where.fail("must be an array of {\"radius\": m, \"fraction\": number fraction}, got " +
               describe(list));
  }
  if (list.empty()) where.fail("must list at least one radius");
  radius.table.resize(list.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const ObjectReader row(list[k], where.element(k), {"radius", "fraction"});
    RadiusFraction& entry = radius.table[k];
    row.read_required("radius", entry.radius);
    row.read_required("fraction", entry.fraction);
    if (!(entry.radius > 0.0)) row.check("radius must be > 0 (m)");
    if (!(entry.fraction > 0.0 && entry.fraction <= 1.0)) row.check("fraction must be in (0, 1]");
    for (std::size_t j = 0; j < k; ++j) {
      if (radius.table[j].radius == entry.radius) {
        row.path_of("radius").fail(fmt::format(
            "{} m is already listed in table[{}]: list each radius once", entry.radius, j));
      }
    }
    sum += entry.fraction;
  }
  if (std::abs(sum - 1.0) > kFractionSumTolerance) {
    where.fail(
        fmt::format("fractions must sum to 1 (within {}), got {}", kFractionSumTolerance, sum));
  }
}

// particles.radius: a number (monodisperse, m) or an object naming its distribution.
void read_radius(const ObjectReader& particles, RadiusDistribution& radius) {
  const Json& value = particles.require("radius", "required with bed.method 'ballistic'");
  const JsonPath where = particles.path_of("radius");
  if (value.is_number()) {
    radius = RadiusDistribution::monodisperse_of(to_double(value, where));
    if (!(radius.radius > 0.0)) particles.check("radius must be > 0 (m)");
    return;
  }
  if (!value.is_object()) {
    where.fail(
        "must be a radius in m or an object {\"distribution\": monodisperse, uniform, normal, "
        "lognormal or table, ...}, got " +
        describe(value));
  }
  const ObjectReader reader(value, where,
                            {"distribution", "radius", "min", "max", "mean", "std_dev", "median",
                             "mu", "sigma", "table"});
  std::string name;
  reader.read_required("distribution", name,
                       "one of monodisperse, uniform, normal, lognormal, table");
  radius = RadiusDistribution{};
  radius.type = parse_enum(reader, "distribution", name, radius_distribution_from_string);
  const std::vector<std::string_view> keys = radius_keys(radius.type);
  for (const char* key :
       {"radius", "min", "max", "mean", "std_dev", "median", "mu", "sigma", "table"}) {
    if (reader.find(key) != nullptr &&
        std::find(keys.begin(), keys.end(), std::string_view(key)) == keys.end()) {
      reader.path_of(key).fail(
          fmt::format("not used with distribution '{}' (it takes: {})", name, joined(keys)));
    }
  }
  const std::string hint = "required with distribution '" + name + "'";
  switch (radius.type) {
    case RadiusDistributionType::monodisperse:
      reader.read_required("radius", radius.radius, hint);
      break;
    case RadiusDistributionType::uniform:
      break;
    case RadiusDistributionType::normal:
      reader.read_required("mean", radius.mean, hint);
      reader.read_required("std_dev", radius.std_dev, hint);
      break;
    case RadiusDistributionType::lognormal: {
      const bool has_median = reader.find("median") != nullptr;
      const bool has_mu = reader.find("mu") != nullptr;
      if (has_median && has_mu) {
        reader.path_of("mu").fail("give median or mu (= ln(median / 1 m)), not both");
      }
      if (has_mu) {
        double mu = 0.0;
        reader.read("mu", mu);
        radius.median = std::exp(mu);
        if (!(std::isfinite(radius.median) && radius.median > 0.0)) {
          reader.path_of("mu").fail(fmt::format(
              "exp(mu) is the median radius in m and must be finite and > 0, got mu = {}", mu));
        }
      } else {
        reader.read_required("median", radius.median, hint + ", or give mu = ln(median / 1 m)");
      }
      reader.read_required("sigma", radius.sigma, hint);
      break;
    }
    case RadiusDistributionType::table:
      read_radius_table(reader, radius);
      break;
  }
  if (radius.type == RadiusDistributionType::uniform ||
      radius.type == RadiusDistributionType::normal ||
      radius.type == RadiusDistributionType::lognormal) {
    reader.read_required("min", radius.min, hint);
    reader.read_required("max", radius.max, hint);
  }
  reader.check(radius.validate());
}

void read_particles(const ObjectReader& top, BedMethod method, ParticlesConfig& particles) {
  const ObjectReader reader(top.require("particles"), top.path_of("particles"),
                            {"count", "radius", "materials"});
  if (method == BedMethod::ballistic) {
    reader.read_required("count", particles.count, "required with bed.method 'ballistic'");
    if (particles.count < 1) reader.check("count must be >= 1");
    read_radius(reader, particles.radius);
  } else {
    for (const char* key : {"count", "radius"}) {
      if (reader.find(key) != nullptr) {
        reader.path_of(key).fail(
            "not used with bed.method 'file' (the particles come from bed.path); remove it");
      }
    }
  }
  const Json& list = reader.require("materials");
  const JsonPath where = reader.path_of("materials");
  if (!list.is_array()) where.fail("must be an array of materials, got " + describe(list));
  if (list.empty()) where.fail("must list at least one material");
  particles.materials.resize(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    read_material(list[k], where.element(k), particles.materials[k]);
  }
  if (method == BedMethod::ballistic) {
    double sum = 0.0;
    for (const MaterialEntry& entry : particles.materials) sum += entry.fraction;
    if (std::abs(sum - 1.0) > kFractionSumTolerance) {
      where.fail(
          fmt::format("fractions must sum to 1 (within {}), got {}", kFractionSumTolerance, sum));
    }
  }
}

void read_die(const ObjectReader& top, DieConfig& die) {
  const ObjectReader reader(top.require("die"), top.path_of("die"), {"diameter"});
  reader.read_required("diameter", die.diameter);
  if (!(die.diameter > 0.0)) reader.check("diameter must be > 0 (m)");
}

// The law section is kept as written: the law named by `type` reads its own keys when
// the solver makes it (gcm/core/law_reader.hpp), since io may not depend on the solver.
// Here only its shape: an object, `type` a string, every other value a scalar.
void read_law(const ObjectReader& top, LawConfig& law) {
  law.where = top.path_of("law").source() + ": " + top.path_of("law").path();
  const Json* value = top.find("law");
  if (value == nullptr) return;
  const JsonPath where = top.path_of("law");
  if (!value->is_object()) where.fail("must be a JSON object, got " + describe(*value));
  for (const auto& item : value->items()) {
    const JsonPath path = where.key(item.key());
    const Json& entry = item.value();
    if (item.key() == "type") {
      law.type = to_string(entry, path);
    } else if (entry.is_boolean()) {
      law.settings.push_back({item.key(), entry.get<bool>()});
    } else if (entry.is_number_integer()) {
      if (entry.is_number_unsigned() &&
          entry.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX)) {
        path.fail("must be an integer below 2^63, got " + describe(entry));
      }
      law.settings.push_back({item.key(), entry.get<std::int64_t>()});
    } else if (entry.is_number()) {
      law.settings.push_back({item.key(), to_double(entry, path)});
    } else if (entry.is_string()) {
      law.settings.push_back({item.key(), entry.get<std::string>()});
    } else {
      path.fail("must be a number, a boolean or a string, got " + describe(entry));
    }
  }
}

// A law key's value as JSON.
OrderedJson law_value_to_json(const LawValue& value) {
  return std::visit([](const auto& scalar) { return OrderedJson(scalar); }, value);
}

void read_compaction(const ObjectReader& top, CompactionOptions& compaction) {
  const Json* value = top.find("compaction");
  if (value == nullptr) return;
  const ObjectReader reader(
      *value, top.path_of("compaction"),
      {"steps", "final_relative_density", "schedule", "densities", "max_bisections", "skip"});
  reader.read("steps", compaction.steps);
  reader.read("final_relative_density", compaction.final_relative_density);
  std::string schedule = to_string(compaction.schedule);
  reader.read("schedule", schedule);
  compaction.schedule = parse_enum(reader, "schedule", schedule, schedule_from_string);
  if (compaction.schedule != Schedule::list && reader.find("densities") != nullptr) {
    reader.path_of("densities").fail("only with compaction.schedule 'list'");
  }
  reader.read("densities", compaction.densities);
  reader.read("max_bisections", compaction.max_bisections);
  reader.read("skip", compaction.skip);
  reader.check(compaction.validate());
}

void read_solver(const ObjectReader& top, EquilibriumOptions& solver) {
  const Json* value = top.find("solver");
  if (value == nullptr) return;
  const ObjectReader reader(
      *value, top.path_of("solver"),
      {"strategy", "force_tolerance", "absolute_force_floor", "max_iterations", "linear_tolerance",
       "max_linear_iterations", "trust_radius", "neighbour_skin", "relaxation_iterations",
       "relaxation_target", "coupled_tangent", "preconditioner", "preconditioner_shift",
       "preconditioner_refresh", "lbfgs_memory", "lbfgs_largest_move", "threads"});
  std::string strategy = to_string(solver.strategy);
  reader.read("strategy", strategy);
  solver.strategy = parse_enum(reader, "strategy", strategy, equilibrium_strategy_from_string);
  reader.read("force_tolerance", solver.force_tolerance);
  reader.read("absolute_force_floor", solver.absolute_force_floor);
  reader.read("max_iterations", solver.max_iterations);
  reader.read("linear_tolerance", solver.linear_tolerance);
  reader.read("max_linear_iterations", solver.max_linear_iterations);
  reader.read("trust_radius", solver.trust_radius);
  reader.read("neighbour_skin", solver.neighbour_skin);
  reader.read("relaxation_iterations", solver.relaxation_iterations);
  reader.read("relaxation_target", solver.relaxation_target);
  reader.read("coupled_tangent", solver.coupled_tangent);
  std::string preconditioner = to_string(solver.preconditioner);
  reader.read("preconditioner", preconditioner);
  solver.preconditioner =
      parse_enum(reader, "preconditioner", preconditioner, preconditioner_from_string);
  reader.read("preconditioner_shift", solver.preconditioner_shift);
  reader.read("preconditioner_refresh", solver.preconditioner_refresh);
  reader.read("lbfgs_memory", solver.lbfgs_memory);
  reader.read("lbfgs_largest_move", solver.lbfgs_largest_move);
  reader.read("threads", solver.threads);
  reader.check(solver.validate());
}

void read_output(const ObjectReader& top, OutputConfig& output) {
  const Json* value = top.find("output");
  if (value == nullptr) return;
  const ObjectReader reader(*value, top.path_of("output"), {"every", "vtk"});
  reader.read("every", output.every);
  reader.read("vtk", output.vtk);
  if (output.every < 1) reader.check("every must be >= 1");
}

// A generated bed must fit its die (see config_io.hpp for the bound and its reason).
void check_ballistic_bed(const ObjectReader& top, const SimulationConfig& config) {
  const RadiusDistribution& radius = config.particles.radius;
  const bool mono = radius.type == RadiusDistributionType::monodisperse;
  const double largest = radius.largest();
  const double die_radius = 0.5 * config.die.diameter;
  // The die rule of deposition (gcm/core/die.hpp): D/2 >= 3 R_max.
  if (!die_fits_deposition(die_radius, largest)) {
    top.path_of("die")
        .key("diameter")
        .fail(fmt::format(
            "must be at least {} particle diameters for ballistic deposition ({} x the {} = {} m), "
            "got {}",
            kMinDepositionDieRadii, 2.0 * kMinDepositionDieRadii,
            mono ? fmt::format("particles.radius {} m", largest)
                 : fmt::format("largest radius {} m of particles.radius", largest),
            2.0 * min_deposition_die_radius(largest), config.die.diameter));
  }
  // N (4/3) pi <R^3> <= phi pi Rd^2 k 2 <R>, i.e. for equal spheres N <= 1.5 phi k (Rd/R)^2.
  const double mean = radius.mean_radius();
  // Floored with a relative allowance for the round-off of the moments, so that round
  // bounds (512000, not 511999) come out as such.
  const double max_count = std::floor(1.5 * kMaxPackingFraction * kMaxColumnDiameters * die_radius *
                                      die_radius * mean / radius.moment(3) * (1.0 + 1e-12));
  if (config.particles.count > max_count) {
    top.path_of("particles")
        .key("count")
        .fail(fmt::format(
            "{} spheres of {}radius {} m cannot form a bed in a die of diameter {} m (at most "
            "{:.0f} fit at packing fraction {} in a column {} diameters high)",
            config.particles.count, mono ? "" : "mean ", mean, config.die.diameter, max_count,
            kMaxPackingFraction, kMaxColumnDiameters));
  }
}

// Monodisperse as a plain number (the form of docs/design.md §3.1), anything else as an object.
OrderedJson radius_to_json(const RadiusDistribution& radius) {
  if (radius.type == RadiusDistributionType::monodisperse) return OrderedJson(radius.radius);
  OrderedJson out;
  out["distribution"] = to_string(radius.type);
  switch (radius.type) {
    case RadiusDistributionType::monodisperse:
      break;
    case RadiusDistributionType::uniform:
      break;
    case RadiusDistributionType::normal:
      out["mean"] = radius.mean;
      out["std_dev"] = radius.std_dev;
      break;
    case RadiusDistributionType::lognormal:
      out["median"] = radius.median;
      out["sigma"] = radius.sigma;
      break;
    case RadiusDistributionType::table: {
      OrderedJson rows = OrderedJson::array();
      for (const RadiusFraction& row : radius.table) {
        OrderedJson entry;
        entry["radius"] = row.radius;
        entry["fraction"] = row.fraction;
        rows.push_back(std::move(entry));
      }
      out["table"] = std::move(rows);
      break;
    }
  }
  if (radius.type != RadiusDistributionType::table) {
    out["min"] = radius.min;
    out["max"] = radius.max;
  }
  return out;
}

}  // namespace

SimulationConfig config_from_json(const Json& value, const std::filesystem::path& base_dir,
                                  const JsonPath& where) {
  const ObjectReader top(value, where,
                         {"particles", "die", "bed", "law", "compaction", "solver", "output"});
  SimulationConfig config;
  // The bed method decides what the particles section must hold, so it is read first.
  read_bed(top, base_dir, config.bed);
  read_particles(top, config.bed.method, config.particles);
  read_die(top, config.die);
  read_law(top, config.law);
  read_compaction(top, config.compaction);
  read_solver(top, config.solver);
  read_output(top, config.output);
  if (config.bed.method == BedMethod::ballistic) check_ballistic_bed(top, config);
  return config;
}

OrderedJson config_to_json_value(const SimulationConfig& config) {
  OrderedJson particles = OrderedJson::object();
  if (config.bed.method == BedMethod::ballistic) {
    particles["count"] = config.particles.count;
    particles["radius"] = radius_to_json(config.particles.radius);
  }
  OrderedJson materials = OrderedJson::array();
  for (const MaterialEntry& entry : config.particles.materials) {
    OrderedJson material;
    material["young_modulus"] = entry.material.young_modulus;
    material["poisson_ratio"] = entry.material.poisson_ratio;
    material["fraction"] = entry.fraction;
    materials.push_back(std::move(material));
  }
  particles["materials"] = std::move(materials);

  OrderedJson bed;
  bed["method"] = to_string(config.bed.method);
  if (config.bed.method == BedMethod::ballistic) {
    bed["seed"] = config.bed.seed;
  } else {
    bed["path"] = config.bed.path.string();
    if (config.bed.z_lower) bed["z_lower"] = *config.bed.z_lower;
    if (config.bed.z_upper) bed["z_upper"] = *config.bed.z_upper;
    if (config.bed.dump_step) bed["dump_step"] = *config.bed.dump_step;
  }

  OrderedJson law;
  law["type"] = config.law.type;
  for (const LawSetting& setting : config.law.settings) {
    law[setting.key] = law_value_to_json(setting.value);
  }

  const CompactionOptions& compaction = config.compaction;
  OrderedJson compaction_json;
  compaction_json["steps"] = compaction.steps;
  compaction_json["final_relative_density"] = compaction.final_relative_density;
  compaction_json["schedule"] = to_string(compaction.schedule);
  if (compaction.schedule == Schedule::list) compaction_json["densities"] = compaction.densities;
  compaction_json["max_bisections"] = compaction.max_bisections;
  if (!compaction.skip.empty()) compaction_json["skip"] = compaction.skip;

  const EquilibriumOptions& solver = config.solver;
  OrderedJson solver_json;
  solver_json["strategy"] = to_string(solver.strategy);
  solver_json["force_tolerance"] = solver.force_tolerance;
  solver_json["absolute_force_floor"] = solver.absolute_force_floor;
  solver_json["max_iterations"] = solver.max_iterations;
  solver_json["linear_tolerance"] = solver.linear_tolerance;
  solver_json["max_linear_iterations"] = solver.max_linear_iterations;
  solver_json["trust_radius"] = solver.trust_radius;
  solver_json["neighbour_skin"] = solver.neighbour_skin;
  solver_json["relaxation_iterations"] = solver.relaxation_iterations;
  solver_json["relaxation_target"] = solver.relaxation_target;
  solver_json["coupled_tangent"] = solver.coupled_tangent;
  solver_json["preconditioner"] = to_string(solver.preconditioner);
  solver_json["preconditioner_shift"] = solver.preconditioner_shift;
  solver_json["preconditioner_refresh"] = solver.preconditioner_refresh;
  solver_json["lbfgs_memory"] = solver.lbfgs_memory;
  solver_json["lbfgs_largest_move"] = solver.lbfgs_largest_move;
  solver_json["threads"] = solver.threads;

  OrderedJson output;
  output["every"] = config.output.every;
  output["vtk"] = config.output.vtk;

  OrderedJson root;
  root["particles"] = std::move(particles);
  root["die"]["diameter"] = config.die.diameter;
  root["bed"] = std::move(bed);
  root["law"] = std::move(law);
  root["compaction"] = std::move(compaction_json);
  root["solver"] = std::move(solver_json);
  root["output"] = std::move(output);
  return root;
}

}  // namespace detail

SimulationConfig read_config(const std::filesystem::path& file) {
  const std::string text = detail::read_input_file(file);
  const std::filesystem::path parent = file.parent_path();
  return parse_config(text, parent.empty() ? std::filesystem::path(".") : parent, file.string());
}

SimulationConfig parse_config(std::string_view json_text, const std::filesystem::path& base_dir,
                              std::string_view source_name) {
  const std::string source(source_name);
  const detail::Json root = detail::parse_strict(json_text, source);
  return detail::config_from_json(root, base_dir, detail::JsonPath(source));
}

std::string config_to_json(const SimulationConfig& config) {
  return detail::config_to_json_value(config).dump(2) + "\n";
}

}  // namespace gcm::io
