#include "gcm/io/config_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "gcm/core/error.hpp"
#include "scratch_dir.hpp"

namespace gcm::io {
namespace {

constexpr const char* kParticles =
    R"({"count": 100, "radius": 1.25e-4,
        "materials": [{"young_modulus": 7e9, "poisson_ratio": 0.35}]})";
constexpr const char* kDie = R"({"diameter": 0.01})";
constexpr const char* kFileParticles =
    R"({"materials": [{"young_modulus": 7e9, "poisson_ratio": 0.35}]})";

/// A config with the given sections; `rest` is appended to the top-level object.
std::string config(const std::string& particles = kParticles, const std::string& die = kDie,
                   const std::string& rest = "") {
  return R"({"particles": )" + particles + R"(, "die": )" + die +
         (rest.empty() ? "" : ", " + rest) + "}";
}

std::string particles_with_material(const std::string& material) {
  return R"({"count": 100, "radius": 1.25e-4, "materials": [)" + material + "]}";
}

/// Ballistic particles with the given particles.radius (JSON text).
std::string radius_particles(const std::string& radius) {
  return R"({"count": 100, "radius": )" + radius +
         R"(, "materials": [{"young_modulus": 7e9, "poisson_ratio": 0.35}]})";
}

/// The message of the InputError that parse_config throws, or "" when it does not.
std::string error_of(const std::string& text) {
  try {
    parse_config(text, "/base", "config.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// ---- the malformed-config table -------------------------------------------------------

struct MalformedConfig {
  const char* name;
  std::string json;
  const char* message;  // expected substring of the InputError message
};

// Names the case in ctest's listing instead of dumping its bytes.
void PrintTo(const MalformedConfig& config, std::ostream* out) {
  *out << config.name;
}

class ConfigMalformed : public ::testing::TestWithParam<MalformedConfig> {};

TEST_P(ConfigMalformed, IsAnInputErrorNamingTheKey) {
  const MalformedConfig& config = GetParam();
  const std::string message = error_of(config.json);
  ASSERT_FALSE(message.empty()) << "accepted: " << config.json;
  EXPECT_TRUE(message.starts_with("config.json: ")) << message;
  EXPECT_NE(message.find(config.message), std::string::npos)
      << "message: " << message << "\nexpected to contain: " << config.message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
}

const MalformedConfig kMalformed[] = {
    // unknown keys, with suggestions
    {"unknown_top_level_key", config(kParticles, kDie, R"("partcles": {})"),
     "config.json: partcles: unknown key (allowed: particles, die, bed, law, compaction, solver, "
     "output); did you mean 'particles'?"},
    {"unknown_nested_key",
     config(R"({"count": 100, "radius": 1.25e-4, "colour": "red", "materials": []})"),
     "particles.colour: unknown key (allowed: count, radius, materials)"},
    {"misspelt_key", config(kParticles, R"({"diametre": 0.01})"),
     "die.diametre: unknown key (allowed: diameter); did you mean 'diameter'?"},
    {"unknown_material_key",
     config(particles_with_material(R"({"young_modulus": 7e9, "poisson_ratio": 0.35, "E": 1})")),
     "particles.materials[0].E: unknown key"},
    // wrong types
    {"count_as_string", config(R"({"count": "100", "radius": 1.25e-4, "materials": []})"),
     "particles.count: must be an integer, got \"100\""},
    {"count_fractional", config(R"({"count": 100.5, "radius": 1.25e-4, "materials": []})"),
     "particles.count: must be an integer, got 100.5"},
    {"count_float_literal", config(R"({"count": 1e12, "radius": 1.25e-4, "materials": []})"),
     "particles.count: must be an integer, got 1000000000000.0"},
    {"count_beyond_int", config(R"({"count": 1000000000000, "radius": 1.25e-4, "materials": []})"),
     "particles.count: must be an integer in [-2147483648, 2147483647], got 1000000000000"},
    {"young_modulus_as_string",
     config(particles_with_material(R"({"young_modulus": "7e9", "poisson_ratio": 0.35})")),
     "particles.materials[0].young_modulus: must be a number, got \"7e9\""},
    {"young_modulus_boolean",
     config(particles_with_material(R"({"young_modulus": true, "poisson_ratio": 0.35})")),
     "particles.materials[0].young_modulus: must be a number, got true"},
    {"young_modulus_null",
     config(particles_with_material(R"({"young_modulus": null, "poisson_ratio": 0.35})")),
     "particles.materials[0].young_modulus: must be a number, got null"},
    {"young_modulus_overflows_to_infinity",
     config(particles_with_material(R"({"young_modulus": 1e999, "poisson_ratio": 0.35})")),
     "particles.materials[0].young_modulus: number overflow parsing '1e999'"},
    // the law's own keys are read by the law (tests/solver/law_config_test.cpp): here their shape
    {"law_key_null", config(kParticles, kDie, R"("law": {"tolerance": null})"),
     "law.tolerance: must be a number, a boolean or a string, got null"},
    {"law_key_an_array", config(kParticles, kDie, R"("law": {"type": "nonlocal", "x": [1]})"),
     "law.x: must be a number, a boolean or a string, got [1]"},
    {"law_type_a_number", config(kParticles, kDie, R"("law": {"type": 3})"),
     "law.type: must be a string, got 3"},
    {"law_not_an_object", config(kParticles, kDie, R"("law": "hertz")"),
     "law: must be a JSON object, got \"hertz\""},
    {"vtk_as_number", config(kParticles, kDie, R"("output": {"vtk": 1})"),
     "output.vtk: must be true or false, got 1"},
    {"force_tolerance_as_string",
     config(kParticles, kDie, R"("solver": {"force_tolerance": "1e-9"})"),
     "solver.force_tolerance: must be a number, got \"1e-9\""},
    {"section_not_an_object", config(kParticles, "0.01"), "die: must be a JSON object, got 0.01"},
    {"material_not_an_object",
     config(R"({"count": 100, "radius": 1.25e-4, "materials": [{"young_modulus": 7e9,
                "poisson_ratio": 0.35}, 3]})"),
     "particles.materials[1]: must be a JSON object, got 3"},
    {"materials_not_an_array",
     config(R"({"count": 100, "radius": 1.25e-4, "materials": {"young_modulus": 7e9}})"),
     "particles.materials: must be an array of materials"},
    // ranges
    {"poisson_ratio_half",
     config(particles_with_material(R"({"young_modulus": 7e9, "poisson_ratio": 0.5})")),
     "particles.materials[0].poisson_ratio: must be in (-1, 0.5), got 0.5"},
    {"poisson_ratio_minus_one",
     config(particles_with_material(R"({"young_modulus": 7e9, "poisson_ratio": -1})")),
     "particles.materials[0].poisson_ratio: must be in (-1, 0.5), got -1"},
    {"poisson_ratio_0_7",
     config(particles_with_material(R"({"young_modulus": 7e9, "poisson_ratio": 0.7})")),
     "particles.materials[0].poisson_ratio: must be in (-1, 0.5), got 0.7"},
    {"young_modulus_zero",
     config(particles_with_material(R"({"young_modulus": 0, "poisson_ratio": 0.35})")),
     "particles.materials[0].young_modulus: must be a finite number > 0 (Pa), got 0"},
    {"young_modulus_negative",
     config(particles_with_material(R"({"young_modulus": -7e9, "poisson_ratio": 0.35})")),
     "particles.materials[0].young_modulus: must be a finite number > 0 (Pa), got -7000000000.0"},
    {"fraction_zero",
     config(particles_with_material(
         R"({"young_modulus": 7e9, "poisson_ratio": 0.35, "fraction": 0})")),
     "particles.materials[0].fraction: must be in (0, 1], got 0"},
    {"fractions_not_summing_to_one",
     config(particles_with_material(
         R"({"young_modulus": 7e9, "poisson_ratio": 0.35, "fraction": 0.5},
            {"young_modulus": 7e9, "poisson_ratio": 0.45, "fraction": 0.4})")),
     "particles.materials: fractions must sum to 1 (within 1e-09), got 0.9"},
    {"count_zero", config(R"({"count": 0, "radius": 1.25e-4, "materials": []})"),
     "particles.count: must be >= 1, got 0"},
    {"radius_zero", config(R"({"count": 100, "radius": 0, "materials": [{"young_modulus": 7e9,
                "poisson_ratio": 0.35}]})"),
     "particles.radius: must be > 0 (m), got 0"},
    {"too_many_particles_for_the_die",
     config(R"({"count": 2000000, "radius": 1.25e-4, "materials": [{"young_modulus": 7e9,
                "poisson_ratio": 0.35}]})"),
     "particles.count: 2000000 spheres of radius 0.000125 m cannot form a bed in a die of "
     "diameter 0.01 m (at most 1536000 fit"},
    {"die_smaller_than_a_particle", config(kParticles, R"({"diameter": 0.0002})"),
     "die.diameter: must be at least 3 particle diameters for ballistic deposition (6 x the "
     "particles.radius 0.000125 m = 0.00075 m), got 0.0002"},
    {"die_narrower_than_deposition_needs", config(kParticles, R"({"diameter": 0.0007})"),
     "die.diameter: must be at least 3 particle diameters"},
    {"die_zero", config(kParticles, R"({"diameter": 0})"), "die.diameter: must be > 0 (m), got 0"},
    {"steps_zero", config(kParticles, kDie, R"("compaction": {"steps": 0})"),
     "compaction.steps: must be >= 1, got 0"},
    {"final_density_2_5",
     config(kParticles, kDie, R"("compaction": {"final_relative_density": 2.5})"),
     "compaction.final_relative_density: must be in (0, 2], got 2.5"},
    {"densities_decreasing",
     config(kParticles, kDie, R"("compaction": {"schedule": "list", "densities": [0.6, 0.59]})"),
     "compaction.densities: must increase, got [0.6,0.59]"},
    {"threads_negative", config(kParticles, kDie, R"("solver": {"threads": -1})"),
     "solver.threads: must be in [0, 1024], got -1"},
    {"every_zero", config(kParticles, kDie, R"("output": {"every": 0})"),
     "output.every: must be >= 1, got 0"},
    {"seed_negative", config(kParticles, kDie, R"("bed": {"method": "ballistic", "seed": -1})"),
     "bed.seed: must be a non-negative integer, got -1"},
    // enumerations
    {"schedule_unknown", config(kParticles, kDie, R"("compaction": {"schedule": "uniform"})"),
     "compaction.schedule: unknown schedule 'uniform' (allowed: displacement, density, list)"},
    {"bed_method_unknown", config(kParticles, kDie, R"("bed": {"method": "random"})"),
     "bed.method: unknown bed method 'random' (allowed: ballistic, file)"},
    {"strategy_unknown", config(kParticles, kDie, R"("solver": {"strategy": "newton"})"),
     "solver.strategy: unknown strategy 'newton' (allowed: fire_newton, preconditioned_lbfgs)"},
    {"preconditioner_unknown", config(kParticles, kDie, R"("solver": {"preconditioner": "amg"})"),
     "solver.preconditioner: unknown preconditioner 'amg' (allowed: cholesky, "
     "incomplete_cholesky, block_jacobi)"},
    {"lbfgs_memory_zero", config(kParticles, kDie, R"("solver": {"lbfgs_memory": 0})"),
     "solver.lbfgs_memory: must be in [1, 100], got 0"},
    // missing keys and combinations
    {"missing_particles_section", R"({"die": {"diameter": 0.01}})",
     "config.json: particles: missing"},
    {"missing_die_section", R"({"particles": )" + std::string(kParticles) + "}", "die: missing"},
    {"missing_count",
     config(R"({"radius": 1.25e-4, "materials": [{"young_modulus": 7e9, "poisson_ratio": 0.35}]})"),
     "particles.count: missing (required with bed.method 'ballistic')"},
    {"missing_poisson_ratio", config(particles_with_material(R"({"young_modulus": 7e9})")),
     "particles.materials[0].poisson_ratio: missing"},
    {"no_materials", config(R"({"count": 100, "radius": 1.25e-4, "materials": []})"),
     "particles.materials: must list at least one material"},
    {"file_bed_without_path", config(kFileParticles, kDie, R"("bed": {"method": "file"})"),
     "bed.path: missing (required with bed.method 'file')"},
    {"file_bed_with_count",
     config(kParticles, kDie, R"("bed": {"method": "file", "path": "b.csv"})"),
     "particles.count: not used with bed.method 'file'"},
    {"path_with_ballistic_bed", config(kParticles, kDie, R"("bed": {"path": "b.csv"})"),
     "bed.path: only with bed.method 'file'"},
    {"seed_with_file_bed",
     config(kFileParticles, kDie, R"("bed": {"method": "file", "path": "b.csv", "seed": 3})"),
     "bed.seed: only with bed.method 'ballistic'"},
    {"punches_in_the_wrong_order",
     config(kFileParticles, kDie,
            R"("bed": {"method": "file", "path": "b.csv", "z_lower": 0.01, "z_upper": 0.005})"),
     "bed.z_upper: must be > bed.z_lower = 0.01 m, got 0.005"},
    {"dump_step_negative",
     config(kFileParticles, kDie,
            R"("bed": {"method": "file", "path": "b.dump", "dump_step": -1})"),
     "bed.dump_step: must be a non-negative integer, got -1"},
    {"dump_step_fractional",
     config(kFileParticles, kDie,
            R"("bed": {"method": "file", "path": "b.dump", "dump_step": 1.5})"),
     "bed.dump_step: must be a non-negative integer, got 1.5"},
    {"dump_step_with_ballistic_bed", config(kParticles, kDie, R"("bed": {"dump_step": 1000})"),
     "bed.dump_step: only with bed.method 'file'"},
    {"densities_without_list_schedule",
     config(kParticles, kDie, R"("compaction": {"densities": [0.6, 0.7]})"),
     "compaction.densities: only with compaction.schedule 'list'"},
    // radius distributions (particles.radius)
    {"radius_as_string", config(radius_particles(R"("1.25e-4")")),
     "particles.radius: must be a radius in m or an object {\"distribution\": monodisperse, "
     "uniform, normal, lognormal or table, ...}, got \"1.25e-4\""},
    {"radius_as_boolean", config(radius_particles("true")),
     "particles.radius: must be a radius in m or an object"},
    {"radius_negative", config(radius_particles("-1e-4")),
     "particles.radius: must be > 0 (m), got -0.0001"},
    {"distribution_missing", config(radius_particles(R"({"min": 1e-4, "max": 2e-4})")),
     "particles.radius.distribution: missing (one of monodisperse, uniform, normal, lognormal, "
     "table)"},
    {"distribution_unknown", config(radius_particles(R"({"distribution": "gaussian"})")),
     "particles.radius.distribution: unknown radius distribution 'gaussian' (allowed: "
     "monodisperse, uniform, normal, lognormal, table)"},
    {"distribution_not_a_string", config(radius_particles(R"({"distribution": 3})")),
     "particles.radius.distribution: must be a string, got 3"},
    {"distribution_key_misspelt",
     config(radius_particles(
         R"({"distribution": "normal", "mean": 1e-4, "std": 1e-5, "min": 5e-5, "max": 2e-4})")),
     "particles.radius.std: unknown key"},
    {"distribution_key_of_another_law",
     config(radius_particles(R"({"distribution": "uniform", "min": 1e-4, "max": 2e-4,
                                 "sigma": 0.2})")),
     "particles.radius.sigma: not used with distribution 'uniform' (it takes: min, max)"},
    {"monodisperse_object_with_min",
     config(radius_particles(R"({"distribution": "monodisperse", "radius": 1e-4, "min": 1e-4})")),
     "particles.radius.min: not used with distribution 'monodisperse' (it takes: radius)"},
    {"monodisperse_object_without_radius",
     config(radius_particles(R"({"distribution": "monodisperse"})")),
     "particles.radius.radius: missing (required with distribution 'monodisperse')"},
    {"uniform_without_max", config(radius_particles(R"({"distribution": "uniform", "min": 1e-4})")),
     "particles.radius.max: missing (required with distribution 'uniform')"},
    {"uniform_min_zero",
     config(radius_particles(R"({"distribution": "uniform", "min": 0, "max": 2e-4})")),
     "particles.radius.min: must be a finite number > 0 (m), got 0"},
    {"uniform_max_not_above_min",
     config(radius_particles(R"({"distribution": "uniform", "min": 2e-4, "max": 1e-4})")),
     "particles.radius.max: must be > min = 0.0002 m, got 0.0001"},
    {"uniform_max_overflows",
     config(radius_particles(R"({"distribution": "uniform", "min": 1e-4, "max": 1e999})")),
     "particles.radius.max: number overflow"},
    {"normal_without_std_dev",
     config(
         radius_particles(R"({"distribution": "normal", "mean": 1e-4, "min": 5e-5, "max": 2e-4})")),
     "particles.radius.std_dev: missing (required with distribution 'normal')"},
    {"normal_std_dev_negative",
     config(radius_particles(
         R"({"distribution": "normal", "mean": 1e-4, "std_dev": -1e-5, "min": 5e-5, "max": 2e-4})")),
     "particles.radius.std_dev: must be a finite number > 0 (m), got -1e-05"},
    {"normal_mean_in_mm",
     config(radius_particles(
         R"({"distribution": "normal", "mean": 0.125, "std_dev": 0.01, "min": 5e-5, "max": 2e-4})")),
     "of the normal law's probability (at least 1e-06 is required): check the units of mean "
     "and std_dev"},
    {"lognormal_sigma_zero",
     config(radius_particles(
         R"({"distribution": "lognormal", "median": 1e-4, "sigma": 0, "min": 5e-5, "max": 2e-4})")),
     "particles.radius.sigma: must be a finite number > 0 (standard deviation of ln R), got 0"},
    {"lognormal_without_median",
     config(radius_particles(
         R"({"distribution": "lognormal", "sigma": 0.2, "min": 5e-5, "max": 2e-4})")),
     "particles.radius.median: missing (required with distribution 'lognormal', or give mu = "
     "ln(median / 1 m))"},
    {"lognormal_median_and_mu",
     config(radius_particles(R"({"distribution": "lognormal", "median": 1e-4, "mu": -9.2,
                                 "sigma": 0.2, "min": 5e-5, "max": 2e-4})")),
     "particles.radius.mu: give median or mu (= ln(median / 1 m)), not both"},
    {"lognormal_mu_overflows",
     config(radius_particles(R"({"distribution": "lognormal", "mu": 1000, "sigma": 0.2,
                                 "min": 5e-5, "max": 2e-4})")),
     "particles.radius.mu: exp(mu) is the median radius in m and must be finite and > 0, got mu "
     "= 1000"},
    {"lognormal_median_far_outside_bounds",
     config(radius_particles(R"({"distribution": "lognormal", "median": 1e-4, "sigma": 0.01,
                                 "min": 2e-4, "max": 3e-4})")),
     "particles.radius: [min, max] = [0.0002, 0.0003] m holds only"},
    {"table_missing", config(radius_particles(R"({"distribution": "table"})")),
     "particles.radius.table: missing (required with distribution 'table')"},
    {"table_not_an_array",
     config(radius_particles(R"({"distribution": "table", "table": {"radius": 1e-4}})")),
     "particles.radius.table: must be an array of {\"radius\": m, \"fraction\": number "
     "fraction}"},
    {"table_empty", config(radius_particles(R"({"distribution": "table", "table": []})")),
     "particles.radius.table: must list at least one radius"},
    {"table_row_without_fraction",
     config(radius_particles(R"({"distribution": "table", "table": [{"radius": 1e-4}]})")),
     "particles.radius.table[0].fraction: missing"},
    {"table_row_unknown_key",
     config(radius_particles(
         R"({"distribution": "table", "table": [{"radius": 1e-4, "fraction": 1, "r": 2}]})")),
     "particles.radius.table[0].r: unknown key (allowed: radius, fraction)"},
    {"table_radius_negative", config(radius_particles(R"({"distribution": "table", "table": [
         {"radius": 1e-4, "fraction": 0.5}, {"radius": -1e-4, "fraction": 0.5}]})")),
     "particles.radius.table[1].radius: must be > 0 (m), got -0.0001"},
    {"table_fraction_above_one",
     config(radius_particles(
         R"({"distribution": "table", "table": [{"radius": 1e-4, "fraction": 1.5}]})")),
     "particles.radius.table[0].fraction: must be in (0, 1], got 1.5"},
    {"table_radius_twice", config(radius_particles(R"({"distribution": "table", "table": [
         {"radius": 1e-4, "fraction": 0.5}, {"radius": 1e-4, "fraction": 0.5}]})")),
     "particles.radius.table[1].radius: 0.0001 m is already listed in table[0]"},
    {"table_fractions_not_summing_to_one",
     config(radius_particles(R"({"distribution": "table", "table": [
         {"radius": 1e-4, "fraction": 0.5}, {"radius": 2e-4, "fraction": 0.4}]})")),
     "particles.radius.table: fractions must sum to 1 (within 1e-09), got 0.9"},
    {"die_narrower_than_the_largest_radius_needs",
     config(radius_particles(R"({"distribution": "lognormal", "median": 1e-4, "sigma": 0.2,
                                 "min": 5e-5, "max": 2.5e-4})"),
            R"({"diameter": 0.001})"),
     "die.diameter: must be at least 3 particle diameters for ballistic deposition (6 x the "
     "largest radius 0.00025 m of particles.radius = 0.0015 m), got 0.001"},
    {"too_many_polydisperse_particles",
     config(R"({"count": 2000000, "radius": {"distribution": "table", "table": [
                {"radius": 1.25e-4, "fraction": 0.5}, {"radius": 2.5e-4, "fraction": 0.5}]},
                "materials": [{"young_modulus": 7e9, "poisson_ratio": 0.35}]})"),
     "particles.count: 2000000 spheres of mean radius 0.0001875 m cannot form a bed in a die of "
     "diameter 0.01 m (at most 512000 fit"},
    {"distribution_with_file_bed",
     config(R"({"radius": {"distribution": "uniform", "min": 1e-4, "max": 2e-4},
                "materials": [{"young_modulus": 7e9, "poisson_ratio": 0.35}]})",
            kDie, R"("bed": {"method": "file", "path": "b.csv"})"),
     "particles.radius: not used with bed.method 'file'"},
    // JSON syntax
    {"duplicate_key", config(kParticles, kDie, R"("die": {"diameter": 0.02})"),
     "config.json: die: duplicate key"},
    {"duplicate_nested_key",
     config(particles_with_material(
         R"({"young_modulus": 7e9, "poisson_ratio": 0.35, "poisson_ratio": 0.45})")),
     "particles.materials[0].poisson_ratio: duplicate key"},
    {"syntax_error", "{\n  \"particles\": ,\n}",
     "config.json: invalid JSON: parse error at line 2"},
    {"comments_are_not_json", "// comment\n" + config(), "config.json: invalid JSON"},
    {"empty_text", "", "config.json: invalid JSON"},
    {"top_level_array", "[1, 2]", "config.json: top level: must be a JSON object, got [1,2]"},
};

INSTANTIATE_TEST_SUITE_P(ConfigTable, ConfigMalformed, ::testing::ValuesIn(kMalformed),
                         [](const auto& test) { return std::string(test.param.name); });

// ---- valid configs -------------------------------------------------------------------

TEST(ConfigRead, DesignExampleGivesItsValues) {
  // The example of docs/design.md §3.1, verbatim.
  const SimulationConfig c = parse_config(R"({
      "particles":  {"count": 40000, "radius": 1.25e-4,
                     "materials": [{"young_modulus": 7.0e9, "poisson_ratio": 0.35}]},
      "die":        {"diameter": 0.01},
      "bed":        {"method": "ballistic", "seed": 1},
      "law":        {"type": "nonlocal"},
      "compaction": {"steps": 125, "final_relative_density": 1.0},
      "solver":     {"force_tolerance": 1e-9},
      "output":     {"every": 1, "vtk": false}
    })",
                                          "/base", "design.json");
  EXPECT_EQ(c.particles.count, 40000);
  EXPECT_EQ(c.particles.radius.type, RadiusDistributionType::monodisperse);
  EXPECT_EQ(c.particles.radius.radius, 1.25e-4);
  ASSERT_EQ(c.particles.materials.size(), 1u);
  EXPECT_EQ(c.particles.materials[0].material.young_modulus, 7.0e9);
  EXPECT_EQ(c.particles.materials[0].material.poisson_ratio, 0.35);
  EXPECT_EQ(c.particles.materials[0].fraction, 1.0);
  EXPECT_EQ(c.die.diameter, 0.01);
  EXPECT_EQ(c.bed.method, BedMethod::ballistic);
  EXPECT_EQ(c.bed.seed, 1u);
  EXPECT_EQ(c.law.type, "nonlocal");
  EXPECT_TRUE(c.law.settings.empty());
  EXPECT_EQ(c.law.where, "design.json: law");
  EXPECT_EQ(c.compaction.steps, 125);
  EXPECT_EQ(c.compaction.final_relative_density, 1.0);
  EXPECT_EQ(c.solver.force_tolerance, 1e-9);
  EXPECT_EQ(c.output.every, 1);
  EXPECT_FALSE(c.output.vtk);
}

TEST(ConfigRead, AbsentSectionsTakeTheDocumentedDefaults) {
  const SimulationConfig c = parse_config(config(), "/base", "config.json");
  EXPECT_EQ(c.law.type, "hertz");
  EXPECT_TRUE(c.law.settings.empty());
  EXPECT_EQ(c.compaction.steps, CompactionOptions{}.steps);
  EXPECT_EQ(c.compaction.schedule, Schedule::displacement);
  EXPECT_EQ(c.solver.max_iterations, EquilibriumOptions{}.max_iterations);
  EXPECT_EQ(c.bed.seed, BedConfig{}.seed);
  EXPECT_EQ(c.output.every, 1);
}

TEST(ConfigRead, LawKeysAreKeptAsWrittenForTheLawToRead) {
  const SimulationConfig c = parse_config(
      config(kParticles, kDie,
             R"("law": {"type": "spring", "stiffness": 2.0, "steps": 3, "on": true, "s": "x"})"),
      "/base", "config.json");
  EXPECT_EQ(c.law.type, "spring");
  const std::vector<LawSetting> expected{
      {"on", true}, {"s", std::string("x")}, {"steps", std::int64_t{3}}, {"stiffness", 2.0}};
  EXPECT_EQ(c.law.settings, expected);  // sorted by key
  EXPECT_EQ(c.law.where, "config.json: law");
}

TEST(ConfigRead, IntegerLiteralIsFineForAFloatField) {
  const SimulationConfig c =
      parse_config(config(kParticles, R"({"diameter": 1})"), "/base", "config.json");
  EXPECT_EQ(c.die.diameter, 1.0);
}

TEST(ConfigRead, LargestSeedIsKeptExactly) {
  const SimulationConfig c = parse_config(
      config(kParticles, kDie, R"("bed": {"seed": 18446744073709551615})"), "/base", "c.json");
  EXPECT_EQ(c.bed.seed, 18446744073709551615u);
}

TEST(ConfigRead, BedPathIsResolvedAgainstTheBaseDirectory) {
  const auto with_path = [](const std::string& path) {
    return parse_config(config(kFileParticles, kDie,
                               R"("bed": {"method": "file", "path": ")" + path + R"("})"),
                        "/data/study", "config.json")
        .bed.path;
  };
  EXPECT_EQ(with_path("beds/bed.csv"), std::filesystem::path("/data/study/beds/bed.csv"));
  EXPECT_EQ(with_path("../bed.dump"), std::filesystem::path("/data/bed.dump"));
  EXPECT_EQ(with_path("/elsewhere/bed.csv"), std::filesystem::path("/elsewhere/bed.csv"));
}

TEST(ConfigRead, FileBedNeedsOnlyTheMaterials) {
  const SimulationConfig c = parse_config(
      config(kFileParticles, kDie,
             R"("bed": {"method": "file", "path": "b.csv", "z_lower": 0, "z_upper": 0.005})"),
      "/base", "config.json");
  EXPECT_EQ(c.bed.method, BedMethod::file);
  EXPECT_EQ(c.particles.count, 0);
  ASSERT_TRUE(c.bed.z_lower.has_value());
  ASSERT_TRUE(c.bed.z_upper.has_value());
  EXPECT_EQ(*c.bed.z_lower, 0.0);
  EXPECT_EQ(*c.bed.z_upper, 0.005);
}

TEST(ConfigRead, ReadConfigNamesTheFileAndResolvesAgainstIt) {
  const testing::ScratchDir dir;
  const auto good = dir.write(
      "good.json", config(kFileParticles, kDie, R"("bed": {"method": "file", "path": "b.csv"})"));
  EXPECT_EQ(read_config(good).bed.path, std::filesystem::absolute(dir / "b.csv"));

  const auto bad = dir.write("bad.json", config(kParticles, R"({"diameter": -1})"));
  try {
    read_config(bad);
    FAIL() << "accepted a negative die diameter";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), bad.string() + ": die.diameter: must be > 0 (m), got -1");
  }
}

TEST(ConfigRead, MissingFileIsAnInputErrorNamingIt) {
  const testing::ScratchDir dir;
  try {
    read_config(dir / "absent.json");
    FAIL() << "no error for a missing file";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("absent.json"), std::string::npos) << error.what();
  }
}

// ---- round trip ----------------------------------------------------------------------

void expect_same_config(const SimulationConfig& a, const SimulationConfig& b) {
  EXPECT_EQ(a.particles.count, b.particles.count);
  const RadiusDistribution& ra = a.particles.radius;
  const RadiusDistribution& rb = b.particles.radius;
  EXPECT_EQ(ra.type, rb.type);
  EXPECT_EQ(ra.radius, rb.radius);
  EXPECT_EQ(ra.min, rb.min);
  EXPECT_EQ(ra.max, rb.max);
  EXPECT_EQ(ra.mean, rb.mean);
  EXPECT_EQ(ra.std_dev, rb.std_dev);
  EXPECT_EQ(ra.median, rb.median);
  EXPECT_EQ(ra.sigma, rb.sigma);
  ASSERT_EQ(ra.table.size(), rb.table.size());
  for (std::size_t k = 0; k < ra.table.size(); ++k) {
    EXPECT_EQ(ra.table[k].radius, rb.table[k].radius);
    EXPECT_EQ(ra.table[k].fraction, rb.table[k].fraction);
  }
  ASSERT_EQ(a.particles.materials.size(), b.particles.materials.size());
  for (std::size_t k = 0; k < a.particles.materials.size(); ++k) {
    EXPECT_EQ(a.particles.materials[k].material.young_modulus,
              b.particles.materials[k].material.young_modulus);
    EXPECT_EQ(a.particles.materials[k].material.poisson_ratio,
              b.particles.materials[k].material.poisson_ratio);
    EXPECT_EQ(a.particles.materials[k].fraction, b.particles.materials[k].fraction);
  }
  EXPECT_EQ(a.die.diameter, b.die.diameter);
  EXPECT_EQ(a.bed.method, b.bed.method);
  EXPECT_EQ(a.bed.seed, b.bed.seed);
  EXPECT_EQ(a.bed.path, b.bed.path);
  EXPECT_EQ(a.bed.z_lower, b.bed.z_lower);
  EXPECT_EQ(a.bed.z_upper, b.bed.z_upper);
  EXPECT_EQ(a.bed.dump_step, b.bed.dump_step);
  EXPECT_EQ(a.law.type, b.law.type);
  EXPECT_EQ(a.law.settings, b.law.settings);
  EXPECT_EQ(a.compaction.steps, b.compaction.steps);
  EXPECT_EQ(a.compaction.final_relative_density, b.compaction.final_relative_density);
  EXPECT_EQ(a.compaction.schedule, b.compaction.schedule);
  EXPECT_EQ(a.compaction.densities, b.compaction.densities);
  EXPECT_EQ(a.compaction.max_bisections, b.compaction.max_bisections);
  EXPECT_EQ(a.compaction.skip, b.compaction.skip);
  const EquilibriumOptions& sa = a.solver;
  const EquilibriumOptions& sb = b.solver;
  EXPECT_EQ(sa.force_tolerance, sb.force_tolerance);
  EXPECT_EQ(sa.absolute_force_floor, sb.absolute_force_floor);
  EXPECT_EQ(sa.max_iterations, sb.max_iterations);
  EXPECT_EQ(sa.linear_tolerance, sb.linear_tolerance);
  EXPECT_EQ(sa.max_linear_iterations, sb.max_linear_iterations);
  EXPECT_EQ(sa.trust_radius, sb.trust_radius);
  EXPECT_EQ(sa.neighbour_skin, sb.neighbour_skin);
  EXPECT_EQ(sa.relaxation_iterations, sb.relaxation_iterations);
  EXPECT_EQ(sa.relaxation_target, sb.relaxation_target);
  EXPECT_EQ(sa.coupled_tangent, sb.coupled_tangent);
  EXPECT_EQ(sa.strategy, sb.strategy);
  EXPECT_EQ(sa.preconditioner, sb.preconditioner);
  EXPECT_EQ(sa.preconditioner_shift, sb.preconditioner_shift);
  EXPECT_EQ(sa.preconditioner_refresh, sb.preconditioner_refresh);
  EXPECT_EQ(sa.lbfgs_memory, sb.lbfgs_memory);
  EXPECT_EQ(sa.lbfgs_largest_move, sb.lbfgs_largest_move);
  EXPECT_EQ(sa.threads, sb.threads);
  EXPECT_EQ(a.output.every, b.output.every);
  EXPECT_EQ(a.output.vtk, b.output.vtk);
}

// Every field away from its default, with values whose decimal forms are not short
// (0.1 + 0.2, 1/3) so that a lossy number format would show.
const char* const kEveryField = R"({
  "particles": {"count": 1234, "radius": 1.2345678901234567e-4,
                "materials": [{"young_modulus": 7.1e9, "poisson_ratio": 0.30000000000000004,
                               "fraction": 0.3333333333333333},
                              {"young_modulus": 2.5e9, "poisson_ratio": -0.25,
                               "fraction": 0.6666666666666667}]},
  "die": {"diameter": 0.012345},
  "bed": {"method": "ballistic", "seed": 987654321},
  "law": {"type": "nonlocal", "tolerance": 3e-13, "max_iterations": 321, "anderson_depth": 3,
          "relaxation": 0.7, "near_gap": 0.15, "min_half_angle_sine": 0.04,
          "divergence_radii": 0.9},
  "compaction": {"steps": 40, "final_relative_density": 0.95, "schedule": "list",
                 "densities": [0.6, 0.7, 0.8, 0.95], "max_bisections": 3,
                 "skip": [0.6300000000000001, 0.7333333333333333]},
  "solver": {"force_tolerance": 2e-9, "absolute_force_floor": 1e-13, "max_iterations": 77,
             "linear_tolerance": 0.05, "max_linear_iterations": 999, "trust_radius": 0.1,
             "neighbour_skin": 0.4, "relaxation_iterations": 1000, "relaxation_target": 1e-5,
             "coupled_tangent": false, "strategy": "preconditioned_lbfgs",
             "preconditioner": "incomplete_cholesky", "preconditioner_shift": 0.30000000000000004,
             "preconditioner_refresh": 7, "lbfgs_memory": 9, "lbfgs_largest_move": 0.1111111111111111,
             "threads": 3},
  "output": {"every": 5, "vtk": true}
})";

TEST(ConfigRoundTrip, EveryFieldSurvivesExactly) {
  const SimulationConfig original = parse_config(kEveryField, "/base", "every.json");
  const std::string json = config_to_json(original);
  const SimulationConfig again = parse_config(json, "/elsewhere", "resolved.json");
  expect_same_config(original, again);
  EXPECT_EQ(config_to_json(again), json);
  EXPECT_EQ(again.particles.materials[0].material.poisson_ratio, 0.1 + 0.2);
}

TEST(ConfigRoundTrip, FileBedWithPunchesSurvives) {
  const SimulationConfig original =
      parse_config(config(kFileParticles, kDie,
                          R"("bed": {"method": "file", "path": "beds/b.csv", "z_upper": 0.0075})"),
                   "/base", "config.json");
  const std::string json = config_to_json(original);
  // Resolved against a different directory: the stored path is absolute, so it stays.
  const SimulationConfig again = parse_config(json, "/elsewhere", "resolved.json");
  expect_same_config(original, again);
  EXPECT_EQ(again.bed.path, std::filesystem::path("/base/beds/b.csv"));
  EXPECT_FALSE(again.bed.z_lower.has_value());
}

TEST(ConfigRoundTrip, DumpStepSurvivesAndIsAbsentByDefault) {
  const auto resolved = [](const std::string& bed) {
    return config_to_json(parse_config(config(kFileParticles, kDie, bed), "/base", "c.json"));
  };
  const std::string with_step =
      resolved(R"("bed": {"method": "file", "path": "b.dump", "dump_step": 9223372036854775807})");
  EXPECT_NE(with_step.find("\"dump_step\": 9223372036854775807"), std::string::npos) << with_step;
  const SimulationConfig again = parse_config(with_step, "/elsewhere", "resolved.json");
  ASSERT_TRUE(again.bed.dump_step.has_value());
  EXPECT_EQ(*again.bed.dump_step, 9223372036854775807u);
  EXPECT_EQ(config_to_json(again), with_step);
  // Absent means "the last snapshot": nothing is written, so the default stays a default.
  EXPECT_EQ(resolved(R"("bed": {"method": "file", "path": "b.dump"})").find("dump_step"),
            std::string::npos);
}

TEST(ConfigRoundTrip, ResolvedConfigListsEveryDefault) {
  const std::string json = config_to_json(parse_config(config(), "/base", "config.json"));
  // The law's keys are its own: the solver resolves them (tests/solver/law_config_test.cpp).
  for (const char* key :
       {"\"count\"", "\"radius\"", "\"fraction\"", "\"diameter\"", "\"seed\"", "\"type\"",
        "\"steps\"", "\"schedule\"", "\"max_bisections\"", "\"force_tolerance\"",
        "\"neighbour_skin\"", "\"threads\"", "\"every\"", "\"vtk\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " missing from\n" << json;
  }
  EXPECT_EQ(json.find("\"densities\""), std::string::npos) << "densities only with 'list'";
  EXPECT_EQ(json.find("\"path\""), std::string::npos) << "path only with a file bed";
}

// ---- radius distributions ------------------------------------------------------------

RadiusDistribution radius_of(const std::string& radius) {
  return parse_config(config(radius_particles(radius)), "/base", "config.json").particles.radius;
}

TEST(ConfigRadius, PlainNumberAndMonodisperseObjectAreTheSame) {
  const RadiusDistribution plain = radius_of("1.25e-4");
  const RadiusDistribution object =
      radius_of(R"({"distribution": "monodisperse", "radius": 1.25e-4})");
  EXPECT_EQ(plain.type, RadiusDistributionType::monodisperse);
  EXPECT_EQ(object.type, RadiusDistributionType::monodisperse);
  EXPECT_EQ(plain.radius, 1.25e-4);
  EXPECT_EQ(object.radius, 1.25e-4);
  // Written back as the plain number of docs/design.md §3.1's example.
  const std::string json = config_to_json(
      parse_config(config(radius_particles(R"({"distribution": "monodisperse", "radius": 2e-4})")),
                   "/base", "config.json"));
  EXPECT_NE(json.find("\"radius\": 0.0002,"), std::string::npos) << json;
}

TEST(ConfigRadius, EachDistributionGivesItsFields) {
  const RadiusDistribution u =
      radius_of(R"({"distribution": "uniform", "min": 1e-4, "max": 2e-4})");
  EXPECT_EQ(u.type, RadiusDistributionType::uniform);
  EXPECT_EQ(u.min, 1e-4);
  EXPECT_EQ(u.max, 2e-4);
  const RadiusDistribution n = radius_of(
      R"({"distribution": "normal", "mean": 1.25e-4, "std_dev": 1e-5, "min": 1e-4, "max": 1.5e-4})");
  EXPECT_EQ(n.type, RadiusDistributionType::normal);
  EXPECT_EQ(n.mean, 1.25e-4);
  EXPECT_EQ(n.std_dev, 1e-5);
  EXPECT_EQ(n.min, 1e-4);
  EXPECT_EQ(n.max, 1.5e-4);
  const RadiusDistribution l = radius_of(
      R"({"distribution": "lognormal", "median": 1.25e-4, "sigma": 0.2, "min": 6e-5, "max": 2.5e-4})");
  EXPECT_EQ(l.type, RadiusDistributionType::lognormal);
  EXPECT_EQ(l.median, 1.25e-4);
  EXPECT_EQ(l.sigma, 0.2);
  // mu = ln(median / 1 m) is stored as the median.
  const RadiusDistribution mu = radius_of(
      R"({"distribution": "lognormal", "mu": -9.0, "sigma": 0.2, "min": 6e-5, "max": 2.5e-4})");
  EXPECT_EQ(mu.median, std::exp(-9.0));
  const RadiusDistribution t = radius_of(R"({"distribution": "table", "table": [
      {"radius": 2e-4, "fraction": 0.25}, {"radius": 1e-4, "fraction": 0.75}]})");
  EXPECT_EQ(t.type, RadiusDistributionType::table);
  ASSERT_EQ(t.table.size(), 2u);
  EXPECT_EQ(t.table[0].radius, 2e-4);
  EXPECT_EQ(t.table[0].fraction, 0.25);
  EXPECT_EQ(t.table[1].radius, 1e-4);
  EXPECT_EQ(t.table[1].fraction, 0.75);
}

// Values whose decimal forms are long, so that a lossy number format would show.
TEST(ConfigRoundTrip, EveryRadiusDistributionSurvivesExactly) {
  for (
      const char* radius :
      {R"({"distribution": "uniform", "min": 1.0000000000000001e-4, "max": 2.3333333333333333e-4})",
       R"({"distribution": "normal", "mean": 1.2345678901234567e-4, "std_dev": 1.1111111111111111e-5,
            "min": 0.30000000000000004e-4, "max": 2.0e-4})",
       R"({"distribution": "lognormal", "mu": -8.987654321, "sigma": 0.21, "min": 6e-5,
            "max": 2.5e-4})",
       R"({"distribution": "table", "table": [{"radius": 1.2e-4, "fraction": 0.3333333333333333},
            {"radius": 2.4e-4, "fraction": 0.6666666666666667}]})"}) {
    SCOPED_TRACE(radius);
    const SimulationConfig original =
        parse_config(config(radius_particles(radius)), "/base", "config.json");
    const std::string json = config_to_json(original);
    const SimulationConfig again = parse_config(json, "/elsewhere", "resolved.json");
    expect_same_config(original, again);
    EXPECT_EQ(config_to_json(again), json);
    EXPECT_NE(json.find("\"distribution\""), std::string::npos) << json;
    EXPECT_EQ(json.find("\"mu\""), std::string::npos) << "mu is written as the median";
  }
}

TEST(ConfigRadius, PolydisperseExampleConfigReads) {
  const SimulationConfig c =
      read_config(std::filesystem::path(GCM_SOURCE_DIR) / "data/configs/polydisperse-example.json");
  EXPECT_EQ(c.bed.method, BedMethod::ballistic);
  EXPECT_EQ(c.particles.radius.type, RadiusDistributionType::lognormal);
  EXPECT_EQ(c.particles.radius.validate(), "");
  EXPECT_GE(c.particles.materials.size(), 2u);
}

}  // namespace
}  // namespace gcm::io
