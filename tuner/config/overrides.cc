// `--set path=value`: one override applied to a config's JSON document before it is read.
#include <string>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"
#include "ringtune/config/json.h"
#include "tuner/config/json_text.h"

namespace ringtune {

void ApplyOverride(const std::string& assignment, nlohmann::json* doc) {
  static const nlohmann::json kDefaults = ConfigFromJson(nlohmann::json::object(), "").resolved;
  const nlohmann::json* defaults = &kDefaults;
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + Clip(assignment) + ": expected path=value");
  }
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (ValidUtf8(assignment) != assignment) {
    throw ConfigError("--set " + Clip(ValidUtf8(path)) + ": not valid UTF-8");
  }
  nlohmann::json value;
  try {
    // Messages about the value name it by the path as written after --set.
    value = ParseJson(text, "--set " + Clip(path), path);
  } catch (const nlohmann::json::exception&) {
    value = text;  // a bare word such as sturn
  }
  nlohmann::json* node = doc;
  std::string walked;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string seg = path.substr(start, dot == std::string::npos ? std::string::npos
                                                                        : dot - start);
    if (seg.empty()) throw ConfigError("--set " + Clip(assignment) + ": empty path segment");
    const bool last = dot == std::string::npos;
    const std::string here = walked.empty() ? seg : walked + "." + seg;
    if (node->is_array()) {
      const bool numeric = seg.find_first_not_of("0123456789") == std::string::npos;
      if (!numeric || seg.size() > 9 || std::stoul(seg) >= node->size()) {
        throw ConfigError("--set " + Clip(path) + ": " + Clip(walked) + " is an array of " +
                          std::to_string(node->size()) + ", index '" + seg + "' is not in it");
      }
      node = &(*node)[std::stoul(seg)];
      defaults = nullptr;
    } else {
      if (node->is_null()) *node = nlohmann::json::object();
      if (!node->is_object()) {
        throw ConfigError("--set " + Clip(path) + ": " + Clip(walked) + " is " + Show(*node) +
                          ", not an object");
      }
      // An array the file leaves at its default starts from the default, so that
      // `--set controller.ubar.1=7` edits the default [10, 5, 5].
      const bool known = defaults != nullptr && defaults->is_object() && defaults->contains(seg);
      if (!last && !node->contains(seg) && known && (*defaults)[seg].is_array()) {
        (*node)[seg] = (*defaults)[seg];
      }
      defaults = known ? &(*defaults)[seg] : nullptr;
      node = &(*node)[seg];
    }
    if (last) {
      *node = value;
      return;
    }
    walked = here;
    start = dot + 1;
  }
}

}  // namespace ringtune
