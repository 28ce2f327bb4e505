#pragma once
// Running the real gcm-simulate executable from a test: spawned with posix_spawn, its
// stdout and stderr captured in files, waited for with a timeout (a hang is a failure,
// never a stuck ctest), and killed on demand.
//
// GCM_SIMULATE_EXE, the path of the executable, comes from tests/apps/CMakeLists.txt
// ($<TARGET_FILE:gcm-simulate>).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../scratch_dir.hpp"

extern char** environ;

namespace gcm::apps::testing {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

inline fs::path simulate_executable() {
  return fs::path(GCM_SIMULATE_EXE);
}

/// The bytes of a file ("" when it cannot be read).
inline std::string read_bytes(const fs::path& file) {
  std::ifstream stream(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>());
}

/// Writes bytes (NULs kept) to `file`, creating its parent directories.
inline void write_bytes(const fs::path& file, const std::string& contents) {
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  std::ofstream stream(file, std::ios::binary | std::ios::trunc);
  stream.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  if (!stream) throw std::runtime_error("cannot write " + file.string());
}

/// How a finished (or killed) process ended.
struct Outcome {
  bool exited = false;     ///< exited normally; exit_code is valid
  int exit_code = -1;      ///< when exited
  int signal = 0;          ///< the signal that ended it, when !exited
  bool timed_out = false;  ///< killed by the harness after the timeout
  double seconds = 0.0;    ///< wall-clock time from spawn to end
  std::string out;         ///< stdout
  std::string err;         ///< stderr

  /// For failure messages: how it ended and what it printed.
  std::string describe() const {
    std::string text = exited ? "exit status " + std::to_string(exit_code)
                              : std::string("killed by signal ") + std::to_string(signal) + " (" +
                                    strsignal(signal) + ")";
    if (timed_out) text += " after the timeout";
    text += "\n--- stderr ---\n" + err + "--- stdout ---\n" + out;
    return text;
  }
};

/// One gcm-simulate process. The destructor kills it (SIGKILL) if it still runs, so a
/// failing test never leaves one behind.
class Process {
 public:
  /// Spawns gcm-simulate with `args`; stdout and stderr go to files in `log_dir`.
  /// Extra environment variables (NAME=VALUE) are added to the inherited ones.
  Process(const std::vector<std::string>& args, const fs::path& log_dir,
          const std::vector<std::string>& extra_environment = {}) {
    static int serial = 0;
    const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(serial++);
    out_file_ = log_dir / ("stdout-" + tag + ".txt");
    err_file_ = log_dir / ("stderr-" + tag + ".txt");
    fs::create_directories(log_dir);

    std::vector<std::string> argv_strings{simulate_executable().string()};
    argv_strings.insert(argv_strings.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& arg : argv_strings) argv.push_back(arg.data());
    argv.push_back(nullptr);

    std::vector<std::string> env_strings;
    for (char** entry = environ; *entry != nullptr; ++entry) env_strings.emplace_back(*entry);
    // OpenMP's spinning barriers make a 2-thread run 10x slower on a loaded 2-core CI
    // machine; passive waiting changes no result (reductions are deterministic).
    bool has_wait_policy = false;
    for (const std::string& entry : env_strings) {
      if (entry.starts_with("OMP_WAIT_POLICY=")) has_wait_policy = true;
    }
    if (!has_wait_policy) env_strings.emplace_back("OMP_WAIT_POLICY=passive");
    env_strings.insert(env_strings.end(), extra_environment.begin(), extra_environment.end());
    std::vector<char*> envp;
    for (std::string& entry : env_strings) envp.push_back(entry.data());
    envp.push_back(nullptr);

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_file_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_file_.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    start_ = std::chrono::steady_clock::now();
    const int error = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (error != 0) {
      pid_ = -1;
      throw std::runtime_error("cannot spawn " + argv_strings[0] + ": " + std::strerror(error));
    }
  }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;
  ~Process() {
    if (pid_ > 0 && !finished_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }

  pid_t pid() const { return pid_; }

  /// True once the process has ended (reaps it; the outcome is kept for wait()).
  bool finished() {
    if (finished_) return true;
    int status = 0;
    const pid_t got = ::waitpid(pid_, &status, WNOHANG);
    if (got == pid_) record(status);
    return finished_;
  }

  void signal(int number) const {
    if (!finished_) ::kill(pid_, number);
  }

  /// Waits up to `timeout`; then kills the process (SIGKILL) and marks it timed out.
  Outcome wait(std::chrono::milliseconds timeout = 60s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!finished()) {
      if (std::chrono::steady_clock::now() >= deadline) {
        ::kill(pid_, SIGKILL);
        int status = 0;
        ::waitpid(pid_, &status, 0);
        record(status);
        outcome_.timed_out = true;
        break;
      }
      std::this_thread::sleep_for(2ms);
    }
    outcome_.out = read_bytes(out_file_);
    outcome_.err = read_bytes(err_file_);
    return outcome_;
  }

  /// SIGKILL now; true when the process was still running (so the kill landed).
  bool kill_now() {
    if (finished()) return false;
    ::kill(pid_, SIGKILL);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    record(status);
    // It may have exited by itself between the check and the signal.
    return !outcome_.exited;
  }

 private:
  void record(int status) {
    finished_ = true;
    outcome_.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (WIFEXITED(status)) {
      outcome_.exited = true;
      outcome_.exit_code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
      outcome_.signal = WTERMSIG(status);
    }
  }

  pid_t pid_ = -1;
  bool finished_ = false;
  Outcome outcome_{};
  fs::path out_file_;
  fs::path err_file_;
  std::chrono::steady_clock::time_point start_;
};

/// Runs gcm-simulate to the end (killing it after `timeout`).
inline Outcome run_simulate(const std::vector<std::string>& args, const fs::path& log_dir,
                            std::chrono::milliseconds timeout = 60s) {
  Process process(args, log_dir);
  return process.wait(timeout);
}

/// A fresh directory per test, removed afterwards; named after the test and the process
/// so that tests run in parallel by ctest never share one.
using gcm::testing::ScratchDir;

/// Every regular file under `dir` (relative path -> bytes), for "left untouched"
/// checks. `.lock` is left out: a refused process may rewrite the advisory pid in it.
inline std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    const std::string relative = fs::relative(entry.path(), dir).string();
    if (relative == ".lock") continue;
    files[relative] = read_bytes(entry.path());
  }
  return files;
}

/// The number of lines of `text` ('\n'-terminated; a last line without one counts).
inline int line_count(const std::string& text) {
  int lines = 0;
  for (char c : text) lines += c == '\n' ? 1 : 0;
  if (!text.empty() && text.back() != '\n') ++lines;
  return lines;
}

}  // namespace gcm::apps::testing
