// JSON text as configs arrive: file reading with a size bound, a parser that refuses duplicate
// keys and deep nesting and names the path of a number too large for a double, UTF-8 repair
// of messages. Private to ringtune::config.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "ringtune/config/errors.h"

namespace ringtune {

/// Replaces every byte that is not part of a well-formed UTF-8 sequence with U+FFFD.
std::string ValidUtf8(const std::string& s);
/// The text of a config file (ConfigError for a directory, a missing or oversized file).
std::string ReadFile(const std::string& path);
/// Parses JSON text, rejecting duplicate keys and nesting deeper than 64. `origin` prefixes
/// messages, `base` is the JSON path of the text's root. A syntax error is left to the caller
/// (nlohmann::json::parse_error).
nlohmann::json ParseJson(const std::string& text, const std::string& origin,
                         const std::string& base);
/// ParseJson's error for a number too large for a double. Its message starts with the
/// number's JSON path (clipped), or with the origin when the number is the whole text, so
/// that a config's message reads "sim.T: 1e400 must be ..."; `names_origin()` tells which.
class JsonNumberOverflow : public ConfigError {
 public:
  JsonNumberOverflow(const std::string& what, bool names_origin)
      : ConfigError(what), names_origin_(names_origin) {}
  bool names_origin() const { return names_origin_; }

 private:
  bool names_origin_;
};
/// "dir/name.json" -> "name", "builtin:NAME" -> "NAME".
std::string StemOf(const std::string& source);
/// A parse error's text without nlohmann's "[json.exception...] " prefix.
std::string CleanJsonError(const std::string& what);
/// A hint when a parse error is at a bare NaN or Infinity.
std::string NonFiniteLiteralHint(const std::string& text, size_t byte);

}  // namespace ringtune
