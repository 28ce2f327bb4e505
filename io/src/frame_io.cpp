// Frame files in HDF5 (layout and validity rules in frame_io.hpp).
#include "gcm/io/frame_io.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "atomic_file.hpp"
#include "gcm/core/error.hpp"
#include "hdf5_handle.hpp"

namespace gcm::io {
namespace {

using detail::H5Object;

constexpr const char* kFormat = "gcm-frame";
constexpr int kFormatVersion = 1;

// ---- validity, shared by writer and reader -------------------------------------------

std::string entry_problem(std::string_view dataset, std::size_t entry, std::string_view what) {
  return fmt::format("dataset {}: entry {}: {}", dataset, entry, what);
}

template <class Values, class Predicate>
std::string first_violation(std::string_view dataset, const Values& values, Predicate ok,
                            std::string_view rule) {
  for (std::size_t k = 0; k < static_cast<std::size_t>(values.size()); ++k) {
    if (!ok(values[static_cast<Eigen::Index>(k)])) {
      return entry_problem(dataset, k,
                           fmt::format("{}, got {}", rule, values[static_cast<Eigen::Index>(k)]));
    }
  }
  return {};
}

bool finite(double value) {
  return std::isfinite(value);
}

/// The first violation of the rules in frame_io.hpp, naming the attribute or dataset;
/// "" for a valid frame.
std::string frame_problem(const Frame& frame) {
  const Packing& packing = frame.packing;
  const ContactSet& contacts = frame.contacts;
  const auto count = packing.radii.size();
  if (packing.positions.cols() != count ||
      static_cast<Eigen::Index>(packing.material.size()) != count) {
    return "datasets particles/position, radius, material: sizes disagree";
  }
  const std::size_t m = contacts.i.size();
  if (contacts.j.size() != m || contacts.overlap.size() != m || contacts.nonlocal.size() != m ||
      contacts.force.size() != m || contacts.radius.size() != m) {
    return "datasets contacts/*: sizes disagree";
  }
  if (frame.step < 0) return fmt::format("attribute 'step': must be >= 0, got {}", frame.step);
  if (!(std::isfinite(frame.relative_density) && frame.relative_density >= 0.0)) {
    return fmt::format("attribute 'relative_density': must be finite and >= 0, got {}",
                       frame.relative_density);
  }
  if (!(std::isfinite(frame.die.radius) && frame.die.radius > 0.0)) {
    return fmt::format("attribute 'die_radius': must be finite and > 0, got {}", frame.die.radius);
  }
  if (!std::isfinite(frame.die.z_lower) || !std::isfinite(frame.die.z_upper) ||
      !(frame.die.z_lower < frame.die.z_upper)) {
    return fmt::format(
        "attributes 'z_lower', 'z_upper': must be finite with z_lower < z_upper, "
        "got {} and {}",
        frame.die.z_lower, frame.die.z_upper);
  }
  if (std::isnan(frame.residual) || frame.residual < 0.0) {
    return fmt::format("attribute 'residual': must be >= 0, got {}", frame.residual);
  }
  if (frame.law.empty()) return "attribute 'law': must not be empty";

  for (Eigen::Index k = 0; k < count; ++k) {
    if (!packing.positions.col(k).allFinite()) {
      return entry_problem("particles/position", static_cast<std::size_t>(k), "not finite");
    }
  }
  if (auto problem = first_violation(
          "particles/radius", packing.radii, [](double r) { return std::isfinite(r) && r > 0.0; },
          "must be finite and > 0");
      !problem.empty()) {
    return problem;
  }
  if (auto problem = first_violation(
          "particles/material", packing.material, [](int index) { return index >= 0; },
          "must be >= 0");
      !problem.empty()) {
    return problem;
  }

  const int n = static_cast<int>(count);
  for (std::size_t c = 0; c < m; ++c) {
    if (contacts.i[c] < 0 || contacts.i[c] >= n) {
      return entry_problem("contacts/i", c,
                           fmt::format("particle {} out of range [0, {})", contacts.i[c], n));
    }
    const int j = contacts.j[c];
    const bool wall = j == kLowerPunch || j == kUpperPunch || j == kDieWall;
    if (!wall && !(j > contacts.i[c] && j < n)) {
      return entry_problem(
          "contacts/j", c,
          fmt::format("{} is neither a particle in (i, N) = ({}, {}) nor a wall id (-1, -2, -3)", j,
                      contacts.i[c], n));
    }
  }
  if (auto problem = first_violation("contacts/overlap", contacts.overlap, finite, "not finite");
      !problem.empty()) {
    return problem;
  }
  if (auto problem = first_violation("contacts/nonlocal", contacts.nonlocal, finite, "not finite");
      !problem.empty()) {
    return problem;
  }
  const auto finite_non_negative = [](double value) {
    return std::isfinite(value) && value >= 0.0;
  };
  if (auto problem = first_violation("contacts/force", contacts.force, finite_non_negative,
                                     "must be finite and >= 0");
      !problem.empty()) {
    return problem;
  }
  return first_violation("contacts/radius", contacts.radius, finite_non_negative,
                         "must be finite and >= 0");
}

/// An HDF5 session (hdf5_handle.hpp). The first one in the process also turns off
/// HDF5's exit handler (H5dont_atexit, which only works before the library's first
/// call). io closes every object it opens (H5Object), so the handler has nothing to
/// flush, while libhdf5 1.10.8 misbehaves in it after some failed calls: it prints
/// "HDF5: infinite loop closing library" after a failed H5Fopen (tests/fuzz/README.md)
/// and crashed after a failed H5Fclose (FrameWriter::image), adding to or replacing the
/// one-line error of an app. When the call comes too late (the process used HDF5
/// before io did), the handler stays, which is harmless.
detail::Hdf5Session hdf5_session() {
  static const bool exit_handler_off = H5dont_atexit() >= 0;
  static_cast<void>(exit_handler_off);
  return detail::Hdf5Session{};
}

/// Creation properties for the groups or datasets of a frame (`kind` H5P_GROUP_CREATE,
/// H5P_DATASET_CREATE; H5P_FILE_CREATE for the root group): without object modification
/// times, which HDF5 stores in every object header by default, so that the same frame
/// always gives the same bytes and the same checksum in run.json. An invalid object
/// when HDF5 refuses.
H5Object untimed_creation_properties(hid_t kind) {
  H5Object properties(H5Pcreate(kind), H5Pclose);
  if (!properties.valid() || H5Pset_obj_track_times(properties.get(), false) < 0) return {};
  return properties;
}

/// File access properties for frames; an invalid object when HDF5 refuses.
H5Object file_access_properties() {
  H5Object properties(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // Frames are immutable once renamed and the run directory has its own lock, so HDF5's
  // file locking adds nothing and fails on file systems without flock support.
  // Closing a file with objects still open is a bug here: H5F_CLOSE_SEMI makes it fail.
  if (!properties.valid() || H5Pset_file_locking(properties.get(), false, true) < 0 ||
      H5Pset_fclose_degree(properties.get(), H5F_CLOSE_SEMI) < 0) {
    return {};
  }
  return properties;
}

// ---- writer -------------------------------------------------------------------------

class FrameWriter {
 public:
  explicit FrameWriter(std::filesystem::path file)
      : file_(std::move(file)),
        group_properties_(untimed_creation_properties(H5P_GROUP_CREATE)),
        dataset_properties_(untimed_creation_properties(H5P_DATASET_CREATE)) {}

  H5Object checked(hid_t id, H5Object::Closer closer, std::string_view what) const {
    if (id < 0) fail(what);
    return H5Object(id, closer);
  }
  void check(herr_t status, std::string_view what) const {
    if (status < 0) fail(what);
  }
  [[noreturn]] void fail(std::string_view what) const {
    const std::string detail = detail::hdf5_error_detail();
    throw IoError(file_.string() + ": HDF5: " + std::string(what) +
                  (detail.empty() ? "" : " (" + detail + ")"));
  }

  void attribute(hid_t location, const char* name, hid_t file_type, hid_t memory_type,
                 const void* value) const {
    const H5Object space = checked(H5Screate(H5S_SCALAR), H5Sclose, "cannot create a dataspace");
    const H5Object attribute =
        checked(H5Acreate2(location, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                H5Aclose, fmt::format("cannot create attribute '{}'", name));
    check(H5Awrite(attribute.get(), memory_type, value),
          fmt::format("cannot write attribute '{}'", name));
  }
  void attribute(hid_t location, const char* name, double value) const {
    attribute(location, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
  }
  void attribute(hid_t location, const char* name, int value) const {
    attribute(location, name, H5T_STD_I32LE, H5T_NATIVE_INT, &value);
  }
  void attribute(hid_t location, const char* name, const std::string& value) const {
    // Fixed-length, NUL-terminated UTF-8: the simplest string h5py and h5dump read.
    const H5Object type = checked(H5Tcopy(H5T_C_S1), H5Tclose, "cannot create a string type");
    check(H5Tset_size(type.get(), value.size() + 1), "cannot size a string type");
    check(H5Tset_strpad(type.get(), H5T_STR_NULLTERM), "cannot set string padding");
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), "cannot set string encoding");
    attribute(location, name, type.get(), type.get(), value.c_str());
  }

  void dataset(hid_t group, const char* name, hid_t file_type, hid_t memory_type,
               std::initializer_list<hsize_t> shape, const void* data) const {
    const std::vector<hsize_t> dims(shape);
    const H5Object space =
        checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose,
                "cannot create a dataspace");
    const H5Object set = checked(H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT,
                                            dataset_properties_.get(), H5P_DEFAULT),
                                 H5Dclose, fmt::format("cannot create dataset '{}'", name));
    hsize_t elements = 1;
    for (const hsize_t dim : dims) elements *= dim;
    if (elements == 0) return;  // nothing to write; an empty dataset is valid
    check(H5Dwrite(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data),
          fmt::format("cannot write dataset '{}'", name));
  }
  void doubles(hid_t group, const char* name, const std::vector<double>& values) const {
    dataset(group, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {values.size()}, values.data());
  }
  void ints(hid_t group, const char* name, const std::vector<int>& values) const {
    dataset(group, name, H5T_STD_I32LE, H5T_NATIVE_INT, {values.size()}, values.data());
  }

  /// The bytes of the frame file. The file is built in memory (HDF5's core driver, no
  /// backing store) and written by the caller: HDF5 never meets a file system error.
  /// (With HDF5 1.10.8, an H5Fclose that fails on a full disk leaves the library in a
  /// state where its exit handler crashes the process with SIGSEGV.)
  std::string image(const Frame& frame) const {
    const H5Object access = file_access_properties();
    constexpr std::size_t kCoreIncrement = std::size_t{1} << 20;
    if (!access.valid() ||
        H5Pset_fapl_core(access.get(), kCoreIncrement, /*backing_store=*/false) < 0) {
      fail("cannot create file access properties");
    }
    const H5Object file_properties = untimed_creation_properties(H5P_FILE_CREATE);
    if (!file_properties.valid() || !group_properties_.valid() || !dataset_properties_.valid()) {
      fail("cannot create object creation properties");
    }
    H5Object file =
        checked(H5Fcreate(file_.c_str(), H5F_ACC_TRUNC, file_properties.get(), access.get()),
                H5Fclose, "cannot create the file in memory");
    const hid_t root = file.get();
    attribute(root, "format", std::string(kFormat));
    attribute(root, "format_version", kFormatVersion);
    attribute(root, "step", frame.step);
    attribute(root, "relative_density", frame.relative_density);
    attribute(root, "z_lower", frame.die.z_lower);
    attribute(root, "z_upper", frame.die.z_upper);
    attribute(root, "die_radius", frame.die.radius);
    attribute(root, "law", frame.law);
    attribute(root, "residual", frame.residual);
    const unsigned char converged = frame.converged ? 1 : 0;
    attribute(root, "converged", H5T_STD_U8LE, H5T_NATIVE_UCHAR, &converged);
    {
      const H5Object particles =
          checked(H5Gcreate2(root, "particles", H5P_DEFAULT, group_properties_.get(), H5P_DEFAULT),
                  H5Gclose, "cannot create group 'particles'");
      const Packing& packing = frame.packing;
      const auto n = static_cast<hsize_t>(packing.size());
      // Matrix3Xd is column-major 3 x N: in memory exactly the row-major [N, 3] dataset.
      dataset(particles.get(), "position", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n, 3},
              packing.positions.data());
      dataset(particles.get(), "radius", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, {n},
              packing.radii.data());
      ints(particles.get(), "material", packing.material);
    }
    {
      const H5Object contacts =
          checked(H5Gcreate2(root, "contacts", H5P_DEFAULT, group_properties_.get(), H5P_DEFAULT),
                  H5Gclose, "cannot create group 'contacts'");
      const ContactSet& set = frame.contacts;
      ints(contacts.get(), "i", set.i);
      ints(contacts.get(), "j", set.j);
      doubles(contacts.get(), "overlap", set.overlap);
      doubles(contacts.get(), "nonlocal", set.nonlocal);
      doubles(contacts.get(), "force", set.force);
      doubles(contacts.get(), "radius", set.radius);
    }
    check(H5Fflush(root, H5F_SCOPE_GLOBAL), "cannot flush the file image");
    const ssize_t size = H5Fget_file_image(root, nullptr, 0);
    if (size <= 0) fail("cannot get the size of the file image");
    std::string bytes(static_cast<std::size_t>(size), '\0');
    if (H5Fget_file_image(root, bytes.data(), bytes.size()) != size) {
      fail("cannot copy the file image");
    }
    if (!file.close()) fail("cannot close the file in memory");
    return bytes;
  }

 private:
  std::filesystem::path file_;
  H5Object group_properties_;
  H5Object dataset_properties_;
};

// ---- reader -------------------------------------------------------------------------

class FrameReader {
 public:
  FrameReader(hid_t file, std::string source) : file_(file), source_(std::move(source)) {}

  [[noreturn]] void fail(std::string_view what) const {
    const std::string detail = detail::hdf5_error_detail();
    throw InputError(source_ + ": " + std::string(what) +
                     (detail.empty() ? "" : " (HDF5: " + detail + ")"));
  }

  H5Object attribute(const char* name, H5T_class_t expected, std::string_view kind) const {
    const htri_t exists = H5Aexists(file_, name);
    if (exists < 0) fail(fmt::format("attribute '{}': cannot be read (corrupt file?)", name));
    if (exists == 0) fail(fmt::format("attribute '{}': missing", name));
    H5Object attribute(H5Aopen(file_, name, H5P_DEFAULT), H5Aclose);
    if (!attribute.valid()) fail(fmt::format("attribute '{}': cannot be opened", name));
    const H5Object space(H5Aget_space(attribute.get()), H5Sclose);
    if (!space.valid() || H5Sget_simple_extent_npoints(space.get()) != 1) {
      fail(fmt::format("attribute '{}': must be a single value", name));
    }
    const H5Object type(H5Aget_type(attribute.get()), H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != expected) {
      fail(fmt::format("attribute '{}': must be {}", name, kind));
    }
    return attribute;
  }

  double number(const char* name) const {
    const H5Object attr = attribute(name, H5T_FLOAT, "a float64");
    double value = 0.0;
    if (H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value) < 0) {
      fail(fmt::format("attribute '{}': cannot be read", name));
    }
    return value;
  }

  std::int64_t integer(const char* name) const {
    const H5Object attr = attribute(name, H5T_INTEGER, "an integer");
    std::int64_t value = 0;
    if (H5Aread(attr.get(), H5T_NATIVE_INT64, &value) < 0) {
      fail(fmt::format("attribute '{}': cannot be read", name));
    }
    return value;
  }

  int int32(const char* name) const {
    const std::int64_t value = integer(name);
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max()) {
      fail(fmt::format("attribute '{}': {} out of the int32 range", name, value));
    }
    return static_cast<int>(value);
  }

  std::string text(const char* name) const {
    const H5Object attr = attribute(name, H5T_STRING, "a string");
    const H5Object stored(H5Aget_type(attr.get()), H5Tclose);
    const H5Object memory(H5Tcopy(H5T_C_S1), H5Tclose);
    if (!stored.valid() || !memory.valid()) fail(fmt::format("attribute '{}': bad type", name));
    // HDF5 converts between no two character sets: read in the stored one.
    const H5T_cset_t charset = H5Tget_cset(stored.get());
    if (charset < 0 || H5Tset_cset(memory.get(), charset) < 0) {
      fail(fmt::format("attribute '{}': bad string encoding", name));
    }
    const htri_t variable = H5Tis_variable_str(stored.get());
    if (variable < 0) fail(fmt::format("attribute '{}': bad string type", name));
    if (variable > 0) {  // as h5py writes by default
      if (H5Tset_size(memory.get(), H5T_VARIABLE) < 0) fail("cannot make a string type");
      char* value = nullptr;
      if (H5Aread(attr.get(), memory.get(), &value) < 0 || value == nullptr) {
        fail(fmt::format("attribute '{}': cannot be read", name));
      }
      std::string result(value);
      H5free_memory(value);
      return result;
    }
    const std::size_t size = H5Tget_size(stored.get());
    if (size == 0 || H5Tset_size(memory.get(), size) < 0) {
      fail(fmt::format("attribute '{}': bad string size", name));
    }
    std::string buffer(size, '\0');
    if (H5Aread(attr.get(), memory.get(), buffer.data()) < 0) {
      fail(fmt::format("attribute '{}': cannot be read", name));
    }
    return buffer.substr(0, buffer.find('\0'));
  }

  /// Opens `name`, checks its type class and shape, and returns the dataset.
  H5Object dataset(const char* name, H5T_class_t expected, std::string_view kind,
                   const std::vector<hsize_t>& shape) const {
    H5Object set(H5Dopen2(file_, name, H5P_DEFAULT), H5Dclose);
    if (!set.valid()) fail(fmt::format("dataset {}: missing or unreadable", name));
    const H5Object type(H5Dget_type(set.get()), H5Tclose);
    if (!type.valid() || H5Tget_class(type.get()) != expected) {
      fail(fmt::format("dataset {}: must hold {}", name, kind));
    }
    const std::vector<hsize_t> actual = dims(set, name);
    if (actual != shape) {
      fail(fmt::format("dataset {}: expected shape [{}], got [{}]", name, fmt::join(shape, ", "),
                       fmt::join(actual, ", ")));
    }
    hsize_t elements = 1;
    for (const hsize_t dim : shape) elements *= dim;
    check_storage(set, type, name, elements);
    return set;
  }

  /// Refuses a dataset whose stored bytes cannot hold its `elements` values, before
  /// anything is allocated for it: a corrupt or hostile file of a few kilobytes may claim
  /// billions of entries (HDF5 reads unallocated storage as fill values without error),
  /// and the reader would allocate tens of gigabytes. Filtered (compressed) data may be
  /// smaller than its values, by at most kMaxCompressionRatio.
  void check_storage(const H5Object& set, const H5Object& type, const char* name,
                     hsize_t elements) const {
    if (elements == 0) return;
    constexpr hsize_t kMaxCompressionRatio = 1024;
    H5D_space_status_t status = H5D_SPACE_STATUS_ERROR;
    if (H5Dget_space_status(set.get(), &status) < 0 || status != H5D_SPACE_STATUS_ALLOCATED) {
      fail(fmt::format("dataset {}: {} entries but no data stored (truncated or corrupt file)",
                       name, elements));
    }
    const H5Object properties(H5Dget_create_plist(set.get()), H5Pclose);
    const int filters = properties.valid() ? H5Pget_nfilters(properties.get()) : -1;
    if (filters < 0) fail(fmt::format("dataset {}: unreadable creation properties", name));
    const hsize_t needed = elements * H5Tget_size(type.get());
    const hsize_t stored = H5Dget_storage_size(set.get());
    if (stored < (filters == 0 ? needed : needed / kMaxCompressionRatio)) {
      fail(fmt::format(
          "dataset {}: {} entries need {} bytes, the file stores {} (truncated or corrupt file)",
          name, elements, needed, stored));
    }
  }

  std::vector<hsize_t> dims(const H5Object& set, const char* name) const {
    const H5Object space(H5Dget_space(set.get()), H5Sclose);
    const int rank = space.valid() ? H5Sget_simple_extent_ndims(space.get()) : -1;
    if (rank < 0) fail(fmt::format("dataset {}: unreadable shape", name));
    std::vector<hsize_t> result(static_cast<std::size_t>(rank));
    if (rank > 0 && H5Sget_simple_extent_dims(space.get(), result.data(), nullptr) < 0) {
      fail(fmt::format("dataset {}: unreadable shape", name));
    }
    return result;
  }

  /// The length of a 1-D dataset, which sets N or M for the others.
  hsize_t length(const char* name) const {
    const H5Object set(H5Dopen2(file_, name, H5P_DEFAULT), H5Dclose);
    if (!set.valid()) fail(fmt::format("dataset {}: missing or unreadable", name));
    const std::vector<hsize_t> shape = dims(set, name);
    if (shape.size() != 1) fail(fmt::format("dataset {}: must be one-dimensional", name));
    if (shape[0] > static_cast<hsize_t>(std::numeric_limits<int>::max())) {
      fail(fmt::format("dataset {}: {} entries exceed the int32 index range", name, shape[0]));
    }
    return shape[0];
  }

  void read(const H5Object& set, const char* name, hid_t memory_type, void* data,
            hsize_t elements) const {
    if (elements == 0) return;
    if (H5Dread(set.get(), memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
      fail(fmt::format("dataset {}: cannot be read (truncated or corrupt file)", name));
    }
  }

  // The datasets are opened and checked (dataset()) before their memory is allocated.
  std::vector<double> doubles(const char* name, hsize_t length) const {
    const H5Object set = dataset(name, H5T_FLOAT, "float64 values", {length});
    std::vector<double> values(length);
    read(set, name, H5T_NATIVE_DOUBLE, values.data(), length);
    return values;
  }

  std::vector<int> ints(const char* name, hsize_t length) const {
    const H5Object set = dataset(name, H5T_INTEGER, "integers", {length});
    // Read as int64 so that values outside int32 are caught instead of clipped.
    std::vector<std::int64_t> wide(length);
    read(set, name, H5T_NATIVE_INT64, wide.data(), length);
    std::vector<int> values(length);
    for (std::size_t k = 0; k < wide.size(); ++k) {
      if (wide[k] < std::numeric_limits<int>::min() || wide[k] > std::numeric_limits<int>::max()) {
        fail(entry_problem(name, k, fmt::format("{} out of the int32 range", wide[k])));
      }
      values[k] = static_cast<int>(wide[k]);
    }
    return values;
  }

  Frame read() const {
    const std::string format = text("format");
    if (format != kFormat) {
      fail(fmt::format("attribute 'format': expected '{}', got '{}'", kFormat, format));
    }
    const std::int64_t version = integer("format_version");
    if (version != kFormatVersion) {
      fail(fmt::format("format_version {} is not supported (this gcm reads version {})", version,
                       kFormatVersion));
    }
    Frame frame;
    frame.step = int32("step");
    frame.relative_density = number("relative_density");
    frame.die.z_lower = number("z_lower");
    frame.die.z_upper = number("z_upper");
    frame.die.radius = number("die_radius");
    frame.law = text("law");
    frame.residual = number("residual");
    const std::int64_t converged = integer("converged");
    if (converged != 0 && converged != 1) {
      fail(fmt::format("attribute 'converged': must be 0 or 1, got {}", converged));
    }
    frame.converged = converged == 1;

    const hsize_t n = length("particles/radius");
    Packing& packing = frame.packing;
    const H5Object position =
        dataset("particles/position", H5T_FLOAT, "float64 values", std::vector<hsize_t>{n, 3});
    packing.positions.resize(3, static_cast<Eigen::Index>(n));
    read(position, "particles/position", H5T_NATIVE_DOUBLE, packing.positions.data(), 3 * n);
    const std::vector<double> radii = doubles("particles/radius", n);
    packing.radii = Eigen::Map<const Eigen::VectorXd>(radii.data(), static_cast<Eigen::Index>(n));
    packing.material = ints("particles/material", n);

    const hsize_t m = length("contacts/i");
    ContactSet& contacts = frame.contacts;
    contacts.i = ints("contacts/i", m);
    contacts.j = ints("contacts/j", m);
    contacts.overlap = doubles("contacts/overlap", m);
    contacts.nonlocal = doubles("contacts/nonlocal", m);
    contacts.force = doubles("contacts/force", m);
    contacts.radius = doubles("contacts/radius", m);

    if (const std::string problem = frame_problem(frame); !problem.empty()) fail(problem);
    return frame;
  }

 private:
  hid_t file_;
  std::string source_;
};

}  // namespace

void write_frame(const std::filesystem::path& file, const Frame& frame) {
  if (const std::string problem = frame_problem(frame); !problem.empty()) {
    throw std::invalid_argument("write_frame: " + file.string() + ": " + problem);
  }
  std::string bytes;
  {
    const detail::Hdf5Session session = hdf5_session();
    bytes = FrameWriter(file).image(frame);
  }
  // FILE.tmp, fsync, rename; FILE.tmp is removed when the file system refuses.
  detail::write_file_atomically(file, bytes);
}

Frame read_frame(const std::filesystem::path& file) {
  const std::string source = file.string();
  std::error_code error;
  if (!std::filesystem::exists(file, error)) throw InputError(source + ": no such frame file");
  if (!std::filesystem::is_regular_file(file, error)) {
    throw InputError(source + ": not a regular file");
  }
  const detail::Hdf5Session session = hdf5_session();
  const htri_t is_hdf5 = H5Fis_hdf5(file.c_str());
  if (is_hdf5 <= 0) {
    const std::string detail = detail::hdf5_error_detail();
    throw InputError(source +
                     ": not an HDF5 file (no HDF5 signature: truncated, empty or another " +
                     "kind of file)" + (detail.empty() ? "" : " (HDF5: " + detail + ")"));
  }
  const H5Object access = file_access_properties();
  if (!access.valid()) {
    throw IoError(source + ": HDF5 cannot create file access properties (" +
                  detail::hdf5_error_detail() + ")");
  }
  const H5Object h5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, access.get()), H5Fclose);
  if (!h5.valid()) {
    const std::string detail = detail::hdf5_error_detail();
    throw InputError(source + ": cannot open as HDF5 (truncated or corrupt file)" +
                     (detail.empty() ? "" : " (HDF5: " + detail + ")"));
  }
  return FrameReader(h5.get(), source).read();
}

}  // namespace gcm::io
