#pragma once
// One writer per run directory.
#include <filesystem>

namespace gcm::io {

/// An exclusive advisory lock on a run directory, held for the lifetime of the object:
/// flock(LOCK_EX | LOCK_NB) on DIR/.lock, which records the holder's pid. The kernel
/// releases it when the process dies, so a killed run never leaves a stale lock; the
/// file itself is left in place (deleting it would race with a new holder). Locks
/// belong to open file descriptions, so a second RunLock on the same directory fails
/// even within one process. Move-only.
class RunLock {
 public:
  /// Creates DIR/.lock if needed and locks it. Throws IoError "another gcm-simulate is
  /// running in DIR (pid P)" when held elsewhere, or naming the system error.
  explicit RunLock(const std::filesystem::path& dir);
  ~RunLock();
  RunLock(RunLock&& other) noexcept;
  RunLock& operator=(RunLock&& other) noexcept;
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace gcm::io
