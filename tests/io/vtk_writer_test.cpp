#include "gcm/io/vtk_writer.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <regex>
#include <stdexcept>

#include "sample_frame.hpp"
#include "sample_run.hpp"
#include "scratch_dir.hpp"

namespace gcm::io {
namespace {

using testing::kSmallMaterials;
using testing::new_run;
using testing::read_bytes;
using testing::sample_frame;
using testing::ScratchDir;

// An independent reader of what the writer promises: an XML head, then one raw
// appended block in which each array is a UInt64 byte count followed by its values.
class VtkFile {
 public:
  explicit VtkFile(const std::filesystem::path& file) {
    const std::string bytes = read_bytes(file);
    const std::string marker = "<AppendedData encoding=\"raw\">\n   _";
    const std::size_t start = bytes.find(marker);
    if (start == std::string::npos) throw std::runtime_error("no raw AppendedData");
    head_ = bytes.substr(0, start);
    const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
    if (!bytes.ends_with(tail)) throw std::runtime_error("no closing tags after the data");
    data_ = bytes.substr(start + marker.size(), bytes.size() - start - marker.size() - tail.size());
  }

  const std::string& head() const { return head_; }

  /// Attribute `name` of the first element `element` in the head.
  std::string attribute(const std::string& element, const std::string& name) const {
    std::smatch match;
    const std::regex pattern("<" + element + "\\b[^>]*\\b" + name + "=\"([^\"]*)\"");
    if (!std::regex_search(head_, match, pattern)) {
      throw std::runtime_error(element + " has no " + name);
    }
    return match[1];
  }
  int count(const std::string& element, const std::string& name) const {
    return std::stoi(attribute(element, name));
  }

  /// The appended array `name`, checking its declared type.
  template <class T>
  std::vector<T> array(const std::string& name, const std::string& type) const {
    std::smatch match;
    const std::regex pattern("<DataArray type=\"(\\w+)\" Name=\"" + name +
                             "\"[^>]*format=\"appended\" offset=\"(\\d+)\"/>");
    if (!std::regex_search(head_, match, pattern)) throw std::runtime_error("no array " + name);
    EXPECT_EQ(match[1], type) << name;
    const std::size_t offset = std::stoul(match[2]);
    std::uint64_t size = 0;
    if (offset + sizeof size > data_.size()) throw std::runtime_error("offset past the data");
    std::memcpy(&size, data_.data() + offset, sizeof size);
    if (offset + sizeof size + size > data_.size() || size % sizeof(T) != 0) {
      throw std::runtime_error("bad block size of " + name);
    }
    std::vector<T> values(size / sizeof(T));
    if (size > 0) std::memcpy(values.data(), data_.data() + offset + sizeof size, size);
    return values;
  }

  /// The blocks tile the appended data exactly, in the order of the offsets.
  bool blocks_tile_data() const {
    std::vector<std::size_t> offsets;
    const std::regex pattern("offset=\"(\\d+)\"");
    for (auto it = std::sregex_iterator(head_.begin(), head_.end(), pattern);
         it != std::sregex_iterator(); ++it) {
      offsets.push_back(std::stoul((*it)[1]));
    }
    std::size_t position = 0;
    for (const std::size_t offset : offsets) {
      if (offset != position || position + 8 > data_.size()) return false;
      std::uint64_t size = 0;
      std::memcpy(&size, data_.data() + position, sizeof size);
      position += 8 + size;
    }
    return position == data_.size();
  }

 private:
  std::string head_;
  std::string data_;
};

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b,
                      const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[k]), std::bit_cast<std::uint64_t>(b[k]))
        << what << " " << k << ": " << a[k] << " vs " << b[k];
  }
}

/// The shortest text that reads back as `value` (what the writer prints).
std::string shortest(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// "prefix-000012.ext": frame numbering.
std::string numbered(const std::string& prefix, int step, const std::string& extension) {
  std::string digits = std::to_string(step);
  if (digits.size() < 6) digits.insert(0, 6 - digits.size(), '0');
  return prefix + digits + extension;
}

std::vector<double> column_major(const Eigen::Matrix3Xd& matrix) {
  return {matrix.data(), matrix.data() + matrix.size()};
}

// Three spheres with every kind of contact and forces chosen so that each component of
// the expected net forces is a sum of distinct contributions.
Frame hand_made_frame() {
  Frame frame;
  frame.step = 3;
  frame.relative_density = 0.8;
  frame.die = Die{.radius = 5e-4, .z_lower = 0.0, .z_upper = 6e-4};
  frame.law = "hertz";
  frame.converged = true;
  Packing& packing = frame.packing;
  packing.positions.resize(3, 3);
  packing.positions.col(0) << 1e-4, 0.0, 1e-4;
  packing.positions.col(1) << 1e-4, 0.0, 3e-4;       // above sphere 0
  packing.positions.col(2) << 2.8e-4, 2.4e-4, 1e-4;  // beside sphere 0, direction (0.6, 0.8)
  packing.radii = Eigen::VectorXd::Constant(3, 1e-4);
  packing.material = {0, 1, 0};
  ContactSet& contacts = frame.contacts;
  contacts.push_back(0, 1, 1e-7, 0.0, 2.0, 1e-6);
  contacts.push_back(0, 2, 1e-7, 0.0, 3.0, 1e-6);
  contacts.push_back(0, kLowerPunch, 1e-7, 0.0, 5.0, 1e-6);
  contacts.push_back(2, kDieWall, 1e-7, 0.0, 7.0, 1e-6);
  contacts.push_back(1, kUpperPunch, 1e-7, 0.0, 11.0, 1e-6);
  return frame;
}

TEST(VtkWriter, NetForceIsTheSumOfTheContactForces) {
  const Eigen::Matrix3Xd net = contact_net_forces(hand_made_frame());
  const double r2 = std::hypot(2.8e-4, 2.4e-4);
  // Sphere 0: pushed down by 1 (2 N), away from 2 along (-0.6, -0.8) (3 N), up by the
  // lower punch (5 N). Sphere 1: up by 0, down by the upper punch. Sphere 2: away from 0
  // (3 N) and towards the axis by the die wall (7 N).
  const Eigen::Vector3d expected[] = {
      {-0.6 * 3.0, -0.8 * 3.0, -2.0 + 5.0},
      {0.0, 0.0, 2.0 - 11.0},
      {0.6 * 3.0 - 7.0 * 2.8e-4 / r2, 0.8 * 3.0 - 7.0 * 2.4e-4 / r2, 0.0}};
  for (int k = 0; k < 3; ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_NEAR(net(axis, k), expected[k][axis], 1e-12) << "sphere " << k << " axis " << axis;
    }
  }
}

TEST(VtkWriter, ParticlesFileHoldsEverySphereAndItsNetForce) {
  const ScratchDir dir;
  const Frame frame = hand_made_frame();
  write_vtk_frame(dir.path(), frame, kSmallMaterials);
  const VtkFile file(vtk_frame_files(dir.path(), 3).particles);
  EXPECT_TRUE(file.blocks_tile_data());
  EXPECT_EQ(file.attribute("VTKFile", "type"), "UnstructuredGrid");
  EXPECT_EQ(file.attribute("VTKFile", "header_type"), "UInt64");
  EXPECT_EQ(file.attribute("VTKFile", "byte_order"),
            std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian");
  EXPECT_EQ(file.count("Piece", "NumberOfPoints"), 3);
  EXPECT_EQ(file.count("Piece", "NumberOfCells"), 3);

  expect_same_bits(file.array<double>("Points", "Float64"), column_major(frame.packing.positions),
                   "Points");
  expect_same_bits(file.array<double>("radius", "Float64"),
                   {frame.packing.radii.data(), frame.packing.radii.data() + 3}, "radius");
  EXPECT_EQ(file.array<std::int32_t>("material", "Int32"), (std::vector<std::int32_t>{0, 1, 0}));
  EXPECT_EQ(file.array<std::int32_t>("id", "Int32"), (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(file.array<std::int32_t>("coordination", "Int32"),
            (std::vector<std::int32_t>{2, 1, 1}));
  EXPECT_EQ(file.array<std::int32_t>("wall_contacts", "Int32"),
            (std::vector<std::int32_t>{1, 1, 1}));
  expect_same_bits(file.array<double>("net_force", "Float64"),
                   column_major(contact_net_forces(frame)), "net_force");
  EXPECT_EQ(file.array<double>("net_force", "Float64")[2], 3.0);  // sphere 0, z: -2 + 5

  EXPECT_EQ(file.array<std::int32_t>("connectivity", "Int32"),
            (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(file.array<std::int32_t>("offsets", "Int32"), (std::vector<std::int32_t>{1, 2, 3}));
  EXPECT_EQ(file.array<std::uint8_t>("types", "UInt8"), (std::vector<std::uint8_t>{1, 1, 1}));

  EXPECT_NE(file.head().find("Name=\"relative_density\" NumberOfTuples=\"1\" "
                             "format=\"ascii\">0.8</DataArray>"),
            std::string::npos);
  EXPECT_NE(file.head().find("Name=\"young_modulus\" NumberOfTuples=\"2\" "
                             "format=\"ascii\">7000000000 3000000000</DataArray>"),
            std::string::npos);
}

TEST(VtkWriter, ContactsAreLinesBetweenCentresOrToTheWall) {
  const ScratchDir dir;
  const Frame frame = sample_frame(12, 5);
  write_vtk_frame(dir.path(), frame, kSmallMaterials);
  const VtkFile file(vtk_frame_files(dir.path(), 12).contacts);
  EXPECT_TRUE(file.blocks_tile_data());
  // 5 centres and one foot per wall contact (3 of the 5 contacts).
  EXPECT_EQ(file.count("Piece", "NumberOfPoints"), 8);
  EXPECT_EQ(file.count("Piece", "NumberOfCells"), 5);
  EXPECT_EQ(file.array<std::int32_t>("connectivity", "Int32"),
            (std::vector<std::int32_t>{0, 1, 1, 2, 0, 5, 2, 6, 4, 7}));
  EXPECT_EQ(file.array<std::int32_t>("offsets", "Int32"),
            (std::vector<std::int32_t>{2, 4, 6, 8, 10}));
  EXPECT_EQ(file.array<std::uint8_t>("types", "UInt8"), std::vector<std::uint8_t>(5, 3));
  EXPECT_EQ(file.array<std::int32_t>("kind", "Int32"), (std::vector<std::int32_t>{0, 0, 1, 2, 3}));
  EXPECT_EQ(file.array<std::int32_t>("i", "Int32"), frame.contacts.i);
  EXPECT_EQ(file.array<std::int32_t>("j", "Int32"), frame.contacts.j);
  expect_same_bits(file.array<double>("force", "Float64"), frame.contacts.force, "force");
  expect_same_bits(file.array<double>("overlap", "Float64"), frame.contacts.overlap, "overlap");
  expect_same_bits(file.array<double>("nonlocal", "Float64"), frame.contacts.nonlocal, "nonlocal");
  expect_same_bits(file.array<double>("radius", "Float64"), frame.contacts.radius, "radius");

  const double mean = (0.25 + 1.0 / 3.0) / 2.0;
  const std::vector<double> ratio = file.array<double>("force_ratio", "Float64");
  ASSERT_EQ(ratio.size(), 5u);
  for (int c = 0; c < 5; ++c) EXPECT_DOUBLE_EQ(ratio[c], frame.contacts.force[c] / mean);

  const std::vector<double> points = file.array<double>("Points", "Float64");
  ASSERT_EQ(points.size(), 24u);
  const auto point = [&](int k) {
    return Eigen::Vector3d(points[3 * k], points[3 * k + 1], points[3 * k + 2]);
  };
  const Eigen::Matrix3Xd& x = frame.packing.positions;
  for (int k = 0; k < 5; ++k) EXPECT_EQ(point(k), Eigen::Vector3d(x.col(k)));
  EXPECT_EQ(point(5), Eigen::Vector3d(x(0, 0), x(1, 0), frame.die.z_lower));
  EXPECT_EQ(point(6), Eigen::Vector3d(x(0, 2), x(1, 2), frame.die.z_upper));
  // The die-wall foot: on the cylinder, at the sphere's height, in its azimuth.
  EXPECT_NEAR(std::hypot(point(7).x(), point(7).y()), frame.die.radius, 1e-15);
  EXPECT_EQ(point(7).z(), x(2, 4));
  EXPECT_NEAR(point(7).x() * x(1, 4) - point(7).y() * x(0, 4), 0.0, 1e-20);
  EXPECT_GT(point(7).x() * x(0, 4) + point(7).y() * x(1, 4), 0.0);
}

TEST(VtkWriter, WallsArePunchDiscsAndTheDieCylinderFacingOut) {
  const ScratchDir dir;
  const Frame frame = sample_frame(12, 5);
  write_vtk_frame(dir.path(), frame, kSmallMaterials);
  const VtkFile file(vtk_frame_files(dir.path(), 12).walls);
  EXPECT_TRUE(file.blocks_tile_data());
  EXPECT_EQ(file.attribute("VTKFile", "type"), "PolyData");
  EXPECT_EQ(file.count("Piece", "NumberOfPoints"), 2 * kWallSegments);
  EXPECT_EQ(file.count("Piece", "NumberOfPolys"), 2 + kWallSegments);

  const std::vector<double> points = file.array<double>("Points", "Float64");
  const std::vector<std::int32_t> connectivity = file.array<std::int32_t>("connectivity", "Int32");
  const std::vector<std::int32_t> offsets = file.array<std::int32_t>("offsets", "Int32");
  const std::vector<std::int32_t> kind = file.array<std::int32_t>("kind", "Int32");
  const std::vector<double> wall_force = file.array<double>("wall_force", "Float64");
  ASSERT_EQ(offsets.size(), static_cast<std::size_t>(2 + kWallSegments));
  ASSERT_EQ(static_cast<std::size_t>(offsets.back()), connectivity.size());
  const WallForces forces = wall_forces(frame.contacts);
  const Eigen::Vector3d centre(0.0, 0.0, 0.5 * (frame.die.z_lower + frame.die.z_upper));
  int begin = 0;
  for (std::size_t cell = 0; cell < offsets.size(); ++cell) {
    // Newell's normal of the polygon, and its centroid.
    Eigen::Vector3d normal = Eigen::Vector3d::Zero(), centroid = Eigen::Vector3d::Zero();
    const int end = offsets[cell];
    for (int v = begin; v < end; ++v) {
      const int a = connectivity[v];
      const int b = connectivity[v + 1 < end ? v + 1 : begin];
      const Eigen::Vector3d pa(points[3 * a], points[3 * a + 1], points[3 * a + 2]);
      const Eigen::Vector3d pb(points[3 * b], points[3 * b + 1], points[3 * b + 2]);
      EXPECT_NEAR(std::hypot(pa.x(), pa.y()), frame.die.radius, 1e-15);
      normal += pa.cross(pb);
      centroid += pa / (end - begin);
    }
    EXPECT_GT(normal.dot(centroid - centre), 0.0) << "cell " << cell << " faces inwards";
    const double expected = kind[cell] == kVtkLowerPunchContact   ? forces.lower_punch
                            : kind[cell] == kVtkUpperPunchContact ? forces.upper_punch
                                                                  : forces.die_wall;
    EXPECT_EQ(wall_force[cell], expected);
    begin = end;
  }
  EXPECT_EQ(kind[0], kVtkLowerPunchContact);
  EXPECT_EQ(kind[1], kVtkUpperPunchContact);
  EXPECT_EQ(kind.back(), kVtkDieWallContact);
  for (int s = 0; s < kWallSegments; ++s) {
    EXPECT_EQ(points[3 * s + 2], frame.die.z_lower);
    EXPECT_EQ(points[3 * (kWallSegments + s) + 2], frame.die.z_upper);
  }
}

TEST(VtkWriter, EmptyFrameGivesEmptyButValidFiles) {
  const ScratchDir dir;
  Frame frame = sample_frame(0, 0);
  frame.residual = std::numeric_limits<double>::infinity();  // no contact force to scale by
  write_vtk_frame(dir.path(), frame, kSmallMaterials);
  const VtkFrameFiles files = vtk_frame_files(dir.path(), 0);
  for (const auto& path : {files.particles, files.contacts}) {
    const VtkFile file(path);
    EXPECT_TRUE(file.blocks_tile_data()) << path;
    EXPECT_EQ(file.count("Piece", "NumberOfPoints"), 0) << path;
    EXPECT_EQ(file.count("Piece", "NumberOfCells"), 0) << path;
    EXPECT_TRUE(file.array<double>("Points", "Float64").empty()) << path;
  }
  EXPECT_NE(VtkFile(files.contacts)
                .head()
                .find("Name=\"mean_pair_force\" NumberOfTuples=\"1\" format=\"ascii\">0<"),
            std::string::npos);
  // VTK's ASCII parser cannot read "inf": the residual is left out instead.
  EXPECT_EQ(VtkFile(files.particles).head().find("Name=\"residual\""), std::string::npos);
  EXPECT_NE(VtkFile(files.particles).head().find("Name=\"converged\""), std::string::npos);
}

TEST(VtkWriter, RejectsAnInconsistentFrameBeforeWritingAnything) {
  const ScratchDir dir;
  Frame frame = sample_frame(12, 5);
  EXPECT_THROW(write_vtk_frame(dir.path(), frame, {kSmallMaterials[0]}), std::invalid_argument);
  frame.contacts.j[0] = 7;  // beyond the 5 particles
  EXPECT_THROW(write_vtk_frame(dir.path(), frame, kSmallMaterials), std::invalid_argument);
  frame.contacts.j[0] = -4;  // no such wall
  EXPECT_THROW(write_vtk_frame(dir.path(), frame, kSmallMaterials), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(vtk_dir(dir.path())));
}

TEST(VtkWriter, SeriesListsEveryExportedStepInOrderWithItsDensity) {
  const ScratchDir dir;
  std::vector<FrameRecord> records;
  for (const int step : {7, 0, 3, 5}) {
    const Frame frame = sample_frame(step, 5);
    if (step != 5) write_vtk_frame(dir.path(), frame, kSmallMaterials);  // 5: never exported
    records.push_back({.step = step, .relative_density = frame.relative_density});
  }
  EXPECT_EQ(write_vtk_series(dir.path(), records), 3);
  for (const auto& [series, prefix, extension] : {std::tuple{"particles.pvd", "particles-", ".vtu"},
                                                  std::tuple{"contacts.pvd", "contacts-", ".vtu"},
                                                  std::tuple{"walls.pvd", "walls-", ".vtp"}}) {
    const std::string text = read_bytes(vtk_dir(dir.path()) / series);
    EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
    const std::regex pattern(
        "<DataSet timestep=\"(\\d+)\" group=\"\" part=\"0\" file=\"([^\"]+)\"/>");
    std::vector<int> steps;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), pattern);
         it != std::sregex_iterator(); ++it) {
      const int step = std::stoi((*it)[1]);
      steps.push_back(step);
      EXPECT_EQ((*it)[2], numbered(prefix, step, extension));
      EXPECT_TRUE(std::filesystem::exists(vtk_dir(dir.path()) / std::string((*it)[2])));
      EXPECT_NE(text.find("<!-- step " + std::to_string(step) + ": relative density " +
                          shortest(sample_frame(step, 5).relative_density) + " -->"),
                std::string::npos);
    }
    EXPECT_EQ(steps, (std::vector<int>{0, 3, 7})) << series;
  }
  for (const auto& entry : std::filesystem::directory_iterator(vtk_dir(dir.path()))) {
    EXPECT_NE(entry.path().extension(), ".tmp") << entry.path();
  }
}

TEST(VtkWriter, AppendAfterCommitListsEveryCommittedFrame) {
  const ScratchDir dir;
  RunDirectory run = new_run(dir / "run");
  for (const int step : {0, 1, 2}) {
    const Frame frame = sample_frame(step, 5);
    run.commit_frame(frame, {});
    append_vtk_frame(run, frame, kSmallMaterials);
  }
  const std::string text = read_bytes(vtk_dir(dir / "run") / "contacts.pvd");
  for (const int step : {0, 1, 2}) {
    EXPECT_NE(text.find("timestep=\"" + std::to_string(step) + "\" group=\"\" part=\"0\" file=\"" +
                        numbered("contacts-", step, ".vtu") + "\""),
              std::string::npos)
        << text;
  }
}

}  // namespace
}  // namespace gcm::io
