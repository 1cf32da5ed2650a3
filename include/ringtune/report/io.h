// File output that never leaves a half-written file behind.
#pragma once

#include <string>

#include "ringtune/config/errors.h"

namespace ringtune {

/// Writes `content` to `path` atomically: to a temporary file in the same directory, flushed
/// and fsync'ed, then renamed over `path`. On failure the temporary is removed, any previous
/// `path` is untouched, and IoError is thrown.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Throws IoError if a file could not be created in the directory of `path` (checked before a
/// long run starts, by creating and removing a probe file).
void CheckWritable(const std::string& path);

}  // namespace ringtune
