#include "gcm/io/packing_io.hpp"

#include <gtest/gtest.h>

#include <string>

#include "gcm/core/error.hpp"
#include "scratch_dir.hpp"

namespace gcm::io {
namespace {

const std::vector<Material> kTwoMaterials = {{.young_modulus = 7e9, .poisson_ratio = 0.35},
                                             {.young_modulus = 3e9, .poisson_ratio = 0.45}};

/// The message of the InputError that reading `contents` as FILE_NAME throws, or "".
std::string read_error(const std::string& file_name, const std::string& contents) {
  const testing::ScratchDir dir;
  const auto file = dir.write(file_name, contents);
  try {
    read_packing(file, kTwoMaterials);
  } catch (const InputError& error) {
    // Report relative to the scratch directory, so that expectations read "bed.csv:3: ...".
    std::string message = error.what();
    const std::string prefix = dir.path().string() + "/";
    if (message.starts_with(prefix)) message.erase(0, prefix.size());
    return message;
  }
  return "";
}

// ---- malformed files -----------------------------------------------------------------

struct MalformedPacking {
  const char* name;
  const char* file_name;
  std::string contents;
  const char* message;  // expected substring, file name relative
};

void PrintTo(const MalformedPacking& packing, std::ostream* out) {
  *out << packing.name;
}

class PackingMalformed : public ::testing::TestWithParam<MalformedPacking> {};

TEST_P(PackingMalformed, IsAnInputErrorNamingTheLine) {
  const MalformedPacking& packing = GetParam();
  const std::string message = read_error(packing.file_name, packing.contents);
  ASSERT_FALSE(message.empty()) << "accepted:\n" << packing.contents;
  EXPECT_NE(message.find(packing.message), std::string::npos)
      << "message: " << message << "\nexpected to contain: " << packing.message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
}

const char* const kDumpHead =
    "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff ff\n"
    "-0.005 0.005\n-0.005 0.005\n0 0.01\n";

const MalformedPacking kMalformed[] = {
    {"empty_file", "bed.csv", "", "bed.csv: empty file"},
    {"blank_lines_only", "bed.csv", "\n  \n\n", "bed.csv: empty file"},
    {"header_only", "bed.csv", "x,y,z,r\n", "bed.csv: no particles (only a header)"},
    {"missing_column", "bed.csv", "x,y,z\n0,0,0\n", "bed.csv:1: missing column 'r'"},
    {"unknown_column", "bed.csv", "x,y,z,r,colour\n0,0,0,1,red\n",
     "bed.csv:1: unknown column 'colour'"},
    {"repeated_column", "bed.csv", "x,y,z,r,x\n0,0,0,1,0\n", "bed.csv:1: repeated column 'x'"},
    {"text_in_a_number", "bed.csv", "x,y,z,r\n0,0,1e-3,1e-4\n0,0,2e-3,abc\n",
     "bed.csv:3: column 'r': not a number 'abc'"},
    {"number_with_trailing_text", "bed.csv", "x,y,z,r\n0,0,1e-3,1e-4m\n",
     "bed.csv:2: column 'r': not a number '1e-4m'"},
    {"empty_field", "bed.csv", "x,y,z,r\n0,,1e-3,1e-4\n", "bed.csv:2: column 'y': not a number ''"},
    {"too_few_fields", "bed.csv", "x,y,z,r\n0,0,1e-3,1e-4\n0,0,1e-3\n",
     "bed.csv:3: expected 4 fields (as in the header), got 3"},
    {"nan", "bed.csv", "x,y,z,r\nnan,0,1e-3,1e-4\n", "bed.csv:2: column 'x': not finite 'nan'"},
    {"infinity", "bed.csv", "x,y,z,r\n0,inf,1e-3,1e-4\n",
     "bed.csv:2: column 'y': not finite 'inf'"},
    {"overflow", "bed.csv", "x,y,z,r\n0,0,1e999,1e-4\n",
     "bed.csv:2: column 'z': out of the range of a double '1e999'"},
    {"negative_radius", "bed.csv", "x,y,z,r\n0,0,1e-3,-1e-4\n",
     "bed.csv:2: column 'r': radius must be > 0, got -0.0001"},
    {"zero_radius", "bed.csv", "x,y,z,r\n0,0,1e-3,0\n",
     "bed.csv:2: column 'r': radius must be > 0"},
    {"material_out_of_range", "bed.csv", "x,y,z,r,material\n0,0,1e-3,1e-4,0\n0,0,2e-3,1e-4,2\n",
     "bed.csv:3: column 'material': index 2 out of range (particles.materials has 2 entries"},
    {"material_negative", "bed.csv", "material,x,y,z,r\n-1,0,0,1e-3,1e-4\n",
     "bed.csv:2: column 'material': index -1 out of range"},
    {"material_not_an_integer", "bed.csv", "x,y,z,r,material\n0,0,1e-3,1e-4,1.5\n",
     "bed.csv:2: column 'material': not an integer '1.5'"},
    {"nul_byte", "bed.csv", std::string("x,y,z,r\n0,0,1e-3,1e-4\n0,0,2e-3,1") + '\0' + "e-4\n",
     "bed.csv:3: NUL byte"},
    {"dump_missing_radius", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id type x y z\n1 1 0 0 1e-3\n2 1 0 0 2e-3\n",
     "bed.dump:9: ITEM: ATOMS has no column 'radius'"},
    {"dump_type_zero", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id type x y z radius\n1 1 0 0 1e-3 1e-4\n"
                              "2 0 0 0 2e-3 1e-4\n",
     "bed.dump:11: column 'type': atom type 0 out of range (types 1 to 2"},
    {"dump_type_too_large", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id type x y z radius\n1 3 0 0 1e-3 1e-4\n"
                              "2 1 0 0 2e-3 1e-4\n",
     "bed.dump:10: column 'type': atom type 3 out of range"},
    {"dump_fewer_atoms_than_announced", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id type x y z radius\n1 1 0 0 1e-3 1e-4\n",
     "found 1 atom lines, but ITEM: NUMBER OF ATOMS on line 3 says 2"},
    {"dump_more_atoms_than_announced", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id type x y z radius\n1 1 0 0 1e-3 1e-4\n"
                              "2 1 0 0 2e-3 1e-4\n3 1 0 0 3e-3 1e-4\n",
     "bed.dump:12: more atom lines than ITEM: NUMBER OF ATOMS says (2, line 3)"},
    {"dump_duplicate_id", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id type x y z radius\n7 1 0 0 1e-3 1e-4\n"
                              "7 1 0 0 2e-3 1e-4\n",
     "bed.dump:11: atom id 7 repeated (first on line 10)"},
    {"dump_text_in_a_number", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id type x y z radius\n1 1 0 0 1e-3 1e-4\n"
                              "2 1 0 zz 2e-3 1e-4\n",
     "bed.dump:11: column 'y': not a number 'zz'"},
    {"dump_wrong_field_count", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id type x y z radius\n1 1 0 0 1e-3\n2 1 0 0 2e-3 1e-4\n",
     "bed.dump:10: expected 6 fields (as in ITEM: ATOMS on line 9), got 5"},
    {"dump_unknown_section", "bed.dump", "ITEM: TIMESTEP\n0\nITEM: VELOCITIES\n",
     "bed.dump:3: unknown section 'ITEM: VELOCITIES'"},
    {"dump_without_atoms", "bed.dump", "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\n",
     "bed.dump:1: file ends inside this snapshot"},
    {"dump_truncated_header", "bed.dump", "ITEM: TIMESTEP\n", "bed.dump:1: file ends after"},
    {"dump_missing_id", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS type x y z radius\n1 0 0 1e-3 1e-4\n",
     "bed.dump:9: ITEM: ATOMS has no column 'id'"},
    {"dump_missing_x", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id y z radius vx\n1 0 1e-3 1e-4 0\n",
     "bed.dump:9: ITEM: ATOMS has no column 'x' nor 'xu', 'xs', 'xsu'"},
    {"dump_missing_z", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id xs ys radius\n1 0.5 0.5 1e-4\n",
     "bed.dump:9: ITEM: ATOMS has no column 'z' nor 'zu', 'zs', 'zsu'"},
    {"dump_missing_radius_and_diameter", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id x y z mass\n1 0 0 1e-3 1\n",
     "bed.dump:9: ITEM: ATOMS has no column 'radius' nor 'diameter'"},
    {"dump_repeated_column", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id x y z radius x\n1 0 0 1e-3 1e-4 0\n",
     "bed.dump:9: ITEM: ATOMS names column 'x' twice"},
    {"dump_scaled_without_box", "bed.dump",
     "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id xs ys zs radius\n"
     "1 0.5 0.5 0.5 1e-4\n",
     "bed.dump:5: scaled coordinates need the ITEM: BOX BOUNDS of their snapshot"},
    {"dump_triclinic_partly_scaled", "bed.dump",
     "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz ff ff ff\n"
     "-1 1 0\n-1 1 0\n0 1 0\nITEM: ATOMS id xs y zs radius\n1 0.5 0.5 0.5 1e-4\n",
     "bed.dump:9: in a triclinic box, scaled coordinates need all of xs, ys, zs"},
    {"dump_box_bounds_missing_number", "bed.dump",
     "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n"
     "-1 1\n-1\n0 1\nITEM: ATOMS id x y z radius\n1 0 0 0.5 0.1\n",
     "bed.dump:7: ITEM: BOX BOUNDS: expected 2 numbers (ylo yhi), got 1"},
    {"dump_box_bounds_text", "bed.dump",
     "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n"
     "-1 1\n-1 1\n0 top\nITEM: ATOMS id x y z radius\n1 0 0 0.5 0.1\n",
     "bed.dump:8: column 'z bounds': not a number 'top'"},
    {"dump_units_not_si", "bed.dump",
     "ITEM: UNITS\nlj\nITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
     "ITEM: ATOMS id x y z radius\n1 0 0 0.5 0.1\n",
     "bed.dump:2: ITEM: UNITS is 'lj', gcm reads dumps in units si"},
    {"dump_zero_diameter", "bed.dump",
     std::string(kDumpHead) + "ITEM: ATOMS id x y z diameter\n1 0 0 1e-3 0\n2 0 0 2e-3 1e-4\n",
     "bed.dump:10: column 'diameter': radius must be > 0"},
    {"dump_last_snapshot_empty", "bed.dump",
     "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z radius\n"
     "1 0 0 0.5 0.1\nITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n0\n"
     "ITEM: ATOMS id x y z radius\n",
     "bed.dump:9: no particles (NUMBER OF ATOMS is 0 at TIMESTEP 10)"},
};

INSTANTIATE_TEST_SUITE_P(PackingTable, PackingMalformed, ::testing::ValuesIn(kMalformed),
                         [](const auto& test) { return std::string(test.param.name); });

// ---- valid files ---------------------------------------------------------------------

TEST(PackingCsv, ColumnsInAnyOrderWithMaterialsCommentsAndCrlf) {
  const testing::ScratchDir dir;
  const auto file = dir.write("bed.txt",
                              "# exported by hand\r\n"
                              "r, material, z, x, y\r\n"
                              "1.25e-4, 1, 1.25e-4, 0.001, -0.002\r\n"
                              "\r\n"
                              "+2.5e-4, 0, 5e-4, 0, 0\r\n");
  const PackingFile read = read_packing_file(file, kTwoMaterials);
  const Packing& packing = read.packing;
  ASSERT_EQ(packing.size(), 2);
  EXPECT_EQ(packing.positions(0, 0), 0.001);
  EXPECT_EQ(packing.positions(1, 0), -0.002);
  EXPECT_EQ(packing.positions(2, 0), 1.25e-4);
  EXPECT_EQ(packing.radii[0], 1.25e-4);
  EXPECT_EQ(packing.radii[1], 2.5e-4);
  EXPECT_EQ(packing.material, (std::vector<int>{1, 0}));
  EXPECT_EQ(read.lines, (std::vector<int>{3, 5}));
  ASSERT_EQ(packing.materials.size(), 2u);
  EXPECT_EQ(packing.materials[1].poisson_ratio, 0.45);
  EXPECT_EQ(packing.validate(), "");
}

TEST(PackingCsv, WithoutMaterialColumnEveryParticleIsMaterialZero) {
  const testing::ScratchDir dir;
  const auto file = dir.write("bed.csv", "x,y,z,r\n0,0,1e-3,1e-4\n0,0,3e-3,1e-4\n");
  EXPECT_EQ(read_packing(file, kTwoMaterials).material, (std::vector<int>{0, 0}));
}

TEST(PackingCsv, WrittenPackingReadsBackBitForBit) {
  const testing::ScratchDir dir;
  Packing packing;
  packing.materials = kTwoMaterials;
  packing.positions.resize(3, 3);
  packing.positions << 0.1 + 0.2, -1.0 / 3.0, 2e-310,  // a subnormal survives too
      1e-4, 0.0, -0.0,                                 //
      5e-3, 7.123456789012345e-3, 1.0;
  packing.radii.resize(3);
  packing.radii << 1.0 / 7.0 * 1e-3, 1.25e-4, 3.3e-5;
  packing.material = {0, 1, 1};
  const auto file = dir / "out.csv";
  write_packing_csv(file, packing);
  EXPECT_FALSE(std::filesystem::exists(dir / "out.csv.tmp"));
  const Packing again = read_packing(file, kTwoMaterials);
  ASSERT_EQ(again.size(), 3);
  for (int k = 0; k < 3; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_EQ(again.positions(axis, k), packing.positions(axis, k)) << k << "," << axis;
    }
    EXPECT_EQ(again.radii[k], packing.radii[k]);
  }
  EXPECT_EQ(again.material, packing.material);
}

TEST(PackingDump, LammpsDumpIsRecognisedByContentAndSortedById) {
  const testing::ScratchDir dir;
  // Named .csv on purpose: the content decides. Extra columns (vx) are ignored, ids are
  // shuffled, the second snapshot is the one read.
  const auto file = dir.write("settled.csv",
                              "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                              "ITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 1\n"
                              "ITEM: ATOMS id type x y z radius\n1 1 0 0 0.5 0.1\n"
                              "ITEM: TIMESTEP\n5000\nITEM: NUMBER OF ATOMS\n3\n"
                              "ITEM: BOX BOUNDS xy xz yz ff ff ff\n-1 1 0\n-1 1 0\n0 1 0\n"
                              "ITEM: ATOMS id type vx xu y z radius\n"
                              "30 2 9.0 3e-3 0 1e-3 1.5e-4\n"
                              "10 1 9.0 1e-3 0 1e-3 1.25e-4\n"
                              "20 1 9.0 2e-3 0 1e-3 1.25e-4\n");
  const PackingFile read = read_packing_file(file, kTwoMaterials);
  const Packing& packing = read.packing;
  ASSERT_EQ(packing.size(), 3);
  EXPECT_EQ(packing.positions(0, 0), 1e-3);
  EXPECT_EQ(packing.positions(0, 1), 2e-3);
  EXPECT_EQ(packing.positions(0, 2), 3e-3);
  EXPECT_EQ(packing.positions(2, 2), 1e-3);
  EXPECT_EQ(packing.radii[2], 1.5e-4);
  EXPECT_EQ(packing.material, (std::vector<int>{0, 0, 1}));
  EXPECT_EQ(read.lines, (std::vector<int>{21, 22, 20}));
}

TEST(PackingDump, TypeIsOptionalAndDiameterIsHalved) {
  const testing::ScratchDir dir;
  const auto file = dir.write("bed.dump", std::string(kDumpHead) +
                                              "ITEM: ATOMS x diameter z id y\n"
                                              "1e-3 2.5e-4 1e-3 2 0\n"
                                              "2e-3 2e-4 1e-3 1 0\n");
  const Packing packing = read_packing(file, kTwoMaterials);
  ASSERT_EQ(packing.size(), 2);
  EXPECT_EQ(packing.material, (std::vector<int>{0, 0}));
  EXPECT_EQ(packing.positions(0, 0), 2e-3);
  EXPECT_EQ(packing.radii[0], 1e-4);
  EXPECT_EQ(packing.radii[1], 1.25e-4);
}

TEST(PackingDump, ScaledCoordinatesUseTheirSnapshotsBox) {
  const testing::ScratchDir dir;
  // The first snapshot's box differs (a shrink-wrapped boundary moves): the last one's counts.
  const auto file = dir.write("bed.dump",
                              "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                              "ITEM: BOX BOUNDS mm mm mm\n-5 5\n-5 5\n-5 5\n"
                              "ITEM: ATOMS id xs ys zs radius\n1 0.5 0.5 0.5 0.1\n"
                              "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n1\n"
                              "ITEM: UNITS\nsi\nITEM: TIME\n1e-5\n"
                              "ITEM: BOX BOUNDS mm mm mm\n-2 2\n-1 3\n0 8\n"
                              "ITEM: ATOMS id xs ysu zs radius\n1 0.25 0.5 0.75 0.1\n");
  const Packing packing = read_packing(file, kTwoMaterials);
  ASSERT_EQ(packing.size(), 1);
  EXPECT_EQ(packing.positions(0, 0), -1.0);
  EXPECT_EQ(packing.positions(1, 0), 1.0);
  EXPECT_EQ(packing.positions(2, 0), 6.0);
}

TEST(PackingDump, ScaledCoordinatesInATriclinicBoxFollowLammps) {
  // xy = 1, xz = -0.5, yz = 2 on the box [0, 4] x [0, 2] x [0, 1]: LAMMPS writes the
  // bounding box xlo - 0.5, xhi + 1, ylo, yhi + 2 (Howto_triclinic), and the point at
  // scaled (0.5, 0.5, 0.5) is origin + 0.5 a + 0.5 b + 0.5 c with a = (4, 0, 0),
  // b = (1, 2, 0), c = (-0.5, 2, 1): (2.25, 2, 0.5).
  const testing::ScratchDir dir;
  const auto file = dir.write("bed.dump",
                              "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                              "ITEM: BOX BOUNDS xy xz yz ff ff ff\n-0.5 5 1\n0 4 -0.5\n0 1 2\n"
                              "ITEM: ATOMS id xs ys zs radius\n1 0.5 0.5 0.5 0.1\n");
  const Packing packing = read_packing(file, kTwoMaterials);
  EXPECT_DOUBLE_EQ(packing.positions(0, 0), 2.25);
  EXPECT_DOUBLE_EQ(packing.positions(1, 0), 2.0);
  EXPECT_DOUBLE_EQ(packing.positions(2, 0), 0.5);
}

/// Three snapshots: 0 (empty), 10 and 20, for choosing by bed.dump_step.
const char* const kThreeSnapshots =
    "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 1\n"
    "ITEM: ATOMS id x y z radius\n"
    "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 1\n"
    "ITEM: ATOMS id x y z radius\n1 0 0 0.9 0.1\n"
    "ITEM: TIMESTEP\n20\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 1\n"
    "ITEM: ATOMS id x y z radius\n1 0 0 0.1 0.1\n";

TEST(PackingDump, DumpStepChoosesTheSnapshotByTimestep) {
  const testing::ScratchDir dir;
  const auto file = dir.write("bed.dump", kThreeSnapshots);
  EXPECT_EQ(read_packing(file, kTwoMaterials).positions(2, 0), 0.1);
  EXPECT_EQ(read_packing(file, kTwoMaterials, {.dump_step = 20}).positions(2, 0), 0.1);
  const PackingFile at_10 = read_packing_file(file, kTwoMaterials, {.dump_step = 10});
  EXPECT_EQ(at_10.packing.positions(2, 0), 0.9);
  EXPECT_EQ(at_10.lines, (std::vector<int>{19}));
}

/// The one-line message of reading `contents` as bed.dump with `options`, relative.
std::string read_error_with(const std::string& contents, const PackingReadOptions& options,
                            const std::string& name = "bed.dump") {
  const testing::ScratchDir dir;
  try {
    read_packing(dir.write(name, contents), kTwoMaterials, options);
  } catch (const InputError& error) {
    const std::string message = error.what();
    return message.substr(message.rfind('/') + 1);
  }
  return "";
}

TEST(PackingDump, DumpStepMissingFromTheFileListsItsTimesteps) {
  EXPECT_EQ(read_error_with(kThreeSnapshots, {.dump_step = 15}),
            "bed.dump: no snapshot at TIMESTEP 15 (bed.dump_step); the file has TIMESTEP 0, 10, "
            "20 (3 snapshot(s))");
  EXPECT_EQ(read_error_with(kThreeSnapshots, {.dump_step = 0}),
            "bed.dump:3: no particles (NUMBER OF ATOMS is 0 at TIMESTEP 0)");
}

TEST(PackingDump, ManyTimestepsAreShortenedInTheMessage) {
  std::string contents;
  for (int step = 0; step < 12; ++step) {
    contents += "ITEM: TIMESTEP\n" + std::to_string(step * 100) +
                "\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z radius\n1 0 0 0.5 0.1\n";
  }
  EXPECT_EQ(read_error_with(contents, {.dump_step = 7}),
            "bed.dump: no snapshot at TIMESTEP 7 (bed.dump_step); the file has TIMESTEP 0, 100, "
            "200, 300, ..., 800, 900, 1000, 1100 (12 snapshot(s))");
}

TEST(PackingDump, DumpStepOfARepeatedTimestepIsRefused) {
  const std::string snapshot =
      "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z radius\n1 0 0 0.5 0.1\n";
  EXPECT_EQ(read_error_with(snapshot + snapshot, {.dump_step = 5}),
            "bed.dump:7: TIMESTEP 5 repeated (first on line 1): bed.dump_step cannot choose "
            "between the two snapshots");
  EXPECT_EQ(read_error_with(snapshot + snapshot, {}), "") << "the last one, by default";
}

TEST(PackingCsv, DumpStepIsRefused) {
  EXPECT_EQ(read_error_with("x,y,z,r\n0,0,1,0.1\n", {.dump_step = 3}, "bed.csv"),
            "bed.csv: bed.dump_step = 3 is set, but this is a CSV packing (snapshots are in "
            "LAMMPS dumps); remove bed.dump_step");
}

// ---- dumps written by LIGGGHTS 3.8 (tests/io/fixtures/liggghts/in.bed) ------------------

/// 300 spheres settled in a cylinder of radius 1.25 mm: type 1 of radius 0.125 mm, type 2
/// of radius 0.1 mm.
PackingFile read_liggghts(const std::string& name, const PackingReadOptions& options = {}) {
  return read_packing_file(
      std::filesystem::path(GCM_SOURCE_DIR) / "tests/io/fixtures/liggghts" / name, kTwoMaterials,
      options);
}

constexpr double kLiggghtsDieRadius = 1.25e-3;  // m

TEST(PackingLiggghts, PlainDumpWithoutTypeIsOneMaterialSortedById) {
  const PackingFile plain = read_liggghts("plain.dump");
  ASSERT_EQ(plain.packing.size(), 300);
  EXPECT_EQ(plain.packing.material, std::vector<int>(300, 0));
  EXPECT_EQ(plain.packing.validate(), "");
  check_packing_in_die(plain.packing, kLiggghtsDieRadius, kDefaultOverlapToleranceRadii,
                       "plain.dump", plain.lines);
}

TEST(PackingLiggghts, EveryVariantGivesTheSameBed) {
  const Packing plain = read_liggghts("plain.dump").packing;
  const Packing extra = read_liggghts("extra_columns.dump").packing;
  const Packing unwrapped = read_liggghts("unwrapped.dump").packing;
  const Packing scaled = read_liggghts("scaled.dump").packing;
  const Packing last = read_liggghts("multi.dump").packing;
  for (const Packing* other : {&extra, &unwrapped, &scaled, &last}) {
    ASSERT_EQ(other->size(), plain.size());
    EXPECT_EQ(other->radii, plain.radii);
  }
  // Written with the same %g: bit for bit, but for scaled coordinates (6 digits of a box
  // 2.6 mm wide: within 1.5e-9 m, plus the rounding of the positions themselves).
  EXPECT_EQ(extra.positions, plain.positions);
  EXPECT_EQ(unwrapped.positions, plain.positions);
  EXPECT_EQ(last.positions, plain.positions);
  EXPECT_LT((scaled.positions - plain.positions).cwiseAbs().maxCoeff(), 1e-8);
  // Types: 1 for the larger spheres, 2 for the smaller, in both typed variants.
  EXPECT_EQ(scaled.material, extra.material);
  for (int k = 0; k < extra.size(); ++k) {
    EXPECT_EQ(extra.material[static_cast<std::size_t>(k)], extra.radii[k] > 1.1e-4 ? 0 : 1) << k;
  }
  check_packing_in_die(scaled, kLiggghtsDieRadius, kDefaultOverlapToleranceRadii, "scaled.dump");
}

TEST(PackingLiggghts, MultiSnapshotDumpGivesTheChosenStep) {
  const PackingFile falling = read_liggghts("multi.dump", {.dump_step = 20000});
  const Packing settled = read_liggghts("multi.dump", {.dump_step = 100000}).packing;
  ASSERT_EQ(falling.packing.size(), 300);
  EXPECT_EQ(settled.positions, read_liggghts("plain.dump").packing.positions);
  // Still falling at step 20,000: the bed's top is higher than when it has settled.
  EXPECT_GT(falling.packing.positions.row(2).maxCoeff(), settled.positions.row(2).maxCoeff());
  EXPECT_GT(falling.lines.front(), 10);
  EXPECT_LT(falling.lines.front(), 320);
}

TEST(PackingLiggghts, DataFileGivesTheSameBedAsTheDump) {
  const PackingFile data = read_liggghts("bed.data");
  const Packing extra = read_liggghts("extra_columns.dump").packing;
  ASSERT_EQ(data.packing.size(), 300);
  // write_data prints 17 digits, the dump %g six: half a unit of the sixth digit apart,
  // at most 5e-9 m for coordinates below 1e-2 m (plus the doubles' own rounding).
  EXPECT_LE((data.packing.positions - extra.positions).cwiseAbs().maxCoeff(), 5e-9 + 1e-15);
  EXPECT_EQ(data.packing.radii, extra.radii);
  EXPECT_EQ(data.packing.material, extra.material);
  EXPECT_EQ(data.lines.front() > 10, true) << "an atom line, after the header";
  check_packing_in_die(data.packing, kLiggghtsDieRadius, kDefaultOverlapToleranceRadii, "bed.data",
                       data.lines);
}

// ---- LAMMPS data files -----------------------------------------------------------------

const char* const kDataHead =
    "LAMMPS data file, a title\n\n2 atoms\n2 atom types\n\n"
    "-1 1 xlo xhi\n-1 1 ylo yhi\n0 1 zlo zhi\n\n";

TEST(PackingData, SphereStyleWithCommentsAndOtherSections) {
  const testing::ScratchDir dir;
  const auto file = dir.write("bed.txt", std::string(kDataHead) +
                                             "Masses\n\n1 1.0\n2 1.0\n\n"
                                             "Atoms # sphere\n\n"
                                             "7 2 2e-4 1500 1e-3 0 1e-4   # a comment\n"
                                             "3 1 2.5e-4 1500 0 0 1.25e-4\n\n"
                                             "Velocities\n\n7 0 0 0 0 0 0\n3 0 0 0 0 0 0\n");
  const PackingFile read = read_packing_file(file, kTwoMaterials);
  ASSERT_EQ(read.packing.size(), 2);
  EXPECT_EQ(read.packing.radii[0], 1.25e-4);
  EXPECT_EQ(read.packing.radii[1], 1e-4);
  EXPECT_EQ(read.packing.positions(0, 1), 1e-3);
  EXPECT_EQ(read.packing.material, (std::vector<int>{0, 1}));
  EXPECT_EQ(read.lines, (std::vector<int>{18, 17}));
}

TEST(PackingData, MalformedDataFilesNameTheLine) {
  const std::string head = kDataHead;
  const std::pair<std::string, std::string> cases[] = {
      {head + "Atoms # atomic\n\n1 1 0 0 0\n2 1 0 0 1\n",
       "bed.data:10: Atoms section of atom_style 'atomic'; gcm reads atom_style sphere"},
      {head + "Atoms\n\n1 1 2e-4 1500 0 0 0.5\n",
       "bed.data:10: found 1 atom lines, but the "
       "header says 2 atoms (line 3)"},
      {head + "Atoms\n\n1 1 2e-4 1500 0 0 0.5\n2 1 2e-4 1500 0 0 0.6\n3 1 2e-4 1500 0 0 0.7\n",
       "bed.data:14: more atom lines than the header's 2 atoms (line 3)"},
      {head + "Atoms\n\n1 1 2e-4 1500 0 0 0.5 0 0 0\n2 1 2e-4 1500 0 0 0.6 0 1 0\n",
       "bed.data:13: image flags must be 0"},
      {head + "Atoms\n\n1 1 2e-4 1500 0 0 0.5\n2 1 2e-4 1500 0 0\n",
       "bed.data:13: expected 7 fields (atom_style sphere: id type diameter density x y z), got 6"},
      {head + "Atoms\n\n1 3 2e-4 1500 0 0 0.5\n2 1 2e-4 1500 0 0 0.6\n",
       "bed.data:12: column 'type': atom type 3 out of range"},
      {head + "Atoms\n\n1 1 0 1500 0 0 0.5\n2 1 2e-4 1500 0 0 0.6\n",
       "bed.data:12: column 'diameter': radius must be > 0"},
      {head + "Atoms\n\n4 1 2e-4 1500 0 0 0.5\n4 1 2e-4 1500 0 0 0.6\n",
       "bed.data:13: atom id 4 repeated (first on line 12)"},
      {"title\n\n2 atom types\n\nAtoms\n\n1 1 2e-4 1500 0 0 0.5\n",
       "bed.data: LAMMPS data file without an 'N atoms' line in its header"},
  };
  for (const auto& [contents, message] : cases) {
    EXPECT_EQ(read_error_with(contents, {}, "bed.data").rfind(message, 0), 0u)
        << read_error_with(contents, {}, "bed.data") << "\nexpected to start with: " << message;
  }
  EXPECT_EQ(read_error_with(head + "Atoms\n\n1 1 2e-4 1500 0 0 0.5\n2 1 2e-4 1500 0 0 0.6\n",
                            {.dump_step = 1}, "bed.data"),
            "bed.data: bed.dump_step = 1 is set, but this is a LAMMPS data file (snapshots are "
            "in LAMMPS dumps); remove bed.dump_step");
}

TEST(PackingRead, MissingFileIsAnInputError) {
  const testing::ScratchDir dir;
  EXPECT_THROW(read_packing(dir / "absent.csv", kTwoMaterials), InputError);
}

// ---- admissibility in the die ----------------------------------------------------------

/// Reads a CSV and checks it in a die of radius 1 mm, tolerance 1 % of a radius.
std::string check_error(const std::string& contents) {
  const testing::ScratchDir dir;
  const auto file = dir.write("bed.csv", contents);
  const PackingFile read = read_packing_file(file, kTwoMaterials);
  try {
    check_packing_in_die(read.packing, 1e-3, 0.01, "bed.csv", read.lines);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(PackingCheck, TouchingAndSlightlyOverlappingSpheresPass) {
  // Centres 2R apart (touching) and 2R - 0.5 % R apart (within the 1 % tolerance).
  EXPECT_EQ(check_error("x,y,z,r\n0,0,1e-4,1e-4\n0,0,3e-4,1e-4\n0,0,4.995e-4,1e-4\n"), "");
}

TEST(PackingCheck, OverlapBeyondToleranceNamesBothLines) {
  const std::string message =
      check_error("x,y,z,r\n0,0,1e-4,1e-4\n5e-4,0,1e-4,1e-4\n0,0,2.5e-4,1e-4\n");
  EXPECT_NE(message.find("bed.csv:4: particle overlaps line 2 by 0.5 radii"), std::string::npos)
      << message;
  EXPECT_NE(message.find("1 overlapping pair(s) in all"), std::string::npos) << message;
}

TEST(PackingCheck, OverlapOfUnequalSpheresIsMeasuredInTheSmallerRadius) {
  // R = 1e-4 and 2e-5 with centres 1.15e-4 apart: overlap 5e-6 = 0.25 of the smaller.
  const std::string message = check_error("x,y,z,r\n0,0,2e-4,1e-4\n0,0,3.15e-4,2e-5\n");
  EXPECT_NE(message.find("bed.csv:3: particle overlaps line 2 by 0.25 radii"), std::string::npos)
      << message;
}

TEST(PackingCheck, ParticleEscapingTheDieNamesItsLine) {
  const std::string message =
      check_error("x,y,z,r\n0,0,1e-4,1e-4\n9.5e-4,0,1e-4,1e-4\n0,9.2e-4,5e-4,1e-4\n");
  EXPECT_NE(message.find("bed.csv:3: particle outside the die"), std::string::npos) << message;
  EXPECT_NE(message.find("2 particle(s) outside in all"), std::string::npos) << message;
}

TEST(PackingCheck, WithoutLinesParticlesAreNamedByIndex) {
  Packing packing;
  packing.materials = kTwoMaterials;
  packing.positions = Eigen::Matrix3Xd::Zero(3, 2);  // two spheres at the same place
  packing.radii = Eigen::VectorXd::Constant(2, 1e-4);
  packing.material = {0, 0};
  try {
    check_packing_in_die(packing, 1e-3, 0.01, "generated");
    FAIL() << "coincident spheres accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("generated: particle 1: particle overlaps particle 0"),
              std::string::npos)
        << error.what();
  }
}

TEST(PackingCheck, ManyParticlesOnALatticePassAndOneIntruderIsFound) {
  // 20 x 20 x 20 touching spheres (a cell grid that misses neighbours would pass an
  // intruder; an O(N^2) check would still pass, so the intruder's line is checked).
  constexpr int kSide = 20;
  constexpr double kR = 1e-5;
  std::string csv = "x,y,z,r\n";
  for (int i = 0; i < kSide; ++i) {
    for (int j = 0; j < kSide; ++j) {
      for (int k = 0; k < kSide; ++k) {
        csv += std::to_string((2 * i - kSide) * kR) + "," + std::to_string((2 * j - kSide) * kR) +
               "," + std::to_string((2 * k + 1) * kR) + "," + std::to_string(kR) + "\n";
      }
    }
  }
  EXPECT_EQ(check_error(csv), "");
  csv +=
      std::to_string(1.0 * kR) + ",0," + std::to_string(2.0 * kR) + "," + std::to_string(kR) + "\n";
  const std::string message = check_error(csv);
  EXPECT_NE(message.find("bed.csv:8002: particle overlaps"), std::string::npos) << message;
}

TEST(PackingCheck, ParticlesBeyondThePunchesAreRejected) {
  Packing packing;
  packing.materials = kTwoMaterials;
  packing.positions = Eigen::Matrix3Xd::Zero(3, 2);
  packing.positions(2, 0) = 1e-4;
  packing.positions(2, 1) = 9.5e-4;
  packing.radii = Eigen::VectorXd::Constant(2, 1e-4);
  packing.material = {0, 0};
  EXPECT_NO_THROW(check_packing_between_punches(packing, 0.0, 1.05e-3, 0.01, "bed.csv"));
  const std::vector<int> lines = {2, 3};
  try {
    check_packing_between_punches(packing, 0.0, 1e-3, 0.01, "bed.csv", lines);
    FAIL() << "a particle above the upper punch was accepted";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("bed.csv:3: particle outside the punches"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace gcm::io
