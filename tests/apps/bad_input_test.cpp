// Bad input against the real gcm-simulate: malformed configs, malformed packing files,
// bad command lines. Every case must end within the timeout (no hang), by exiting (no
// crash), with the documented status, and print exactly ONE stderr line that names the
// problem (file and JSON path, file and line, or the argument). Nothing may be created
// for a refused run, and an existing run directory (or file) at --out must be left
// byte for byte as it was.
//
// Exit status (gcm-simulate --help, docs/design.md §4): 2 for bad input, which
// includes a missing or unreadable input file the user named (--config, bed.path), an
// --out that names an existing file, and a run directory that cannot be used as asked
// (already holds a run, different config on --resume, malformed run.json); 1 for the
// file system refusing (see fault_test.cpp) and for a run directory locked by another
// running gcm-simulate.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "simulate_process.hpp"

namespace gcm::apps::testing {
namespace {

using Json = nlohmann::json;

// The valid configs the cases break. Ballistic: 150 spheres, 2 steps, about 0.1 s.
const Json kBallistic = Json::parse(R"({
  "particles": {"count": 150, "radius": 1.25e-4,
                "materials": [{"young_modulus": 7.0e9, "poisson_ratio": 0.35}]},
  "die": {"diameter": 0.0015},
  "bed": {"method": "ballistic", "seed": 7},
  "law": {"type": "hertz"},
  "compaction": {"steps": 2, "final_relative_density": 0.5},
  "solver": {"threads": 1},
  "output": {"every": 1, "vtk": false}
})");

const Json kFileBed = Json::parse(R"({
  "particles": {"materials": [{"young_modulus": 7.0e9, "poisson_ratio": 0.35}]},
  "die": {"diameter": 0.0015},
  "bed": {"method": "file", "path": "bed.csv"},
  "compaction": {"steps": 2, "final_relative_density": 0.0195},
  "solver": {"threads": 1}
})");

/// kBallistic with an RFC 7386 merge patch applied (null removes a key).
std::string ballistic(const char* merge_patch = "{}") {
  Json config = kBallistic;
  config.merge_patch(Json::parse(merge_patch));
  return config.dump(2);
}

/// kFileBed with a merge patch applied.
std::string file_bed(const char* merge_patch = "{}") {
  Json config = kFileBed;
  config.merge_patch(Json::parse(merge_patch));
  return config.dump(2);
}

// A valid CSV bed of four separated spheres (R = 0.1 mm) in the 1.5 mm die; cases
// change one line of it.
constexpr const char* kCsvHeader = "x,y,z,r\n";
constexpr const char* kCsvRows =
    "0,0,1e-4,1e-4\n"
    "3e-4,0,1e-4,1e-4\n"
    "0,3e-4,1e-4,1e-4\n"
    "0,0,4e-4,1e-4\n";

std::string csv(const std::string& rows = kCsvRows) {
  return kCsvHeader + rows;
}

std::string dump(const std::string& count, const std::string& columns, const std::string& atoms) {
  return "ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n" + count +
         "\nITEM: BOX BOUNDS ff ff ff\n-1e-3 1e-3\n-1e-3 1e-3\n0 1e-3\nITEM: ATOMS " + columns +
         "\n" + atoms;
}

constexpr const char* kAtoms =
    "1 1 0 0 1e-4 1e-4\n"
    "2 1 3e-4 0 1e-4 1e-4\n"
    "3 1 0 3e-4 1e-4 1e-4\n";

/// What is at --out before the run.
enum class Existing {
  nothing,           ///< --out does not exist: it must still not exist afterwards
  complete_run,      ///< a complete run of kBallistic
  failed_run,        ///< the same with run.json saying "failed"
  corrupt_manifest,  ///< the same with run.json cut in half
  regular_file,      ///< a regular file
};

struct BadInput {
  std::string name{};
  std::string config{};                        ///< config.json (not written when empty)
  std::map<std::string, std::string> files{};  ///< more files in the scratch directory
  /// @CONFIG is the config, @OUT the output directory, @DIR the scratch directory.
  std::vector<std::string> args = {"--config", "@CONFIG", "--out", "@OUT", "--quiet"};
  std::vector<std::string> expect{};  ///< substrings of the one stderr line
  int status = 2;
  Existing existing = Existing::nothing;
};

// gtest prints parameters of failing tests: the name, not 168 bytes of hex.
void PrintTo(const BadInput& input, std::ostream* os) {
  *os << input.name;
}

const std::vector<BadInput>& cases() {
  static const std::vector<BadInput> table = {
      // ---- configs: types ----
      {.name = "ConfigCountIsString",
       .config = ballistic(R"({"particles": {"count": "150"}})"),
       .expect = {"config.json", "particles.count", "must be an integer", "\"150\""}},
      {.name = "ConfigCountIsFractional",
       .config = ballistic(R"({"particles": {"count": 150.5}})"),
       .expect = {"particles.count", "must be an integer"}},
      {.name = "ConfigYoungModulusIsBoolean",
       .config = ballistic(
           R"({"particles": {"materials": [{"young_modulus": true, "poisson_ratio": 0.35}]}})"),
       .expect = {"particles.materials[0].young_modulus", "must be a number", "true"}},
      {.name = "ConfigDiameterIsNull",
       .config = R"({"particles": {"count": 150, "radius": 1.25e-4,
          "materials": [{"young_modulus": 7e9, "poisson_ratio": 0.35}]},
          "die": {"diameter": null}})",
       .expect = {"die.diameter", "must be a number", "null"}},
      {.name = "ConfigSectionIsArray",
       .config = ballistic(R"({"solver": [1, 2]})"),
       .expect = {"solver", "must be a JSON object"}},
      {.name = "ConfigTopLevelIsArray",
       .config = "[1, 2, 3]",
       .expect = {"config.json", "top level", "must be a JSON object"}},
      {.name = "ConfigVtkIsNumber",
       .config = ballistic(R"({"output": {"vtk": 1}})"),
       .expect = {"output.vtk", "must be true or false"}},
      // ---- configs: keys ----
      {.name = "ConfigUnknownTopLevelKey",
       .config = ballistic(R"({"extras": {}})"),
       .expect = {"extras", "unknown key"}},
      {.name = "ConfigUnknownNestedKeyTypo",
       .config = ballistic(R"({"solver": {"force_tolerence": 1e-9}})"),
       .expect = {"solver.force_tolerence", "unknown key", "did you mean 'force_tolerance'"}},
      {.name = "ConfigUnknownKeyWithNewline",
       .config = ballistic(R"({"law": {"ty\npe": "hertz"}})"),
       .expect = {"law.ty", "unknown key"}},
      {.name = "ConfigDuplicateKey",
       .config = R"({"die": {"diameter": 0.0015, "diameter": 0.002}})",
       .expect = {"die.diameter", "duplicate key"}},
      {.name = "ConfigMissingParticles",
       .config = ballistic(R"({"particles": null})"),
       .expect = {"particles", "missing"}},
      {.name = "ConfigMissingDie",
       .config = ballistic(R"({"die": null})"),
       .expect = {"die", "missing"}},
      {.name = "ConfigMissingMaterials",
       .config = ballistic(R"({"particles": {"materials": null}})"),
       .expect = {"particles.materials", "missing"}},
      {.name = "ConfigEmptyMaterials",
       .config = ballistic(R"({"particles": {"materials": []}})"),
       .expect = {"particles.materials", "at least one"}},
      {.name = "ConfigMissingRadius",
       .config = ballistic(R"({"particles": {"radius": null}})"),
       .expect = {"particles.radius", "missing"}},
      {.name = "ConfigFileBedWithCount",
       .config = file_bed(R"({"particles": {"count": 4}})"),
       .files = {{"bed.csv", csv()}},
       .expect = {"particles.count", "not used with bed.method 'file'"}},
      {.name = "ConfigFileBedWithoutPath",
       .config = file_bed(R"({"bed": {"path": null}})"),
       .expect = {"bed.path", "missing"}},
      {.name = "ConfigBallisticWithPath",
       .config = ballistic(R"({"bed": {"path": "bed.csv"}})"),
       .expect = {"bed.path", "only with bed.method 'file'"}},
      // ---- configs: values ----
      {.name = "ConfigPoissonRatioHalf",
       .config = ballistic(
           R"({"particles": {"materials": [{"young_modulus": 7e9, "poisson_ratio": 0.5}]}})"),
       .expect = {"particles.materials[0].poisson_ratio", "0.5"}},
      {.name = "ConfigPoissonRatioMinusOne",
       .config = ballistic(
           R"({"particles": {"materials": [{"young_modulus": 7e9, "poisson_ratio": -1}]}})"),
       .expect = {"particles.materials[0].poisson_ratio", "-1"}},
      {.name = "ConfigPoissonRatioSecondMaterial",
       .config = ballistic(R"({"particles": {"materials": [
          {"young_modulus": 7e9, "poisson_ratio": 0.3, "fraction": 0.5},
          {"young_modulus": 7e9, "poisson_ratio": 0.7, "fraction": 0.5}]}})"),
       .expect = {"particles.materials[1].poisson_ratio", "0.7"}},
      {.name = "ConfigYoungModulusZero",
       .config = ballistic(
           R"({"particles": {"materials": [{"young_modulus": 0, "poisson_ratio": 0.35}]}})"),
       .expect = {"particles.materials[0].young_modulus"}},
      {.name = "ConfigYoungModulusNegative",
       .config = ballistic(
           R"({"particles": {"materials": [{"young_modulus": -7e9, "poisson_ratio": 0.35}]}})"),
       .expect = {"particles.materials[0].young_modulus"}},
      {.name = "ConfigNumberOverflows",
       .config = R"({"particles": {"count": 150, "radius": 1e999}})",
       .expect = {"particles.radius", "finite"}},
      {.name = "ConfigNaNLiteral",
       .config = R"({"particles": {"count": 150, "radius": NaN}})",
       .expect = {"config.json", "invalid JSON", "line 1"}},
      {.name = "ConfigInfinityLiteral",
       .config = R"({"die": {"diameter": Infinity}})",
       .expect = {"config.json", "invalid JSON", "line 1"}},
      {.name = "ConfigFractionsDoNotSumToOne",
       .config = ballistic(R"({"particles": {"materials": [
          {"young_modulus": 7e9, "poisson_ratio": 0.3, "fraction": 0.5},
          {"young_modulus": 7e9, "poisson_ratio": 0.3, "fraction": 0.4}]}})"),
       .expect = {"particles.materials", "sum to 1"}},
      {.name = "ConfigDieSmallerThanParticle",
       .config = ballistic(R"({"die": {"diameter": 2e-4}})"),
       .expect = {"die.diameter", "particle diameter"}},
      {.name = "ConfigDieZero",
       .config = ballistic(R"({"die": {"diameter": 0}})"),
       .expect = {"die.diameter", "> 0"}},
      {.name = "ConfigMoreParticlesThanFit",
       .config = ballistic(R"({"particles": {"count": 2000000000}})"),
       .expect = {"particles.count", "cannot form a bed"}},
      {.name = "ConfigCountZero",
       .config = ballistic(R"({"particles": {"count": 0}})"),
       .expect = {"particles.count", ">= 1"}},
      {.name = "ConfigCountBeyondInt",
       .config = ballistic(R"({"particles": {"count": 99999999999}})"),
       .expect = {"particles.count", "integer in"}},
      {.name = "ConfigStepsZero",
       .config = ballistic(R"({"compaction": {"steps": 0}})"),
       .expect = {"compaction.steps"}},
      {.name = "ConfigStepsNegative",
       .config = ballistic(R"({"compaction": {"steps": -5}})"),
       .expect = {"compaction.steps"}},
      {.name = "ConfigFinalDensityAboveTwo",
       .config = ballistic(R"({"compaction": {"final_relative_density": 2.5}})"),
       .expect = {"compaction.final_relative_density"}},
      {.name = "ConfigFinalDensityBelowBed",
       .config = ballistic(R"({"compaction": {"final_relative_density": 0.2}})"),
       .expect = {"compaction", "bed's relative density"}},
      {.name = "ConfigListScheduleBelowBed",
       .config =
           ballistic(R"({"compaction": {"schedule": "list", "densities": [0.1, 0.45, 0.5]}})"),
       .expect = {"compaction", "bed's relative density"}},
      {.name = "ConfigDensitiesWithoutList",
       .config = ballistic(R"({"compaction": {"densities": [0.45, 0.5]}})"),
       .expect = {"compaction.densities", "only with compaction.schedule 'list'"}},
      {.name = "ConfigUnknownLaw",
       .config = ballistic(R"({"law": {"type": "hooke"}})"),
       .expect = {"law.type", "hooke"}},
      {.name = "ConfigUnknownSchedule",
       .config = ballistic(R"({"compaction": {"schedule": "exponential"}})"),
       .expect = {"compaction.schedule", "exponential"}},
      {.name = "ConfigNegativeSeed",
       .config = ballistic(R"({"bed": {"seed": -1}})"),
       .expect = {"bed.seed", "non-negative integer"}},
      {.name = "ConfigThreadsOutOfRange",
       .config = ballistic(R"({"solver": {"threads": 5000}})"),
       .expect = {"solver.threads"}},
      {.name = "ConfigForceToleranceZero",
       .config = ballistic(R"({"solver": {"force_tolerance": 0}})"),
       .expect = {"solver.force_tolerance"}},
      {.name = "ConfigOutputEveryZero",
       .config = ballistic(R"({"output": {"every": 0}})"),
       .expect = {"output.every", ">= 1"}},
      {.name = "ConfigNonlocalToleranceNegative",
       .config = ballistic(R"({"law": {"type": "nonlocal", "tolerance": -1}})"),
       .expect = {"law.tolerance"}},
      // ---- configs: syntax and encoding ----
      {.name = "ConfigTrailingComma",
       .config = "{\n  \"die\": {\"diameter\": 0.0015,}\n}\n",
       .expect = {"config.json", "invalid JSON", "line 2"}},
      {.name = "ConfigTruncated",
       .config = ballistic().substr(0, 100),
       .expect = {"config.json", "invalid JSON"}},
      {.name = "ConfigEmptyFile",
       .config = "",
       .files = {{"config.json", ""}},
       .expect = {"config.json", "invalid JSON"}},
      {.name = "ConfigNulBytes",
       .config = std::string("{\"die\": {\"diameter\": 0.0015}\0\0}", 31),
       .expect = {"config.json", "invalid JSON"}},
      {.name = "ConfigInvalidUtf8",
       .config = "{\"law\": {\"type\": \"hertz\xff\xfe\"}}",
       .expect = {"config.json", "invalid JSON"}},
      {.name = "ConfigComment",
       .config = "// a comment\n" + ballistic(),
       .expect = {"config.json", "invalid JSON", "line 1"}},
      {.name = "ConfigBinaryGarbage",
       .config = std::string("\x89HDF\r\n\x1a\n\0\0\0\0\0\x08\x08\0", 16),
       .expect = {"config.json", "invalid JSON"}},
      // ---- packing files: CSV ----
      {.name = "CsvMissingColumn",
       .config = file_bed(),
       .files = {{"bed.csv", "x,y,z\n0,0,1e-4\n"}},
       .expect = {"bed.csv:1", "missing column 'r'"}},
      {.name = "CsvUnknownColumn",
       .config = file_bed(),
       .files = {{"bed.csv", "x,y,z,r,colour\n0,0,1e-4,1e-4,red\n"}},
       .expect = {"bed.csv:1", "unknown column 'colour'"}},
      {.name = "CsvRepeatedColumn",
       .config = file_bed(),
       .files = {{"bed.csv", "x,y,z,r,x\n0,0,1e-4,1e-4,0\n"}},
       .expect = {"bed.csv:1", "repeated column 'x'"}},
      {.name = "CsvTextInNumber",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e-4,1e-4\n3e-4,abc,1e-4,1e-4\n")}},
       .expect = {"bed.csv:3", "column 'y'", "not a number 'abc'"}},
      {.name = "CsvWrongFieldCount",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e-4,1e-4\n3e-4,0,1e-4\n")}},
       .expect = {"bed.csv:3", "expected 4 fields"}},
      {.name = "CsvNaN",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e-4,1e-4\nnan,0,1e-4,1e-4\n")}},
       .expect = {"bed.csv:3", "column 'x'", "not finite"}},
      {.name = "CsvInfinity",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e-4,1e-4\n3e-4,0,-inf,1e-4\n")}},
       .expect = {"bed.csv:3", "column 'z'", "not finite"}},
      {.name = "CsvNumberOverflows",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e-4,1e999\n")}},
       .expect = {"bed.csv:2", "column 'r'", "out of the range"}},
      {.name = "CsvRadiusZero",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e-4,1e-4\n3e-4,0,1e-4,0\n")}},
       .expect = {"bed.csv:3", "radius must be > 0"}},
      {.name = "CsvMaterialOutOfRange",
       .config = file_bed(),
       .files = {{"bed.csv", "x,y,z,r,material\n0,0,1e-4,1e-4,0\n3e-4,0,1e-4,1e-4,1\n"}},
       .expect = {"bed.csv:3", "column 'material'", "out of range"}},
      {.name = "CsvMaterialFractional",
       .config = file_bed(),
       .files = {{"bed.csv", "x,y,z,r,material\n0,0,1e-4,1e-4,0.5\n"}},
       .expect = {"bed.csv:2", "column 'material'", "not an integer"}},
      {.name = "CsvOverlappingParticles",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e-4,1e-4\n3e-4,0,1e-4,1e-4\n1.5e-4,0,1e-4,1e-4\n")}},
       .expect = {"bed.csv:4", "overlaps line 2"}},
      {.name = "CsvParticleOutsideDie",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e-4,1e-4\n7e-4,0,1e-4,1e-4\n")}},
       .expect = {"bed.csv:3", "outside the die"}},
      {.name = "CsvParticleBelowLowerPunch",
       .config = file_bed(R"({"bed": {"z_lower": 1e-4}})"),
       .files = {{"bed.csv", csv()}},
       .expect = {"bed.csv:2", "outside the punches"}},
      {.name = "CsvParticlesSpanNoHeight",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e20,1e-4\n")}},
       .expect = {"bed.csv", "no room between the punches"}},
      {.name = "CsvLowerPunchAbovePacking",
       .config = file_bed(R"({"bed": {"z_lower": 0.01}})"),
       .files = {{"bed.csv", csv()}},
       .expect = {"bed.csv", "no room between the punches", "bed.z_lower = 0.01"}},
      {.name = "CsvEmptyFile",
       .config = file_bed(),
       .files = {{"bed.csv", ""}},
       .expect = {"bed.csv", "empty file"}},
      {.name = "CsvOnlyComments",
       .config = file_bed(),
       .files = {{"bed.csv", "# nothing here\n\n"}},
       .expect = {"bed.csv", "empty file"}},
      {.name = "CsvHeaderOnly",
       .config = file_bed(),
       .files = {{"bed.csv", "x,y,z,r\n"}},
       .expect = {"bed.csv", "no particles"}},
      {.name = "CsvNulBytes",
       .config = file_bed(),
       .files = {{"bed.csv", csv(std::string("0,0,1e-4,1e-4\n3e-4,0\0,1e-4,1e-4\n", 32))}},
       .expect = {"bed.csv:3", "NUL byte"}},
      {.name = "CsvCarriageReturnInField",
       .config = file_bed(),
       .files = {{"bed.csv", csv("0,0,1e-4,1e-4\n3e-4,0\r\r,1e-4,1e-4\n")}},
       .expect = {"bed.csv:3", "column 'y'", "not a number"}},
      {.name = "PackingFileMissing",
       .config = file_bed(R"({"bed": {"path": "missing.csv"}})"),
       .expect = {"missing.csv", "cannot open", "No such file"}},
      {.name = "PackingFileIsDirectory",
       .config = file_bed(R"({"bed": {"path": "."}})"),
       .expect = {"is a directory"}},
      // ---- packing files: LAMMPS dumps ----
      {.name = "DumpMissingRadiusColumn",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", dump("1", "id type x y z", "1 1 0 0 1e-4\n")}},
       .expect = {"bed.dump:9", "no column 'radius'"}},
      {.name = "DumpMissingXColumn",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", dump("1", "id type vx y z radius", "1 1 0 0 1e-4 1e-4\n")}},
       .expect = {"bed.dump:9", "no column 'x' nor 'xu', 'xs', 'xsu'"}},
      {.name = "DumpStepNotInFile",
       .config = file_bed(R"({"bed": {"path": "bed.dump", "dump_step": 999}})"),
       .files = {{"bed.dump", dump("3", "id type x y z radius", kAtoms)}},
       .expect = {"bed.dump", "no snapshot at TIMESTEP 999 (bed.dump_step)", "TIMESTEP 1000"}},
      {.name = "DumpStepForCsv",
       .config = file_bed(R"({"bed": {"dump_step": 0}})"),
       .files = {{"bed.csv", csv()}},
       .expect = {"bed.csv", "bed.dump_step = 0 is set, but this is a CSV packing"}},
      {.name = "DumpStepNegative",
       .config = file_bed(R"({"bed": {"path": "bed.dump", "dump_step": -5}})"),
       .files = {{"bed.dump", dump("3", "id type x y z radius", kAtoms)}},
       .expect = {"config.json", "bed.dump_step", "must be a non-negative integer"}},
      {.name = "DataFileOfAnotherAtomStyle",
       .config = file_bed(R"({"bed": {"path": "bed.data"}})"),
       .files = {{"bed.data",
                  "LAMMPS data file\n\n1 atoms\n1 atom types\n\nAtoms # atomic\n\n"
                  "1 1 0 0 1e-4\n"}},
       .expect = {"bed.data:6", "atom_style 'atomic'", "gcm reads atom_style sphere"}},
      {.name = "DumpTextInNumber",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", dump("1", "id type x y z radius", "1 1 0 zero 1e-4 1e-4\n")}},
       .expect = {"bed.dump:10", "column 'y'", "not a number 'zero'"}},
      {.name = "DumpFewerAtomsThanCounted",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", dump("4", "id type x y z radius", kAtoms)}},
       .expect = {"bed.dump", "found 3 atom lines", "says 4"}},
      {.name = "DumpMoreAtomsThanCounted",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", dump("2", "id type x y z radius", kAtoms)}},
       .expect = {"bed.dump:12", "more atom lines"}},
      {.name = "DumpHugeAtomCount",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", dump("1000000000000000", "id type x y z radius", kAtoms)}},
       .expect = {"bed.dump", "found 3 atom lines", "says 1000000000000000"}},
      {.name = "DumpNegativeAtomCount",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", dump("-3", "id type x y z radius", kAtoms)}},
       .expect = {"bed.dump:4", "NUMBER OF ATOMS must be >= 0"}},
      {.name = "DumpAtomTypeOutOfRange",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", dump("1", "id type x y z radius", "1 2 0 0 1e-4 1e-4\n")}},
       .expect = {"bed.dump:10", "atom type 2 out of range"}},
      {.name = "DumpDuplicateId",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump",
                  dump("2", "id type x y z radius", "7 1 0 0 1e-4 1e-4\n7 1 3e-4 0 1e-4 1e-4\n")}},
       .expect = {"bed.dump:11", "atom id 7 repeated"}},
      {.name = "DumpNaN",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", dump("1", "id type x y z radius", "1 1 0 0 NaN 1e-4\n")}},
       .expect = {"bed.dump:10", "column 'z'", "not finite"}},
      {.name = "DumpOverlappingParticles",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump",
                  dump("2", "id type x y z radius", "1 1 0 0 1e-4 1e-4\n2 1 1e-4 0 1e-4 1e-4\n")}},
       .expect = {"bed.dump:11", "overlaps line 10"}},
      {.name = "DumpEndsAfterTimestep",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", "ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n"}},
       .expect = {"bed.dump:3", "file ends after"}},
      {.name = "DumpUnknownSection",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", "ITEM: TIMESTEP\n1000\nITEM: VELOCITIES\n"}},
       .expect = {"bed.dump:3", "unknown section"}},
      {.name = "DumpNulBytes",
       .config = file_bed(R"({"bed": {"path": "bed.dump"}})"),
       .files = {{"bed.dump", std::string("ITEM: TIMESTEP\n10\0\n", 19)}},
       .expect = {"bed.dump:2", "NUL byte"}},
      // ---- command lines ----
      {.name = "NoArguments", .args = {}, .expect = {"--config FILE is required"}},
      {.name = "MissingConfig", .args = {"--out", "@OUT"}, .expect = {"--config FILE is required"}},
      {.name = "MissingOut",
       .config = ballistic(),
       .args = {"--config", "@CONFIG"},
       .expect = {"--out DIR is required"}},
      {.name = "OutWithoutValue",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out"},
       .expect = {"--out needs a value"}},
      {.name = "UnknownFlag",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--frobnicate"},
       .expect = {"unknown argument '--frobnicate'"}},
      {.name = "PositionalArgument",
       .config = ballistic(),
       .args = {"@CONFIG", "--out", "@OUT"},
       .expect = {"unknown argument", "config.json"}},
      {.name = "ThreadsZero",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--threads", "0"},
       .expect = {"--threads", "'0'"}},
      {.name = "ThreadsNotANumber",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--threads", "abc"},
       .expect = {"--threads", "'abc'"}},
      {.name = "ThreadsTrailingText",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--threads", "2x"},
       .expect = {"--threads", "'2x'"}},
      {.name = "ThreadsNegative",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--threads", "-1"},
       .expect = {"--threads", "'-1'"}},
      {.name = "ThreadsHuge",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--threads", "99999999999999"},
       .expect = {"--threads", "'99999999999999'"}},
      {.name = "HeartbeatNotANumber",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--heartbeat", "often"},
       .expect = {"--heartbeat", "'often'"}},
      {.name = "HeartbeatNegative",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--heartbeat", "-1"},
       .expect = {"--heartbeat", "'-1'"}},
      {.name = "HeartbeatNaN",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--heartbeat", "nan"},
       .expect = {"--heartbeat", "'nan'"}},
      {.name = "ThreadsWithoutValue",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--threads"},
       .expect = {"--threads needs a value"}},
      {.name = "ConfigDoesNotExist",
       .args = {"--config", "@DIR/nowhere.json", "--out", "@OUT"},
       .expect = {"nowhere.json", "cannot open", "No such file"}},
      {.name = "ConfigIsDirectory",
       .args = {"--config", "@DIR", "--out", "@OUT"},
       .expect = {"is a directory"}},
      {.name = "OutIsRegularFile",
       .config = ballistic(),
       .expect = {"out", "not a directory"},
       .existing = Existing::regular_file},
      {.name = "OutHoldsRun",
       .config = ballistic(),
       .expect = {"out", "already holds a run", "--resume"},
       .existing = Existing::complete_run},
      {.name = "ResumeWithDifferentConfig",
       .config = ballistic(R"({"compaction": {"final_relative_density": 0.55}})"),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--resume", "--quiet"},
       .expect = {"--resume", "config differs", "run.json",
                  "compaction.final_relative_density (run 0.5, config 0.55)"},
       .existing = Existing::complete_run},
      {.name = "ResumeWithDifferentLawSetting",
       .config = ballistic(R"({"law": {"type": "nonlocal", "tolerance": 1e-13}})"),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--resume", "--quiet"},
       .expect = {"--resume", "config differs", "law.type (run \"hertz\", config \"nonlocal\")",
                  "law.tolerance (run absent, config 1e-13)"},
       .existing = Existing::complete_run},
      {.name = "LawKeyOfAnotherLaw",
       .config = ballistic(R"({"law": {"type": "hertz", "near_gap": 0.1}})"),
       .expect = {"config.json: law.near_gap: unknown key for law 'hertz' (allowed: type)"}},
      {.name = "ResumeFailedRunWithDifferentConfig",
       .config = ballistic(R"({"bed": {"seed": 8}})"),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--resume", "--quiet"},
       .expect = {"--resume", "config differs", "run.json", "bed.seed (run "},
       .existing = Existing::failed_run},
      {.name = "ResumeWithCorruptManifest",
       .config = ballistic(),
       .args = {"--config", "@CONFIG", "--out", "@OUT", "--resume", "--quiet"},
       .expect = {"run.json", "invalid JSON"},
       .existing = Existing::corrupt_manifest},
  };
  return table;
}

std::string substitute(const std::string& arg, const fs::path& dir) {
  std::string text = arg;
  const auto replace = [&](const std::string& key, const std::string& value) {
    for (auto at = text.find(key); at != std::string::npos; at = text.find(key, at)) {
      text.replace(at, key.size(), value);
      at += value.size();
    }
  };
  replace("@CONFIG", (dir / "config.json").string());
  replace("@OUT", (dir / "out").string());
  replace("@DIR", dir.string());
  return text;
}

/// Puts what `existing` asks for at `out`.
void prepare(Existing existing, const fs::path& dir, const fs::path& out) {
  if (existing == Existing::nothing) return;
  if (existing == Existing::regular_file) {
    write_bytes(out, "not a directory\n");
    return;
  }
  const fs::path config = dir / "existing.json";
  write_bytes(config, ballistic());
  const Outcome made =
      run_simulate({"--config", config.string(), "--out", out.string(), "--quiet"}, dir / "logs");
  ASSERT_TRUE(made.exited && made.exit_code == 0) << made.describe();
  std::string manifest = read_bytes(out / "run.json");
  if (existing == Existing::failed_run) {
    const std::string from = "\"status\": \"complete\",\n  \"message\": \"\"";
    const auto at = manifest.find(from);
    ASSERT_NE(at, std::string::npos) << manifest.substr(0, 200);
    manifest.replace(at, from.size(), "\"status\": \"failed\",\n  \"message\": \"step 3 failed\"");
  } else if (existing == Existing::corrupt_manifest) {
    manifest.resize(manifest.size() / 2);
  }
  write_bytes(out / "run.json", manifest);
}

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTest, RefusedWithOneLineAndStatus) {
  const BadInput& input = GetParam();
  const ScratchDir scratch;
  const fs::path dir = scratch.path();
  const fs::path out = dir / "out";
  if (!input.config.empty()) write_bytes(dir / "config.json", input.config);
  for (const auto& [name, contents] : input.files) write_bytes(dir / name, contents);
  ASSERT_NO_FATAL_FAILURE(prepare(input.existing, dir, out));
  const auto before = snapshot(out);
  const std::string file_before = fs::is_regular_file(out) ? read_bytes(out) : std::string();

  std::vector<std::string> args;
  for (const std::string& arg : input.args) args.push_back(substitute(arg, dir));
  const Outcome outcome = run_simulate(args, dir / "logs", 30s);

  // GCM_SHOW_MESSAGES=1 prints every message, to review their wording.
  if (std::getenv("GCM_SHOW_MESSAGES") != nullptr) std::cout << input.name << ": " << outcome.err;
  ASSERT_FALSE(outcome.timed_out) << outcome.describe();
  ASSERT_TRUE(outcome.exited) << outcome.describe();
  EXPECT_EQ(outcome.exit_code, input.status) << outcome.describe();
  EXPECT_EQ(line_count(outcome.err), 1) << outcome.describe();
  EXPECT_TRUE(outcome.err.starts_with("gcm-simulate: ")) << outcome.describe();
  EXPECT_TRUE(outcome.err.ends_with("\n")) << outcome.describe();
  for (const std::string& part : input.expect) {
    EXPECT_NE(outcome.err.find(substitute(part, dir)), std::string::npos)
        << "stderr does not name '" << part << "':\n"
        << outcome.describe();
  }
  EXPECT_TRUE(outcome.out.empty()) << outcome.describe();

  switch (input.existing) {
    case Existing::nothing:
      EXPECT_FALSE(fs::exists(out)) << "a refused run left " << out << " behind";
      break;
    case Existing::regular_file:
      EXPECT_TRUE(fs::is_regular_file(out));
      EXPECT_EQ(read_bytes(out), file_before);
      break;
    default:
      EXPECT_TRUE(snapshot(out) == before) << "the existing run directory was changed";
      break;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, BadInputTest, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<BadInput>& param) {
                           return param.param.name;
                         });

TEST(BadInputTable, HasAtLeastFortyCases) {
  EXPECT_GE(cases().size(), 40u);
}

// The good inputs next to the bad ones must work, or the table tests nothing.
TEST(BadInputTable, BaseConfigsRun) {
  const ScratchDir scratch;
  const fs::path dir = scratch.path();
  write_bytes(dir / "ballistic.json", ballistic());
  write_bytes(dir / "file.json", file_bed());
  write_bytes(
      dir / "dump.json",
      file_bed(
          R"({"bed": {"path": "bed.dump"}, "compaction": {"final_relative_density": 0.037}})"));
  write_bytes(dir / "bed.csv", csv());
  write_bytes(dir / "bed.dump", dump("3", "id type x y z radius", kAtoms));
  for (const char* config : {"ballistic.json", "file.json", "dump.json"}) {
    const fs::path out = dir / (std::string(config) + ".out");
    const Outcome outcome = run_simulate(
        {"--config", (dir / config).string(), "--out", out.string(), "--quiet"}, dir / "logs");
    EXPECT_TRUE(outcome.exited && outcome.exit_code == 0) << config << ": " << outcome.describe();
    EXPECT_TRUE(outcome.err.empty()) << outcome.describe();
  }
}

TEST(CommandLine, HelpAndVersionExitZero) {
  const ScratchDir scratch;
  const Outcome help = run_simulate({"--help"}, scratch.path());
  EXPECT_TRUE(help.exited && help.exit_code == 0) << help.describe();
  EXPECT_NE(help.out.find("usage: gcm-simulate"), std::string::npos);
  const Outcome version = run_simulate({"--version"}, scratch.path());
  EXPECT_TRUE(version.exited && version.exit_code == 0) << version.describe();
  EXPECT_TRUE(version.out.starts_with("gcm-simulate ")) << version.out;
}

// Started without OMP_WAIT_POLICY the program runs itself again with it passive (libgomp
// reads it before main); a policy the user set stands.
TEST(CommandLine, WaitPolicyIsPassiveUnlessTheUserChoseOne) {
  const ScratchDir scratch;
  const char* before = std::getenv("OMP_WAIT_POLICY");
  const std::string saved = before != nullptr ? before : "";
  unsetenv("OMP_WAIT_POLICY");
  const Outcome unset = run_simulate({"--version"}, scratch.path());
  setenv("OMP_WAIT_POLICY", "active", 1);
  const Outcome active = run_simulate({"--version"}, scratch.path());
  if (before != nullptr) {
    setenv("OMP_WAIT_POLICY", saved.c_str(), 1);
  } else {
    unsetenv("OMP_WAIT_POLICY");
  }
  EXPECT_TRUE(unset.exited && unset.exit_code == 0) << unset.describe();
  EXPECT_NE(unset.out.find("OpenMP wait policy: passive"), std::string::npos) << unset.out;
  EXPECT_NE(active.out.find("OpenMP wait policy: active"), std::string::npos) << active.out;
}

}  // namespace
}  // namespace gcm::apps::testing
