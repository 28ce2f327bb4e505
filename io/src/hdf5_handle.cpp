#include "hdf5_handle.hpp"

namespace gcm::io::detail {
namespace {

std::mutex& hdf5_mutex() {
  static std::mutex mutex;
  return mutex;
}

herr_t keep_innermost(unsigned position, const H5E_error2_t* error, void* data) {
  // Walking upward, position 0 is the innermost call, where the cause is described.
  if (position == 0 && error->desc != nullptr) *static_cast<std::string*>(data) = error->desc;
  return 0;
}

}  // namespace

H5Object& H5Object::operator=(H5Object&& other) noexcept {
  if (this != &other) {
    close();
    id_ = other.id_;
    closer_ = other.closer_;
    other.id_ = -1;
  }
  return *this;
}

bool H5Object::close() {
  if (id_ < 0) return true;
  const herr_t status = closer_(id_);
  id_ = -1;
  return status >= 0;
}

Hdf5Session::Hdf5Session() : lock_(hdf5_mutex()) {
  // Should these fail, HDF5 would print its error stack to stderr in addition to the
  // exception: noisy but harmless, so the session goes on.
  if (H5Eget_auto2(H5E_DEFAULT, &previous_function_, &previous_data_) < 0) {
    previous_function_ = nullptr;
    previous_data_ = nullptr;
  }
  static_cast<void>(H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr));
}

Hdf5Session::~Hdf5Session() {
  H5Eclear2(H5E_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, previous_function_, previous_data_);
}

std::string hdf5_error_detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

}  // namespace gcm::io::detail
