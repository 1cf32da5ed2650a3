#include "ringtune/config/version.h"

namespace ringtune {

const char* Version() { return RINGTUNE_VERSION; }
const char* GitHash() { return RINGTUNE_GIT_HASH; }

nlohmann::json ToolJson() {
  return {{"name", "ringtune"}, {"version", Version()}, {"git", GitHash()}};
}

}  // namespace ringtune
