#include "gcm/core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "gcm/core/error.hpp"

namespace gcm {
namespace {

// Closes a descriptor on scope exit unless released; close errors on the success path
// are checked explicitly (close can report a deferred write error).
class FileDescriptor {
 public:
  explicit FileDescriptor(int fd) : fd_(fd) {}
  FileDescriptor(const FileDescriptor&) = delete;
  FileDescriptor& operator=(const FileDescriptor&) = delete;
  ~FileDescriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }
  /// Closes now; returns 0 or the errno of close.
  int close() {
    const int result = ::close(fd_);
    fd_ = -1;
    return result == 0 ? 0 : errno;
  }

 private:
  int fd_;
};

void fsync_path(const std::filesystem::path& path, int flags) {
  FileDescriptor fd(::open(path.c_str(), flags | O_CLOEXEC));
  if (fd.get() < 0) throw IoError(system_error_text(path, "cannot open to flush", errno));
  if (::fsync(fd.get()) != 0) throw IoError(system_error_text(path, "cannot flush to disk", errno));
  if (const int error = fd.close(); error != 0) {
    throw IoError(system_error_text(path, "cannot close", error));
  }
}

void fsync_directory(const std::filesystem::path& directory) {
  FileDescriptor fd(::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
  if (fd.get() < 0) throw IoError(system_error_text(directory, "cannot open directory", errno));
  // Some file systems cannot sync a directory (EINVAL); the rename is then as durable as
  // they allow and there is nothing better to do.
  if (::fsync(fd.get()) != 0 && errno != EINVAL) {
    throw IoError(system_error_text(directory, "cannot flush directory to disk", errno));
  }
}

void write_all(int fd, std::string_view contents, const std::filesystem::path& path) {
  while (!contents.empty()) {
    const ssize_t written = ::write(fd, contents.data(), contents.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      throw IoError(system_error_text(path, "cannot write", errno));
    }
    contents.remove_prefix(static_cast<std::size_t>(written));
  }
}

}  // namespace

std::filesystem::path temporary_path(const std::filesystem::path& file) {
  std::filesystem::path temporary = file;
  temporary += ".tmp";
  return temporary;
}

std::string system_error_text(const std::filesystem::path& file, std::string_view what,
                              int error_number) {
  std::string text = file.string();
  text += ": ";
  text += what;
  text += ": ";
  text += std::strerror(error_number);
  return text;
}

void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& file) {
  try {
    fsync_path(temporary, O_RDONLY);
    if (std::rename(temporary.c_str(), file.c_str()) != 0) {
      throw IoError(
          system_error_text(file, "cannot rename " + temporary.string() + " to it", errno));
    }
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
  const std::filesystem::path parent = file.parent_path();
  fsync_directory(parent.empty() ? std::filesystem::path(".") : parent);
}

void write_file_atomically(const std::filesystem::path& file, std::string_view contents) {
  const std::filesystem::path temporary = temporary_path(file);
  {
    FileDescriptor fd(::open(temporary.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
    if (fd.get() < 0) throw IoError(system_error_text(temporary, "cannot create", errno));
    try {
      write_all(fd.get(), contents, temporary);
      if (const int error = fd.close(); error != 0) {
        throw IoError(system_error_text(temporary, "cannot close", error));
      }
    } catch (...) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw;
    }
  }
  commit_temporary(temporary, file);
}

}  // namespace gcm
