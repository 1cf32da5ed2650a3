// File output that never leaves a half-written file behind.
#pragma once

#include <stdexcept>
#include <string>

namespace ringtune {

/// Writing an output failed (unwritable directory, full disk, ...). what() names the path.
class IoError : public std::runtime_error {
 public:
  explicit IoError(const std::string& what) : std::runtime_error(what) {}
};

/// Writes `content` to `path` atomically: to a temporary file in the same directory, flushed
/// and fsync'ed, then renamed over `path`. On failure the temporary is removed, any previous
/// `path` is untouched, and IoError is thrown.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Throws IoError if a file could not be created in the directory of `path` (checked before a
/// long run starts, by creating and removing a probe file).
void CheckWritable(const std::string& path);

}  // namespace ringtune
