#include "gcm/io/provenance.hpp"

#include <ctime>

namespace gcm::io {

std::string gcm_version() {
#ifdef GCM_VERSION
  return GCM_VERSION;
#else
  return "unknown";
#endif
}

namespace detail {
const char* build_git_commit();  // generated at build time (cmake/git_commit.cmake)
}

std::string gcm_git_commit() {
  return detail::build_git_commit();
}

std::string compiler_description() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "GCC " __VERSION__;
#else
  return "unknown";
#endif
}

std::string utc_timestamp(std::chrono::system_clock::time_point time) {
  const std::time_t seconds = std::chrono::system_clock::to_time_t(time);
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[sizeof "2024-05-01T12:34:56Z"];
  const std::size_t length = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return std::string(text, length);
}

Provenance current_provenance(int threads, std::uint64_t seed) {
  return Provenance{.gcm_version = gcm_version(),
                    .git_commit = gcm_git_commit(),
                    .compiler = compiler_description(),
                    .threads = threads,
                    .start_time = utc_timestamp(std::chrono::system_clock::now()),
                    .seed = seed};
}

}  // namespace gcm::io
