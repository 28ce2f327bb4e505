#pragma once
// The io tests' names for the shared test directory (tests/scratch_dir.hpp).
#include "../scratch_dir.hpp"

namespace gcm::io::testing {

using gcm::testing::read_bytes;
using gcm::testing::ScratchDir;

}  // namespace gcm::io::testing
