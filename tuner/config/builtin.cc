// The configs embedded in the library (configs/*.json, "builtin:NAME").
#include <string>
#include <utility>
#include <vector>

#include "ringtune/config/config.h"

namespace ringtune {

const std::vector<std::pair<std::string, std::string>>& EmbeddedConfigs();  // generated

std::vector<std::string> BuiltinConfigNames() {
  std::vector<std::string> names;
  for (const auto& c : EmbeddedConfigs()) names.push_back(c.first);
  return names;
}

std::string BuiltinConfigText(const std::string& name) {
  for (const auto& c : EmbeddedConfigs()) {
    if (c.first == name) return c.second;
  }
  return "";
}

}  // namespace ringtune
