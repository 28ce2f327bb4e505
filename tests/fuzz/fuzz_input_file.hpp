#pragma once
// The readers under test take a path, so each fuzz input is written to a file of its own
// per process (libFuzzer's -jobs/-fork run several), removed at exit. The file lives in
// /dev/shm when there is one: rewriting a truncated file on ext4 starts a writeback at
// every close (auto_da_alloc), which made the targets 20x slower.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace gcm::fuzz {

class InputFile {
 public:
  explicit InputFile(const std::string& suffix)
      : path_(directory() / ("gcm-fuzz-" + std::to_string(::getpid()) + suffix)) {}
  ~InputFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  const std::filesystem::path& path() const { return path_; }

  /// Replaces the file's content with `data`; aborts when it cannot (not a finding of
  /// the target, but fuzzing on would test nothing).
  const std::filesystem::path& write(const std::uint8_t* data, std::size_t size) const {
    std::FILE* file = std::fopen(path_.c_str(), "wb");
    if (file == nullptr || (size > 0 && std::fwrite(data, 1, size, file) != size) ||
        std::fclose(file) != 0) {
      std::perror(path_.c_str());
      std::abort();
    }
    return path_;
  }

 private:
  static std::filesystem::path directory() {
    std::error_code error;
    if (std::filesystem::is_directory("/dev/shm", error)) return "/dev/shm";
    return std::filesystem::temp_directory_path();
  }

  std::filesystem::path path_;
};

}  // namespace gcm::fuzz
