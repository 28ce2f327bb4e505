#pragma once
// The crash-safe file writes (gcm/core/atomic_file.hpp) under io's names, and the reading
// of input files named by the user.
#include <filesystem>
#include <string>

#include "gcm/core/atomic_file.hpp"

namespace gcm::io::detail {

using gcm::commit_temporary;
using gcm::system_error_text;
using gcm::temporary_path;
using gcm::write_file_atomically;

/// The whole content of a file; throws InputError when it cannot be read (an input
/// named by the user that is missing or unreadable is bad input).
std::string read_input_file(const std::filesystem::path& file);

}  // namespace gcm::io::detail
