#pragma once
// Crash-safe replacement of a file: write FILE.tmp, fsync it, rename it over FILE,
// fsync the directory. After a crash FILE is either the old or the new content,
// never a mix; at worst a stray FILE.tmp remains (resume removes it). Every module that
// writes results (io's run directory and frames, analysis' reports) uses this one.
#include <filesystem>
#include <string>
#include <string_view>

namespace gcm {

/// FILE.tmp: the one temporary name used for FILE, so that stray ones are recognisable.
std::filesystem::path temporary_path(const std::filesystem::path& file);

/// "FILE: WHAT: strerror(error_number)", for IoError messages.
std::string system_error_text(const std::filesystem::path& file, std::string_view what,
                              int error_number);

/// Flushes a finished temporary file to disk, renames it to `file` and flushes the
/// directory entry. Removes `temporary` and throws IoError when any step fails.
void commit_temporary(const std::filesystem::path& temporary, const std::filesystem::path& file);

/// Replaces `file` with `contents` through temporary_path(file) and commit_temporary.
/// Throws IoError (naming the file and the system error); `file` is then unchanged.
void write_file_atomically(const std::filesystem::path& file, std::string_view contents);

}  // namespace gcm
