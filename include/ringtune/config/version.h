/// \file
/// The build's identity, as reports and journals record it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace ringtune {

/// The version, e.g. "0.1.0".
const char* Version();
/// The git commit the library was built from (12 hex digits), or "unknown".
const char* GitHash();
/// The identity of the running executable's build: its GNU build-id (hex), or, where it has
/// none, "fnv:" + a 64-bit FNV-1a hash of the executable file. A rebuilt binary with changed
/// code has another identity even when the git hash is the same (a dirty tree).
const std::string& BuildId();
/// {"name": "ringtune", "version": ..., "git": ...}
nlohmann::json ToolJson();

}  // namespace ringtune
