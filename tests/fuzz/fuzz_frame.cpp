// Fuzzes io::read_frame, structure-aware: the input does not become the file's bytes but
// drives an HDF5 writer (the HDF5 C API, so the file is always well-formed HDF5) that
// starts from a valid frame and then omits, retypes, reshapes or refills any attribute
// or dataset: wrong type classes, float32 and int8 in place of float64 and int32,
// variable-length strings, wrong ranks and lengths, NaN, Inf, -0, huge and negative
// values, indices out of range. This exercises io's own validation, which a byte-level
// fuzzer barely reaches: mutated bytes mostly break HDF5's structure, and libhdf5 1.10.8
// has memory-safety bugs of its own on corrupt files (see fuzz_frame_bytes.cpp).
//
// Any outcome but a frame or an InputError is a finding. An accepted frame must be valid
// (frame_io.hpp) and survive write_frame and read_frame bit for bit.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "fuzz_input_file.hpp"
#include "gcm/core/error.hpp"
#include "gcm/io/frame_io.hpp"

namespace {

double fuzzed_double(FuzzedDataProvider& in) {
  constexpr double kSpecial[] = {0.0,
                                 -0.0,
                                 1.25e-4,
                                 -1.25e-4,
                                 1.0,
                                 -1.0,
                                 5e-3,
                                 std::numeric_limits<double>::quiet_NaN(),
                                 std::numeric_limits<double>::infinity(),
                                 -std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::max(),
                                 std::numeric_limits<double>::denorm_min(),
                                 std::numeric_limits<double>::lowest()};
  switch (in.ConsumeIntegralInRange<int>(0, 3)) {
    case 0:
      return kSpecial[in.ConsumeIntegralInRange<std::size_t>(0, std::size(kSpecial) - 1)];
    case 1:
      return std::bit_cast<double>(in.ConsumeIntegral<std::uint64_t>());
    default:
      return in.ConsumeFloatingPointInRange<double>(-1e-2, 1e-2);
  }
}

std::int64_t fuzzed_integer(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange<int>(0, 2)) {
    case 0:
      return in.ConsumeIntegralInRange<std::int64_t>(-4, 70);
    case 1:
      return in.ConsumeIntegral<std::int64_t>();
    default:
      return in.ConsumeIntegralInRange<std::int64_t>(std::numeric_limits<std::int32_t>::min(),
                                                     std::numeric_limits<std::int32_t>::max());
  }
}

/// How one attribute or dataset is written.
enum class Form { valid, missing, other_class, narrow, wrong_shape, variable_string };

Form fuzzed_form(FuzzedDataProvider& in) {
  // Mostly valid, so that inputs get past the first checks.
  const int pick = in.ConsumeIntegralInRange<int>(0, 15);
  return pick < 10 ? Form::valid : static_cast<Form>(pick - 9 > 5 ? 5 : pick - 9);
}

class Writer {
 public:
  Writer(hid_t file, FuzzedDataProvider& in) : file_(file), in_(in) {}

  void number_attribute(const char* name, double value) {
    const Form form = fuzzed_form(in_);
    if (form == Form::missing) return;
    if (form == Form::other_class) return int_attribute_raw(name, static_cast<std::int64_t>(1));
    if (form == Form::variable_string) return string_attribute_raw(name, "1.0", true);
    hsize_t two = 2;
    const hid_t space =
        form == Form::wrong_shape ? H5Screate_simple(1, &two, nullptr) : H5Screate(H5S_SCALAR);
    const hid_t type = form == Form::narrow ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
    const double values[2] = {value, value};
    write_attribute(name, type, H5T_NATIVE_DOUBLE, space, values);
  }

  void int_attribute(const char* name, std::int64_t value) {
    const Form form = fuzzed_form(in_);
    if (form == Form::missing) return;
    if (form == Form::other_class) return number_attribute_raw(name, static_cast<double>(value));
    if (form == Form::variable_string) return string_attribute_raw(name, "1", true);
    if (form == Form::wrong_shape) {
      hsize_t two = 2;
      const std::int64_t values[2] = {value, value};
      return write_attribute(name, H5T_STD_I64LE, H5T_NATIVE_INT64,
                             H5Screate_simple(1, &two, nullptr), values);
    }
    const hid_t type = form == Form::narrow ? H5T_STD_U8LE : H5T_STD_I64LE;
    write_attribute(name, type, H5T_NATIVE_INT64, H5Screate(H5S_SCALAR), &value);
  }

  void string_attribute(const char* name, const std::string& value) {
    const Form form = fuzzed_form(in_);
    if (form == Form::missing) return;
    if (form == Form::other_class) return int_attribute_raw(name, 7);
    string_attribute_raw(name, value, form == Form::variable_string);
  }

  /// A dataset of `count` rows of `columns` values; values come from the input.
  void float_dataset(hid_t group, const char* name, hsize_t count, hsize_t columns) {
    const Form form = fuzzed_form(in_);
    if (form == Form::missing) return;
    const bool integers = form == Form::other_class;
    std::vector<hsize_t> dims{count};
    if (columns > 1) dims.push_back(columns);
    if (form == Form::wrong_shape) dims[0] = in_.ConsumeIntegralInRange<hsize_t>(0, count + 2);
    if (form == Form::wrong_shape && in_.ConsumeBool()) dims.push_back(1);
    hsize_t elements = 1;
    for (const hsize_t dim : dims) elements *= dim;
    std::vector<double> values(elements);
    for (double& value : values) value = fuzzed_double(in_);
    const hid_t type = integers               ? H5T_STD_I32LE
                       : form == Form::narrow ? H5T_IEEE_F32LE
                                              : H5T_IEEE_F64LE;
    std::vector<std::int32_t> rounded;
    const void* data = values.data();
    hid_t memory = H5T_NATIVE_DOUBLE;
    if (integers) {
      for (const double value : values) {
        rounded.push_back(std::isfinite(value) ? static_cast<std::int32_t>(std::fmod(value, 1e9))
                                               : 0);
      }
      data = rounded.data();
      memory = H5T_NATIVE_INT32;
    }
    write_dataset(group, name, type, memory, dims, data);
  }

  void int_dataset(hid_t group, const char* name, hsize_t count) {
    const Form form = fuzzed_form(in_);
    if (form == Form::missing) return;
    std::vector<hsize_t> dims{count};
    if (form == Form::wrong_shape) dims[0] = in_.ConsumeIntegralInRange<hsize_t>(0, count + 2);
    std::vector<std::int64_t> values(dims[0]);
    for (std::int64_t& value : values) value = fuzzed_integer(in_);
    if (form == Form::other_class) {
      std::vector<double> as_doubles(values.begin(), values.end());
      return write_dataset(group, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, as_doubles.data());
    }
    const hid_t type = form == Form::narrow ? H5T_STD_I8LE : H5T_STD_I64LE;
    write_dataset(group, name, type, H5T_NATIVE_INT64, dims, values.data());
  }

 private:
  void number_attribute_raw(const char* name, double value) {
    write_attribute(name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, H5Screate(H5S_SCALAR), &value);
  }
  void int_attribute_raw(const char* name, std::int64_t value) {
    write_attribute(name, H5T_STD_I64LE, H5T_NATIVE_INT64, H5Screate(H5S_SCALAR), &value);
  }
  void string_attribute_raw(const char* name, const std::string& value, bool variable) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    if (variable) {
      H5Tset_size(type, H5T_VARIABLE);
      const char* text = value.c_str();
      write_attribute(name, type, type, H5Screate(H5S_SCALAR), &text);
    } else {
      H5Tset_size(type, value.size() + 1);
      write_attribute(name, type, type, H5Screate(H5S_SCALAR), value.c_str());
    }
    H5Tclose(type);
  }
  void write_attribute(const char* name, hid_t type, hid_t memory, hid_t space, const void* value) {
    const hid_t attribute = H5Acreate2(file_, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    if (attribute >= 0) {
      H5Awrite(attribute, memory, value);
      H5Aclose(attribute);
    }
    H5Sclose(space);
  }
  static void write_dataset(hid_t group, const char* name, hid_t type, hid_t memory,
                            const std::vector<hsize_t>& dims, const void* data) {
    const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
    const hid_t set = H5Dcreate2(group, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    hsize_t elements = 1;
    for (const hsize_t dim : dims) elements *= dim;
    if (set >= 0 && elements > 0) H5Dwrite(set, memory, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    if (set >= 0) H5Dclose(set);
    H5Sclose(space);
  }

  hid_t file_;
  FuzzedDataProvider& in_;
};

void write_fuzzed_frame(const std::filesystem::path& path, FuzzedDataProvider& in) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) __builtin_trap();
  Writer writer(file, in);
  const auto n = in.ConsumeIntegralInRange<hsize_t>(0, 12);
  const auto m = in.ConsumeIntegralInRange<hsize_t>(0, 12);
  writer.string_attribute("format", in.ConsumeProbability<double>() < 0.9 ? "gcm-frame" : "other");
  writer.int_attribute("format_version", in.ConsumeProbability<double>() < 0.9 ? 1 : 2);
  writer.int_attribute("step", fuzzed_integer(in));
  writer.number_attribute("relative_density", fuzzed_double(in));
  writer.number_attribute("z_lower", fuzzed_double(in));
  writer.number_attribute("z_upper", fuzzed_double(in));
  writer.number_attribute("die_radius", fuzzed_double(in));
  writer.string_attribute("law", in.ConsumeRandomLengthString(16));
  writer.number_attribute("residual", fuzzed_double(in));
  writer.int_attribute("converged", in.ConsumeIntegralInRange<std::int64_t>(-1, 2));
  const hid_t particles = H5Gcreate2(file, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  writer.float_dataset(particles, "position", n, 3);
  writer.float_dataset(particles, "radius", n, 1);
  writer.int_dataset(particles, "material", n);
  H5Gclose(particles);
  const hid_t contacts = H5Gcreate2(file, "contacts", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  writer.int_dataset(contacts, "i", m);
  writer.int_dataset(contacts, "j", m);
  for (const char* name : {"overlap", "nonlocal", "force", "radius"}) {
    writer.float_dataset(contacts, name, m, 1);
  }
  H5Gclose(contacts);
  if (H5Fclose(file) < 0) __builtin_trap();
}

bool same(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_frames(const gcm::Frame& a, const gcm::Frame& b) {
  if (a.step != b.step || !same(a.relative_density, b.relative_density) ||
      !same(a.die.radius, b.die.radius) || !same(a.die.z_lower, b.die.z_lower) ||
      !same(a.die.z_upper, b.die.z_upper) || a.law != b.law || !same(a.residual, b.residual) ||
      a.converged != b.converged || a.packing.material != b.packing.material ||
      a.contacts.i != b.contacts.i || a.contacts.j != b.contacts.j ||
      a.packing.radii.size() != b.packing.radii.size()) {
    return false;
  }
  for (long k = 0; k < a.packing.radii.size(); ++k) {
    if (!same(a.packing.radii[k], b.packing.radii[k])) return false;
    for (int axis = 0; axis < 3; ++axis) {
      if (!same(a.packing.positions(axis, k), b.packing.positions(axis, k))) return false;
    }
  }
  const auto same_values = [](const std::vector<double>& x, const std::vector<double>& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t k = 0; k < x.size(); ++k) {
      if (!same(x[k], y[k])) return false;
    }
    return true;
  };
  return same_values(a.contacts.overlap, b.contacts.overlap) &&
         same_values(a.contacts.nonlocal, b.contacts.nonlocal) &&
         same_values(a.contacts.force, b.contacts.force) &&
         same_values(a.contacts.radius, b.contacts.radius);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const gcm::fuzz::InputFile input(".h5");
  static const gcm::fuzz::InputFile copy(".copy.h5");
  static const bool quiet = (H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr), true);
  static_cast<void>(quiet);
  FuzzedDataProvider in(data, size);
  write_fuzzed_frame(input.path(), in);
  gcm::Frame frame;
  try {
    frame = gcm::io::read_frame(input.path());
  } catch (const gcm::InputError&) {
    return 0;
  }
  // Accepted: valid by frame_io.hpp's rules, so write_frame takes it (it throws
  // std::invalid_argument otherwise, uncaught: a finding) and gives it back unchanged.
  gcm::io::write_frame(copy.path(), frame);
  if (!same_frames(frame, gcm::io::read_frame(copy.path()))) __builtin_trap();
  return 0;
}
