// run.json: writing and strict reading (layout in run_manifest.hpp).
#include "gcm/io/run_manifest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "atomic_file.hpp"
#include "config_json.hpp"
#include "gcm/core/error.hpp"
#include "json_reader.hpp"

namespace gcm::io {
namespace {

using detail::Json;
using detail::JsonPath;
using detail::ObjectReader;
using detail::OrderedJson;
using detail::UnknownKeys;

constexpr const char* kFormat = "gcm-run";
constexpr std::size_t kChecksumLength = 64;  // SHA-256 in hex

/// The units of every number in run.json and the frame files (docs/design.md §1).
OrderedJson units_json() {
  OrderedJson units;
  units["length"] = "m";
  units["force"] = "N";
  units["pressure"] = "Pa";
  units["time"] = "s";
  return units;
}

OrderedJson materials_json(const SimulationConfig& config) {
  OrderedJson materials = OrderedJson::array();
  for (std::size_t k = 0; k < config.particles.materials.size(); ++k) {
    const Material& material = config.particles.materials[k].material;
    OrderedJson entry;
    entry["index"] = k;
    entry["young_modulus"] = material.young_modulus;
    entry["poisson_ratio"] = material.poisson_ratio;
    materials.push_back(std::move(entry));
  }
  return materials;
}

OrderedJson record_json(const FrameRecord& record) {
  OrderedJson json;
  json["step"] = record.step;
  json["file"] = record.file;
  json["checksum"] = record.checksum;
  json["relative_density"] = record.relative_density;
  json["z_lower"] = record.z_lower;
  json["z_upper"] = record.z_upper;
  json["upper_punch_force"] = record.upper_punch_force;
  json["lower_punch_force"] = record.lower_punch_force;
  json["wall_force"] = record.wall_force;
  json["iterations"] = record.iterations;
  json["nonlocal_iterations"] = record.nonlocal_iterations;
  json["linear_iterations"] = record.linear_iterations;
  json["relaxation_iterations"] = record.relaxation_iterations;
  json["beyond_reach_contacts"] = record.beyond_reach_contacts;
  json["deepest_closed_gap"] = record.deepest_closed_gap;
  json["clamped_angles"] = record.clamped_angles;
  // JSON has no infinity: a residual that could not be measured is null.
  json["residual"] = std::isfinite(record.residual) ? OrderedJson(record.residual) : OrderedJson();
  json["converged"] = record.converged;
  json["seconds"] = record.seconds;
  return json;
}

FrameRecord read_record(const Json& value, const JsonPath& where) {
  const ObjectReader reader(
      value, where,
      {"step", "file", "checksum", "relative_density", "z_lower", "z_upper", "upper_punch_force",
       "lower_punch_force", "wall_force", "iterations", "nonlocal_iterations", "linear_iterations",
       "relaxation_iterations", "beyond_reach_contacts", "deepest_closed_gap", "clamped_angles",
       "residual", "converged", "seconds"},
      UnknownKeys::ignore);
  FrameRecord record;
  reader.read_required("step", record.step);
  reader.read_required("file", record.file);
  reader.read_required("checksum", record.checksum);
  reader.read_required("relative_density", record.relative_density);
  reader.read_required("z_lower", record.z_lower);
  reader.read_required("z_upper", record.z_upper);
  reader.read_required("upper_punch_force", record.upper_punch_force);
  reader.read_required("lower_punch_force", record.lower_punch_force);
  reader.read_required("wall_force", record.wall_force);
  reader.read_required("iterations", record.iterations);
  reader.read_required("nonlocal_iterations", record.nonlocal_iterations);
  // Optional: run.json files of earlier versions do not have them (and still resume).
  reader.read("linear_iterations", record.linear_iterations);
  reader.read("relaxation_iterations", record.relaxation_iterations);
  reader.read("beyond_reach_contacts", record.beyond_reach_contacts);
  reader.read("deepest_closed_gap", record.deepest_closed_gap);
  reader.read("clamped_angles", record.clamped_angles);
  if (const Json& residual = reader.require("residual"); residual.is_null()) {
    record.residual = std::numeric_limits<double>::infinity();
  } else {
    record.residual = detail::to_double(residual, reader.path_of("residual"));
  }
  reader.read_required("converged", record.converged);
  reader.read_required("seconds", record.seconds);
  if (record.step < 0) reader.check("step must be >= 0");
  if (record.file != frame_file_name(record.step)) {
    reader.path_of("file").fail(fmt::format("must be '{}' for step {}, got '{}'",
                                            frame_file_name(record.step), record.step,
                                            record.file));
  }
  if (!is_checksum(record.checksum)) {
    reader.check("checksum must be a SHA-256 in 64 lowercase hex digits");
  }
  if (record.iterations < 0) reader.check("iterations must be >= 0");
  if (record.nonlocal_iterations < 0) reader.check("nonlocal_iterations must be >= 0");
  if (record.linear_iterations < 0) reader.check("linear_iterations must be >= 0");
  if (record.relaxation_iterations < 0) reader.check("relaxation_iterations must be >= 0");
  if (record.beyond_reach_contacts < 0) reader.check("beyond_reach_contacts must be >= 0");
  if (record.clamped_angles < 0) reader.check("clamped_angles must be >= 0");
  if (!(record.deepest_closed_gap >= 0.0) || !std::isfinite(record.deepest_closed_gap)) {
    reader.check("deepest_closed_gap must be finite and >= 0");
  }
  if (record.seconds < 0.0) reader.check("seconds must be >= 0");
  return record;
}

// run.json files written before the traits were recorded knew two laws only.
LawTraits read_law_traits(const ObjectReader& top, const LawConfig& law) {
  const Json* value = top.find("law_traits");
  if (value == nullptr) {
    if (law.type == "hertz") return {.nonlocal_term = false, .hertz_normal_force = true};
    if (law.type == "nonlocal") return {.nonlocal_term = true, .hertz_normal_force = true};
    top.path_of("law_traits").fail("missing (required for law '" + law.type + "')");
  }
  const ObjectReader reader(*value, top.path_of("law_traits"),
                            {"nonlocal_term", "hertz_normal_force"}, UnknownKeys::ignore);
  LawTraits traits;
  reader.read_required("nonlocal_term", traits.nonlocal_term);
  reader.read_required("hertz_normal_force", traits.hertz_normal_force);
  return traits;
}

// Before the law registry (run.json without law_traits) every resolved Hertz config
// also listed the nonlocal fixed point's defaults, which Hertz never used and now
// refuses: dropped, so that such runs still resume and replay.
void drop_pre_registry_hertz_keys(LawConfig& law) {
  if (law.type != "hertz") return;
  constexpr std::string_view kNonlocalKeys[] = {
      "tolerance", "max_iterations",      "anderson_depth",  "relaxation",
      "near_gap",  "min_half_angle_sine", "divergence_radii"};
  std::erase_if(law.settings, [&](const LawSetting& setting) {
    return std::find(std::begin(kNonlocalKeys), std::end(kNonlocalKeys), setting.key) !=
           std::end(kNonlocalKeys);
  });
}

Provenance read_provenance(const Json& value, const JsonPath& where) {
  const ObjectReader reader(
      value, where, {"gcm_version", "git_commit", "compiler", "threads", "start_time", "seed"},
      UnknownKeys::ignore);
  Provenance provenance;
  reader.read_required("gcm_version", provenance.gcm_version);
  reader.read_required("git_commit", provenance.git_commit);
  reader.read_required("compiler", provenance.compiler);
  reader.read_required("threads", provenance.threads);
  reader.read_required("start_time", provenance.start_time);
  reader.read_required("seed", provenance.seed);
  if (provenance.threads < 0) reader.check("threads must be >= 0");
  return provenance;
}

// run.json repeats what the config implies; a disagreement means the file was edited
// or mixed up, and analysing it would silently use the wrong materials or units.
void check_units(const Json& value, const JsonPath& where) {
  const OrderedJson expected = units_json();
  const ObjectReader reader(value, where, {"length", "force", "pressure", "time"},
                            UnknownKeys::ignore);
  for (const auto& item : expected.items()) {
    const std::string unit =
        detail::to_string(reader.require(item.key()), reader.path_of(item.key()));
    if (unit != item.value().get<std::string>()) {
      reader.path_of(item.key())
          .fail(fmt::format("must be '{}' (gcm files are SI), got '{}'",
                            item.value().get<std::string>(), unit));
    }
  }
}

void check_materials(const Json& value, const JsonPath& where, const SimulationConfig& config) {
  if (!value.is_array()) where.fail("must be an array, got " + detail::describe(value));
  const auto& entries = config.particles.materials;
  if (value.size() != entries.size()) {
    where.fail(fmt::format("lists {} materials, config.particles.materials {}", value.size(),
                           entries.size()));
  }
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const JsonPath at = where.element(k);
    const ObjectReader reader(value[k], at, {"index", "young_modulus", "poisson_ratio"},
                              UnknownKeys::ignore);
    std::uint64_t index = 0;
    Material material;
    reader.read_required("index", index);
    reader.read_required("young_modulus", material.young_modulus);
    reader.read_required("poisson_ratio", material.poisson_ratio);
    if (index != k) at.key("index").fail(fmt::format("must be {}, got {}", k, index));
    if (material.young_modulus != entries[k].material.young_modulus ||
        material.poisson_ratio != entries[k].material.poisson_ratio) {
      at.fail(fmt::format("disagrees with config.particles.materials[{}]", k));
    }
  }
}

}  // namespace

std::string to_string(RunStatus status) {
  switch (status) {
    case RunStatus::running:
      return "running";
    case RunStatus::complete:
      return "complete";
    case RunStatus::failed:
      return "failed";
  }
  return "?";
}

RunStatus run_status_from_string(const std::string& name) {
  if (name == "running") return RunStatus::running;
  if (name == "complete") return RunStatus::complete;
  if (name == "failed") return RunStatus::failed;
  throw InputError("unknown status '" + name + "' (allowed: running, complete, failed)");
}

std::string frame_file_name(int step) {
  if (step < 0) throw std::invalid_argument("frame_file_name: step must be >= 0");
  return fmt::format("frames/frame-{:06d}.h5", step);
}

std::filesystem::path frame_path(const std::filesystem::path& dir, int step) {
  return dir / frame_file_name(step);
}

bool is_checksum(std::string_view text) {
  return text.size() == kChecksumLength &&
         text.find_first_not_of("0123456789abcdef") == std::string_view::npos;
}

std::filesystem::path run_file(const std::filesystem::path& dir) {
  return dir / "run.json";
}

std::string run_to_json(const RunManifest& manifest) {
  OrderedJson root;
  root["format"] = kFormat;
  root["format_version"] = kRunFormatVersion;
  root["status"] = to_string(manifest.status);
  root["message"] = manifest.message;
  OrderedJson& provenance = root["provenance"];
  provenance["gcm_version"] = manifest.provenance.gcm_version;
  provenance["git_commit"] = manifest.provenance.git_commit;
  provenance["compiler"] = manifest.provenance.compiler;
  provenance["threads"] = manifest.provenance.threads;
  provenance["start_time"] = manifest.provenance.start_time;
  provenance["seed"] = manifest.provenance.seed;
  root["units"] = units_json();
  root["materials"] = materials_json(manifest.config);
  root["config"] = detail::config_to_json_value(manifest.config);
  OrderedJson& traits = root["law_traits"];
  traits["nonlocal_term"] = manifest.law_traits.nonlocal_term;
  traits["hertz_normal_force"] = manifest.law_traits.hertz_normal_force;
  OrderedJson frames = OrderedJson::array();
  for (const FrameRecord& record : manifest.frames) frames.push_back(record_json(record));
  root["frames"] = std::move(frames);
  return root.dump(2) + "\n";
}

RunManifest parse_run(std::string_view json_text, const std::string& source) {
  const Json root = detail::parse_strict(json_text, source);
  const ObjectReader reader(root, JsonPath(source),
                            {"format", "format_version", "status", "message", "provenance", "units",
                             "materials", "config", "law_traits", "frames"},
                            UnknownKeys::ignore);
  std::string format;
  reader.read_required("format", format);
  if (format != kFormat) {
    reader.path_of("format").fail(fmt::format("expected '{}', got '{}'", kFormat, format));
  }
  int version = 0;
  reader.read_required("format_version", version);
  if (version != kRunFormatVersion) {
    reader.path_of("format_version")
        .fail(fmt::format("{} is not supported (this gcm reads version {})", version,
                          kRunFormatVersion));
  }
  RunManifest manifest;
  std::string status;
  reader.read_required("status", status);
  try {
    manifest.status = run_status_from_string(status);
  } catch (const InputError& error) {
    reader.path_of("status").fail(error.what());
  }
  reader.read_required("message", manifest.message);
  // Paths in a resolved config are absolute, so the base directory never applies.
  manifest.config = detail::config_from_json(reader.require("config"), std::filesystem::path("/"),
                                             reader.path_of("config"));
  manifest.provenance = read_provenance(reader.require("provenance"), reader.path_of("provenance"));
  if (manifest.config.bed.method == BedMethod::ballistic &&
      manifest.provenance.seed != manifest.config.bed.seed) {
    reader.path_of("provenance")
        .key("seed")
        .fail(fmt::format("{} disagrees with config.bed.seed {}", manifest.provenance.seed,
                          manifest.config.bed.seed));
  }
  manifest.law_traits = read_law_traits(reader, manifest.config.law);
  if (reader.find("law_traits") == nullptr) drop_pre_registry_hertz_keys(manifest.config.law);
  check_units(reader.require("units"), reader.path_of("units"));
  check_materials(reader.require("materials"), reader.path_of("materials"), manifest.config);

  const Json& frames = reader.require("frames");
  const JsonPath frames_path = reader.path_of("frames");
  if (!frames.is_array()) frames_path.fail("must be an array, got " + detail::describe(frames));
  for (std::size_t k = 0; k < frames.size(); ++k) {
    FrameRecord record = read_record(frames[k], frames_path.element(k));
    if (!manifest.frames.empty() && record.step <= manifest.frames.back().step) {
      frames_path.element(k).key("step").fail(fmt::format(
          "steps must increase, got {} after {}", record.step, manifest.frames.back().step));
    }
    manifest.frames.push_back(std::move(record));
  }
  return manifest;
}

RunManifest read_run(const std::filesystem::path& dir) {
  const std::filesystem::path file = run_file(dir);
  std::error_code error;
  if (!std::filesystem::exists(file, error)) {
    throw InputError(dir.string() + ": not a run directory (no run.json)");
  }
  return parse_run(detail::read_input_file(file), file.string());
}

}  // namespace gcm::io
