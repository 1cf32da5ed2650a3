/// \file
/// The one reader of JSON text that every ringtune input goes through: config files and --set
/// values, journal records, `evaluate --stdin` lines and `--gains` JSON; and the one bounded
/// reader of input files.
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

/// The bytes of the file `path`, read with a bound: the one reader of every file ringtune takes
/// as input (configs, reports, plot inputs). A directory is refused; a regular file larger than
/// `max_bytes` is refused from its size before anything is read; a pipe or a device is read up
/// to the bound and refused past it. ConfigError "PREFIX" + the reason ("No such file or
/// directory", "Is a directory", "larger than the limit of 64 MiB", "read error: ...").
std::string ReadInputFile(const std::string& path, const std::string& prefix,
                          size_t max_bytes = kMaxJsonInputBytes);
/// ReadInputFile() of an open descriptor (read from its current offset; not closed).
std::string ReadInputDescriptor(int fd, const std::string& prefix,
                                size_t max_bytes = kMaxJsonInputBytes);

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

/// `text` made safe to show on a terminal: each control character (U+0000 to U+001F, U+007F
/// and U+0080 to U+009F, which can move the cursor or change a terminal's state) becomes its
/// JSON escape (`\u001b` for ESC); everything else is kept. Config and scenario names go through it
/// wherever they are printed.
std::string Printable(const std::string& text);

/// `v` as a message shows it to a person: rounded to 10 significant digits, then the shortest
/// text that reads back to that rounded value, so the last bits of rounding noise do not show
/// ("10" for 10.000000000000002, "1e-06" for 1.0000000000000004e-06, "0.1234567891" for
/// 0.12345678912345). "inf", "-inf" and "nan" as such. Reports keep every digit.
std::string HumanNumber(double v);

}  // namespace ringtune
