#include "gcm/io/frame_io.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <random>
#include <thread>

#include "gcm/core/error.hpp"
#include "sample_frame.hpp"
#include "scratch_dir.hpp"

namespace gcm::io {
namespace {

using testing::sample_frame;
using testing::ScratchDir;

/// Bit-for-bit equality (EXPECT_EQ on doubles would let -0.0 == 0.0 pass).
void expect_same_bits(double a, double b, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << what << ": " << a << " vs " << b;
}

void expect_same_frame(const Frame& a, const Frame& b) {
  EXPECT_EQ(a.step, b.step);
  expect_same_bits(a.relative_density, b.relative_density, "relative_density");
  expect_same_bits(a.die.radius, b.die.radius, "die_radius");
  expect_same_bits(a.die.z_lower, b.die.z_lower, "z_lower");
  expect_same_bits(a.die.z_upper, b.die.z_upper, "z_upper");
  EXPECT_EQ(a.law, b.law);
  expect_same_bits(a.residual, b.residual, "residual");
  EXPECT_EQ(a.converged, b.converged);
  ASSERT_EQ(a.packing.size(), b.packing.size());
  for (int k = 0; k < a.packing.size(); ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      expect_same_bits(a.packing.positions(axis, k), b.packing.positions(axis, k),
                       "position " + std::to_string(k));
    }
    expect_same_bits(a.packing.radii[k], b.packing.radii[k], "radius " + std::to_string(k));
  }
  EXPECT_EQ(a.packing.material, b.packing.material);
  EXPECT_EQ(a.contacts.i, b.contacts.i);
  EXPECT_EQ(a.contacts.j, b.contacts.j);
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t c = 0; c < a.contacts.i.size(); ++c) {
    expect_same_bits(a.contacts.overlap[c], b.contacts.overlap[c], "overlap");
    expect_same_bits(a.contacts.nonlocal[c], b.contacts.nonlocal[c], "nonlocal");
    expect_same_bits(a.contacts.force[c], b.contacts.force[c], "force");
    expect_same_bits(a.contacts.radius[c], b.contacts.radius[c], "contact radius");
  }
}

std::string read_error(const std::filesystem::path& file) {
  try {
    read_frame(file);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// Edits a written frame with the HDF5 C API, to produce files gcm would never write.
class Hdf5Editor {
 public:
  explicit Hdf5Editor(const std::filesystem::path& file)
      : file_(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)) {
    EXPECT_GE(file_, 0);
  }
  ~Hdf5Editor() { H5Fclose(file_); }
  Hdf5Editor(const Hdf5Editor&) = delete;
  Hdf5Editor& operator=(const Hdf5Editor&) = delete;

  void set_int_attribute(const char* name, int value) {
    H5Adelete(file_, name);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attribute = H5Acreate2(file_, name, H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(attribute, H5T_NATIVE_INT, &value), 0);
    H5Aclose(attribute);
    H5Sclose(space);
  }
  void set_string_attribute(const char* name, const std::string& value) {
    H5Adelete(file_, name);
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size() + 1);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t attribute = H5Acreate2(file_, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Awrite(attribute, type, value.c_str()), 0);
    H5Aclose(attribute);
    H5Sclose(space);
    H5Tclose(type);
  }
  void remove(const char* path) { EXPECT_GE(H5Ldelete(file_, path, H5P_DEFAULT), 0); }
  void remove_attribute(const char* name) { EXPECT_GE(H5Adelete(file_, name), 0); }
  void replace_doubles(const char* path, const std::vector<double>& values) {
    remove(path);
    const hsize_t size = values.size();
    const hid_t space = H5Screate_simple(1, &size, nullptr);
    const hid_t set =
        H5Dcreate2(file_, path, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    EXPECT_GE(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    H5Dclose(set);
    H5Sclose(space);
  }

 private:
  hid_t file_;
};

TEST(FrameFile, RoundTripIsBitExact) {
  const ScratchDir dir;
  Frame frame = sample_frame();
  frame.packing.positions(0, 1) = -0.0;
  frame.packing.positions(1, 2) = 4.9e-324;  // the smallest subnormal
  const auto file = dir / "frame-000012.h5";
  write_frame(file, frame);
  Frame again = read_frame(file);
  expect_same_frame(frame, again);
  EXPECT_TRUE(again.packing.materials.empty()) << "materials live in run.json, not in frames";
}

// The same frame gives the same bytes whenever it is written: run.json's checksums then
// identify a frame's content, and runs with the same config and seed have the same
// checksums. HDF5 stores object modification times, in whole seconds, unless told not
// to, so the second write comes in a later second than the first.
TEST(FrameFile, SameFrameWrittenLaterGivesTheSameBytes) {
  const ScratchDir dir;
  const Frame frame = sample_frame();
  write_frame(dir / "first.h5", frame);
  const std::time_t written = std::time(nullptr);
  while (std::time(nullptr) <= written) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  write_frame(dir / "second.h5", frame);
  const std::string first = testing::read_bytes(dir / "first.h5");
  ASSERT_FALSE(first.empty());
  EXPECT_TRUE(first == testing::read_bytes(dir / "second.h5")) << "the files differ";
  EXPECT_EQ(file_checksum(dir / "first.h5"), file_checksum(dir / "second.h5"));
  // The file read back and written again is the same file, too.
  write_frame(dir / "again.h5", read_frame(dir / "first.h5"));
  EXPECT_TRUE(first == testing::read_bytes(dir / "again.h5")) << "the rewritten file differs";
}

TEST(FrameFile, EmptyContactsAndEmptyPackingRoundTrip) {
  const ScratchDir dir;
  Frame loose = sample_frame(0, 2);  // fewer than 3 particles: no contacts
  ASSERT_EQ(loose.contacts.size(), 0);
  loose.converged = false;
  loose.law = "hertz";
  write_frame(dir / "loose.h5", loose);
  expect_same_frame(loose, read_frame(dir / "loose.h5"));

  const Frame empty = sample_frame(0, 0);
  write_frame(dir / "empty.h5", empty);
  expect_same_frame(empty, read_frame(dir / "empty.h5"));
}

TEST(FrameFile, LayoutIsTheOneOfTheDesign) {
  const ScratchDir dir;
  const Frame frame = sample_frame();
  const auto file = dir / "frame.h5";
  write_frame(file, frame);
  const hid_t h5 = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(h5, 0);
  for (const char* name : {"format", "format_version", "step", "relative_density", "z_lower",
                           "z_upper", "die_radius", "law", "residual", "converged"}) {
    EXPECT_GT(H5Aexists(h5, name), 0) << "root attribute " << name;
  }
  const auto expect_dataset = [&](const char* path, hid_t type, std::vector<hsize_t> shape) {
    const hid_t set = H5Dopen2(h5, path, H5P_DEFAULT);
    ASSERT_GE(set, 0) << path;
    const hid_t stored = H5Dget_type(set);
    EXPECT_GT(H5Tequal(stored, type), 0) << path << ": wrong type";
    const hid_t space = H5Dget_space(set);
    std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    EXPECT_EQ(dims, shape) << path;
    H5Sclose(space);
    H5Tclose(stored);
    H5Dclose(set);
  };
  const hsize_t n = 5;
  const hsize_t m = 5;
  expect_dataset("particles/position", H5T_IEEE_F64LE, {n, 3});
  expect_dataset("particles/radius", H5T_IEEE_F64LE, {n});
  expect_dataset("particles/material", H5T_STD_I32LE, {n});
  expect_dataset("contacts/i", H5T_STD_I32LE, {m});
  expect_dataset("contacts/j", H5T_STD_I32LE, {m});
  for (const char* name :
       {"contacts/overlap", "contacts/nonlocal", "contacts/force", "contacts/radius"}) {
    expect_dataset(name, H5T_IEEE_F64LE, {m});
  }
  // Row k of particles/position is particle k (not a transposed 3 x N block).
  const hid_t set = H5Dopen2(h5, "particles/position", H5P_DEFAULT);
  std::vector<double> rows(3 * n);
  ASSERT_GE(H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rows.data()), 0);
  EXPECT_EQ(rows[3 * 2 + 2], frame.packing.positions(2, 2));
  EXPECT_EQ(rows[3 * 4 + 0], frame.packing.positions(0, 4));
  H5Dclose(set);
  H5Fclose(h5);
}

TEST(FrameFile, TruncatedFileIsAnInputErrorAtEverySize) {
  const ScratchDir dir;
  const auto file = dir / "frame.h5";
  write_frame(file, sample_frame(3, 200));
  const std::string bytes = testing::read_bytes(file);
  ASSERT_GT(bytes.size(), 2000u);
  std::vector<std::size_t> sizes = {0, 1, 7, 8, 9, 64, 95, 96, 97, 512, 1024, 2048};
  constexpr int kSamples = 40;
  for (int k = 1; k < kSamples; ++k) sizes.push_back(bytes.size() * k / kSamples);
  sizes.push_back(bytes.size() - 1);
  for (const std::size_t size : sizes) {
    const auto cut = dir.write("cut.h5", bytes.substr(0, size));
    const std::string message = read_error(cut);
    EXPECT_FALSE(message.empty()) << "a file cut to " << size << " of " << bytes.size()
                                  << " bytes was read";
    EXPECT_TRUE(message.starts_with(cut.string() + ": ")) << message;
  }
}

TEST(FrameFile, GarbageIsAnInputError) {
  const ScratchDir dir;
  std::mt19937 random(42);
  std::string noise(4096, '\0');
  for (char& c : noise) c = static_cast<char>(random() & 0xff);
  const std::string signature = "\x89HDF\r\n\x1a\n";
  for (const auto& [name, contents] :
       std::vector<std::pair<std::string, std::string>>{{"noise.h5", noise},
                                                        {"text.h5", "x,y,z,r\n0,0,0,1\n"},
                                                        {"empty.h5", ""},
                                                        {"signature.h5", signature + noise}}) {
    const std::string message = read_error(dir.write(name, contents));
    EXPECT_NE(message.find(name), std::string::npos) << name << ": " << message;
  }
  EXPECT_NE(read_error(dir / "absent.h5").find("no such frame file"), std::string::npos);
}

TEST(FrameFile, OtherFormatOrVersionIsRefused) {
  const ScratchDir dir;
  const auto file = dir / "frame.h5";
  write_frame(file, sample_frame());
  Hdf5Editor(file).set_string_attribute("format", "gcm-run");
  EXPECT_NE(read_error(file).find("attribute 'format': expected 'gcm-frame', got 'gcm-run'"),
            std::string::npos)
      << read_error(file);

  write_frame(file, sample_frame());
  Hdf5Editor(file).set_int_attribute("format_version", 2);
  EXPECT_NE(read_error(file).find("format_version 2 is not supported (this gcm reads version 1)"),
            std::string::npos)
      << read_error(file);
}

TEST(FrameFile, MissingMistypedOrMisshapenDataNameTheDataset) {
  const ScratchDir dir;
  const auto file = dir / "frame.h5";
  write_frame(file, sample_frame());
  Hdf5Editor(file).remove("contacts/force");
  EXPECT_NE(read_error(file).find("dataset contacts/force: missing"), std::string::npos)
      << read_error(file);

  write_frame(file, sample_frame());
  Hdf5Editor(file).replace_doubles("particles/material", {0, 1, 0, 1, 0});
  EXPECT_NE(read_error(file).find("dataset particles/material: must hold integers"),
            std::string::npos)
      << read_error(file);

  write_frame(file, sample_frame());
  Hdf5Editor(file).replace_doubles("contacts/overlap", {1e-7, 1e-7});
  EXPECT_NE(read_error(file).find("dataset contacts/overlap: expected shape [5], got [2]"),
            std::string::npos)
      << read_error(file);

  write_frame(file, sample_frame());
  Hdf5Editor(file).remove_attribute("converged");
  EXPECT_NE(read_error(file).find("attribute 'converged': missing"), std::string::npos)
      << read_error(file);
}

TEST(FrameFile, InvalidValuesAreRefusedByReaderAndWriter) {
  const ScratchDir dir;
  const auto file = dir / "frame.h5";
  write_frame(file, sample_frame());
  Hdf5Editor(file).replace_doubles("particles/radius", {1e-4, 1e-4, -1e-4, 1e-4, 1e-4});
  EXPECT_NE(read_error(file).find("dataset particles/radius: entry 2: must be finite and > 0"),
            std::string::npos)
      << read_error(file);

  write_frame(file, sample_frame());
  Hdf5Editor(file).replace_doubles("contacts/force", {0.1, 0.1, std::nan(""), 0.1, 0.1});
  EXPECT_NE(read_error(file).find("dataset contacts/force: entry 2"), std::string::npos)
      << read_error(file);

  Frame bad = sample_frame();
  bad.contacts.j[0] = 0;  // a pair must have j > i
  EXPECT_THROW(write_frame(dir / "bad.h5", bad), std::invalid_argument);
  bad = sample_frame();
  bad.packing.positions(1, 3) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_frame(dir / "bad.h5", bad), std::invalid_argument);
  bad = sample_frame();
  bad.contacts.force.pop_back();
  EXPECT_THROW(write_frame(dir / "bad.h5", bad), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.h5"));
}

TEST(FrameFile, SuccessfulWriteLeavesNoTemporaryFile) {
  const ScratchDir dir;
  write_frame(dir / "frame.h5", sample_frame());
  EXPECT_TRUE(std::filesystem::exists(dir / "frame.h5"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frame.h5.tmp"));
}

TEST(FrameFile, FailedWriteThrowsIoErrorAndKeepsThePreviousFile) {
  const ScratchDir dir;
  const auto file = dir / "frame.h5";
  write_frame(file, sample_frame(1));
  const std::string before = testing::read_bytes(file);
  // The temporary name is taken by a directory: the write cannot even start.
  std::filesystem::create_directory(dir / "frame.h5.tmp");
  EXPECT_THROW(write_frame(file, sample_frame(2)), IoError);
  EXPECT_EQ(testing::read_bytes(file), before);
  EXPECT_EQ(read_frame(file).step, 1);
  // No directory at all.
  EXPECT_THROW(write_frame(dir / "absent" / "frame.h5", sample_frame(2)), IoError);
}

TEST(FrameFile, ReadOnlyDirectoryThrowsIoErrorAndKeepsThePreviousFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  const ScratchDir dir;
  const auto sub = dir / "frames";
  std::filesystem::create_directory(sub);
  const auto file = sub / "frame.h5";
  write_frame(file, sample_frame(1));
  std::filesystem::permissions(
      sub, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  EXPECT_THROW(write_frame(file, sample_frame(2)), IoError);
  std::filesystem::permissions(sub, std::filesystem::perms::owner_all);
  EXPECT_EQ(read_frame(file).step, 1);
}

TEST(FrameFile, ThreadsMayWriteAndReadAtOnce) {
  const ScratchDir dir;
  constexpr int kThreads = 4;
  constexpr int kFramesEach = 5;
  std::vector<std::thread> threads;
  std::vector<int> good(kThreads, 0);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int k = 0; k < kFramesEach; ++k) {
        const int step = t * 100 + k;
        const auto file = dir / ("frame-" + std::to_string(step) + ".h5");
        write_frame(file, sample_frame(step, 50));
        if (read_frame(file).step == step) ++good[static_cast<std::size_t>(t)];
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(good[static_cast<std::size_t>(t)], kFramesEach);
}

TEST(FrameChecksum, IsTheSha256OfTheBytes) {
  const ScratchDir dir;
  // FIPS 180-2 test vectors.
  EXPECT_EQ(file_checksum(dir.write("abc", "abc")),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(file_checksum(dir.write("empty", "")),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // Beyond one 1 MiB block, so that the block loop is exercised: a million 'a'.
  EXPECT_EQ(file_checksum(dir.write("million", std::string(1000000, 'a'))),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  EXPECT_EQ(file_checksum(dir.write("two-blocks", std::string(3 << 20, 'a'))).size(), 64u);
  EXPECT_THROW(file_checksum(dir / "absent"), IoError);
}

TEST(FrameChecksum, ChangesWhenOneByteChanges) {
  const ScratchDir dir;
  const auto file = dir / "frame.h5";
  write_frame(file, sample_frame());
  const std::string original = file_checksum(file);
  std::string bytes = testing::read_bytes(file);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x01);
  EXPECT_NE(file_checksum(dir.write("flipped.h5", bytes)), original);
}

}  // namespace
}  // namespace gcm::io
