/// \file
/// The one reader of JSON text that every ringtune input goes through: config files and --set
/// values, journal records, `evaluate --stdin` lines and `--gains` JSON.
///
/// Rules, the same everywhere: no key repeated in one object, at most 64 levels of nesting,
/// no NUL byte, every number finite and within a double, at most kMaxJsonInputBytes of text.
#pragma once

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "ringtune/config/errors.h"

namespace ringtune {

/// The largest JSON text (a config file, one stdin or journal line) ringtune reads: 64 MiB.
constexpr size_t kMaxJsonInputBytes = size_t{64} << 20;

/// Text that is not JSON at all (a syntax error, e.g. a torn journal line).
class JsonSyntaxError : public ConfigError {
 public:
  /// An error whose what() is `what`, the whole message.
  explicit JsonSyntaxError(const std::string& what) : ConfigError(what) {}
};

/// Parses `text` under the rules above. `origin` starts every message ("stdin line 3",
/// "journal 'r.json.journal' line 7"). Throws JsonSyntaxError for a syntax error
/// ("origin: not valid JSON: ...") and ConfigError for a broken rule (naming the JSON path).
nlohmann::json ParseJsonText(const std::string& text, const std::string& origin);

/// At most `max_bytes` of `text`, cut at a UTF-8 character boundary, with "..." when cut: how
/// a message quotes a value or a key the user wrote.
std::string Clip(const std::string& text, size_t max_bytes = 80);

}  // namespace ringtune
