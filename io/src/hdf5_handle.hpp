#pragma once
// RAII for the HDF5 C API, internal to io (HDF5 must not appear in public headers).
#include <hdf5.h>

#include <mutex>
#include <string>

namespace gcm::io::detail {

/// An HDF5 identifier, closed by its close function (H5Fclose, H5Dclose, ...) on scope
/// exit. Move-only.
class H5Object {
 public:
  using Closer = herr_t (*)(hid_t);

  H5Object() = default;
  H5Object(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  H5Object(H5Object&& other) noexcept : id_(other.id_), closer_(other.closer_) { other.id_ = -1; }
  H5Object& operator=(H5Object&& other) noexcept;
  H5Object(const H5Object&) = delete;
  H5Object& operator=(const H5Object&) = delete;
  ~H5Object() { close(); }

  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now. False when the close failed: for a file that means data may not have
  /// reached it, so writers must check.
  bool close();

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

/// Held around every use of HDF5 in io: serialises it (Debian's libhdf5 is not built
/// thread-safe, and io may be called from several threads, e.g. analysis reading
/// frames in parallel) and silences HDF5's automatic error printing, restoring the
/// previous handler afterwards. Errors are reported through exceptions instead.
class Hdf5Session {
 public:
  Hdf5Session();
  ~Hdf5Session();
  Hdf5Session(const Hdf5Session&) = delete;
  Hdf5Session& operator=(const Hdf5Session&) = delete;

 private:
  std::unique_lock<std::mutex> lock_;
  H5E_auto2_t previous_function_ = nullptr;
  void* previous_data_ = nullptr;
};

/// The innermost message on HDF5's error stack (e.g. "truncated file: eof = 96, ..."),
/// or "" when the stack is empty; clears the stack.
std::string hdf5_error_detail();

}  // namespace gcm::io::detail
