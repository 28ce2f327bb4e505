#pragma once
// Error tiers (see STYLE.md): debug asserts for bugs; InputError for bad input
// at the boundary (configs, packings, run directories: apps exit with status 2);
// IoError for the file system; numerical outcomes are reported in a Summary.
#include <stdexcept>
#include <string>

namespace gcm {

/// Bad input from a user: the message names the file, key (JSON path) or line.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The file system refused: unwritable directory, full disk, failed rename.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace gcm
