#include "atomic_file.hpp"

#include <cerrno>
#include <fstream>
#include <sstream>

#include "gcm/core/error.hpp"

namespace gcm::io::detail {

std::string read_input_file(const std::filesystem::path& file) {
  std::error_code error;
  if (std::filesystem::is_directory(file, error)) {
    throw InputError(file.string() + ": is a directory, not a file");
  }
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw InputError(system_error_text(file, "cannot open", errno));
  std::ostringstream contents;
  contents << stream.rdbuf();
  if (stream.bad()) throw InputError(system_error_text(file, "cannot read", errno));
  return std::move(contents).str();
}

}  // namespace gcm::io::detail
