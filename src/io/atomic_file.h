// Crash-safe file output shared by every writer in src/io, and whole-file input.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace wingman::io {

/// Writes `contents` to `path` through a temporary file in the same directory,
/// flushed to disk and then renamed over `path`, so readers and crashes only ever
/// see the old file or the complete new one. Throws std::runtime_error naming the
/// path and the OS error on failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view contents);

/// The whole file's bytes. Throws std::runtime_error naming the path when it
/// cannot be opened or read.
std::string ReadFile(const std::filesystem::path& path);

/// Creates `dir` and its missing parents; does nothing if it already is a
/// directory. Throws std::runtime_error if it exists as something else or
/// cannot be created.
void EnsureDirectory(const std::filesystem::path& dir);

}  // namespace wingman::io
