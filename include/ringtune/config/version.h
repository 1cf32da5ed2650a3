// The build's identity, as reports and journals record it.
#pragma once

#include <nlohmann/json.hpp>

namespace ringtune {

/// The version, e.g. "0.1.0".
const char* Version();
/// The git commit the library was built from (12 hex digits), or "unknown".
const char* GitHash();
/// {"name": "ringtune", "version": ..., "git": ...}
nlohmann::json ToolJson();

}  // namespace ringtune
