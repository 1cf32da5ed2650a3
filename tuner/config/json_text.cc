#include "tuner/config/json_text.h"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "tuner/config/config_io.h"
#include "ringtune/config/json.h"

namespace ringtune {

/// Replaces every byte that is not part of a well-formed UTF-8 sequence with U+FFFD, so that a
/// message (which may quote a file name, an argument or a parse error's raw bytes) can always
/// be embedded in JSON output.
std::string ValidUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the range of the second byte
    if (c < 0x80) {
      len = 1;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;  // no overlong forms
      if (c == 0xED) hi = 0x9F;  // no surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;  // <= U+10FFFF
    }
    bool ok = len > 0 && i + len <= s.size();
    for (size_t j = 1; ok && j < len; ++j) {
      const unsigned char b = static_cast<unsigned char>(s[i + j]);
      ok = j == 1 ? (b >= lo && b <= hi) : (b >= 0x80 && b <= 0xBF);
    }
    if (ok) {
      out.append(s, i, len);
      i += len;
    } else {
      out += "\xEF\xBF\xBD";
      ++i;
    }
  }
  return out;
}

std::string ReadInputDescriptor(int fd, const std::string& prefix, size_t max_bytes) {
  const std::string limit = max_bytes % (size_t{1} << 20) == 0
                                ? std::to_string(max_bytes >> 20) + " MiB"
                                : std::to_string(max_bytes) + " bytes";
  struct stat st;
  if (::fstat(fd, &st) != 0) throw ConfigError(prefix + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) throw ConfigError(prefix + std::strerror(EISDIR));
  // A regular file's size is known: an oversized one (a sparse file, a wrong path) is refused
  // before a byte is read. A pipe or a device (/dev/zero) has no size: it is read up to the
  // bound and refused past it, so neither can take more than the bound's memory.
  if (S_ISREG(st.st_mode) && static_cast<unsigned long long>(st.st_size) > max_bytes) {
    throw ConfigError(prefix + "larger than the limit of " + limit);
  }
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<size_t>(st.st_size));
  char buf[65536];
  for (;;) {
    // At most limit + 1 bytes: one past the bound is enough to refuse.
    const size_t want = std::min(sizeof buf, max_bytes + 1 - text.size());
    const ssize_t n = ::read(fd, buf, want);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw ConfigError(prefix + "read error: " + std::strerror(errno));
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (text.size() > max_bytes) throw ConfigError(prefix + "larger than the limit of " + limit);
  }
  return text;
}

std::string ReadInputFile(const std::string& path, const std::string& prefix, size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw ConfigError(prefix + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  return ReadInputDescriptor(fd, prefix, max_bytes);
}

std::string ReadFile(const std::string& path) {
  return ReadInputFile(path, "cannot read config '" + path + "': ");
}

/// The deepest nesting a config may use (it needs 4: scenarios.generators[i].wind.constant).
/// Deeper documents are refused at parse time: printing or copying them recurses.
constexpr size_t kMaxJsonDepth = 64;
/// The most of a JSON path a parse message quotes (Clip: cut at a character boundary): keys
/// can be as long as the text, a message must not be.
constexpr size_t kMaxPathBytes = 60;

/// Follows nlohmann's parser callbacks to know the JSON path of the value being parsed, and
/// rejects what nlohmann would accept silently: a key repeated in one object (nlohmann keeps
/// the last) and nesting deeper than kMaxJsonDepth.
class JsonScanner {
 public:
  JsonScanner(std::string origin, std::string base)
      : origin_(std::move(origin)), base_(std::move(base)) {}

  /// The JSON path of the value being parsed (with_key: including the current object key).
  std::string Path(bool with_key = true) const {
    std::string p = base_;
    for (size_t i = 0; i < stack_.size(); ++i) {
      const Frame& f = stack_[i];
      if (!f.object) {
        p += "[" + std::to_string(f.index) + "]";
      } else if (f.has_key && (with_key || i + 1 < stack_.size())) {
        p += (p.empty() ? "" : ".") + f.key;
      }
    }
    return p;
  }

  bool operator()(int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        if (stack_.size() >= kMaxJsonDepth) {
          const std::string where = Clip(Path(), kMaxPathBytes);
          throw ConfigError(origin_ + ": " + (where.empty() ? "" : where + ": ") +
                            "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
        }
        stack_.emplace_back();
        stack_.back().object = event == Event::object_start;
        break;
      case Event::key: {
        Frame& f = stack_.back();
        f.key = parsed.get<std::string>();
        f.has_key = true;
        if (!f.keys.insert(f.key).second) {
          const std::string object = Clip(Path(false), kMaxPathBytes);
          throw ConfigError(origin_ + ": duplicate key " + Show(parsed) + " in " +
                            (object.empty() ? "the top-level object" : object) +
                            " (a key may appear only once in an object)");
        }
        break;
      }
      case Event::object_end:
      case Event::array_end:
        stack_.pop_back();
        ElementDone();
        break;
      case Event::value:
        ElementDone();
        break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object = false;
    bool has_key = false;
    std::string key;
    size_t index = 0;  // arrays: the index of the element being parsed
    std::set<std::string> keys;
  };
  void ElementDone() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
  }

  std::string origin_, base_;
  std::vector<Frame> stack_;
};

/// Parses JSON text with JsonScanner's checks. `origin` prefixes the messages, `base` is the
/// JSON path of the text's root ("" for a whole config). A syntax error is left to the caller
/// (nlohmann::json::parse_error); a number too large for a double is a ConfigError naming its
/// path.
nlohmann::json ParseJson(const std::string& text, const std::string& origin,
                         const std::string& base) {
  const size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    throw ConfigError(origin + ": contains a NUL byte at offset " + std::to_string(nul) +
                      " (JSON text has none)");
  }
  if (text.size() > kMaxJsonInputBytes) {
    throw ConfigError(origin + ": " + std::to_string(text.size()) + " bytes, more than the " +
                      "limit of 64 MiB");
  }
  JsonScanner scanner(origin, base);
  try {
    return nlohmann::json::parse(
        text, [&scanner](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
          return scanner(depth, event, parsed);
        });
  } catch (const nlohmann::json::out_of_range& e) {
    // "[json.exception.out_of_range.406] number overflow parsing '1e400'"
    const std::string what = e.what();
    const size_t open = what.find('\''), close = what.rfind('\'');
    const std::string token =
        open != std::string::npos && close > open ? what.substr(open + 1, close - open - 1) : what;
    const std::string path = scanner.Path();
    // The token is clipped too: a number can be as long as the text.
    throw JsonNumberOverflow((path.empty() ? origin : Clip(path, kMaxPathBytes)) + ": " + Clip(token, 40) +
                                 " must be a finite number (too large for a double)",
                             path.empty());
  }
}

nlohmann::json ParseJsonText(const std::string& text, const std::string& origin) {
  try {
    return ParseJson(text, origin, "");
  } catch (const JsonNumberOverflow& e) {
    // The one message that may name only its path. Whether it names the origin is a flag, not
    // a guess from the text: a key may itself start with the origin (a fuzzer's find).
    if (e.names_origin()) throw ConfigError(e.what());
    throw ConfigError(origin + ": " + e.what());
  } catch (const nlohmann::json::parse_error& e) {
    throw JsonSyntaxError(ValidUtf8(origin + ": not valid JSON: " + CleanJsonError(e.what()) +
                                    NonFiniteLiteralHint(text, e.byte)));
  } catch (const nlohmann::json::exception& e) {
    throw JsonSyntaxError(ValidUtf8(origin + ": not valid JSON: " + CleanJsonError(e.what())));
  }
}

std::string HumanNumber(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", std::strtod(fmt::format("{:.9e}", v).c_str(), nullptr));
}

std::string Printable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  char buf[8];
  for (size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    unsigned code = 0x100;  // none
    if (c < 0x20 || c == 0x7f) {
      code = c;
    } else if (c == 0xc2 && i + 1 < text.size() &&
               static_cast<unsigned char>(text[i + 1]) >= 0x80 &&
               static_cast<unsigned char>(text[i + 1]) <= 0x9f) {
      code = static_cast<unsigned char>(text[++i]);  // a C1 control, U+0080 to U+009F
    }
    if (code == 0x100) {
      out.push_back(text[i]);
      continue;
    }
    std::snprintf(buf, sizeof buf, "\\u%04x", code);
    out += buf;
  }
  return out;
}

std::string Clip(const std::string& text, size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  size_t cut = max_bytes > 3 ? max_bytes - 3 : 0;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "...";
}

std::string StemOf(const std::string& source) {
  std::string s = source;
  if (s.rfind("builtin:", 0) == 0) return s.substr(8);
  const size_t slash = s.find_last_of('/');
  if (slash != std::string::npos) s = s.substr(slash + 1);
  const size_t dot = s.rfind('.');
  if (dot != std::string::npos && dot > 0) s = s.substr(0, dot);
  return s;
}

std::string CleanJsonError(const std::string& what) {
  // "[json.exception.parse_error.101] parse error at line 1, ..." -> "parse error at line 1, ..."
  const size_t close = what.find("] ");
  std::string s = close == std::string::npos ? what : what.substr(close + 2);
  // The parser quotes the whole token it was reading ("last read: '...'"), which can be as long
  // as the input. The message keeps its last kMaxToken bytes, the ones next to the error, so
  // that a refusal stays a line a person can read.
  constexpr size_t kMaxToken = 40;
  const std::string mark = "last read: '";
  const size_t begin = s.find(mark);
  if (begin != std::string::npos) {
    const size_t from = begin + mark.size();
    // The token may hold quotes itself: its end is the last "'; expected", or the final quote.
    size_t end = s.rfind("'; expected");
    if (end == std::string::npos || end < from) end = s.rfind('\'');
    if (end != std::string::npos && end > from && end - from > kMaxToken) {
      s = s.substr(0, from) + "..." + s.substr(end - kMaxToken);
    }
  }
  return s;
}

/// A hint when a parse error is at a bare NaN or Infinity (as Python's json.dump writes them).
/// `byte` is the parse error's position: the 1-based index of the last character read.
std::string NonFiniteLiteralHint(const std::string& text, size_t byte) {
  if (byte == 0 || byte > text.size()) return "";
  auto word_char = [](char c) {
    return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '+' || c == '-';
  };
  size_t begin = byte - 1, end = byte - 1;
  while (begin > 0 && word_char(text[begin - 1])) --begin;
  while (end < text.size() && word_char(text[end])) ++end;
  std::string word = text.substr(begin, end - begin);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!word.empty() && (word[0] == '-' || word[0] == '+')) word = word.substr(1);
  if (word != "nan" && word != "inf" && word != "infinity") return "";
  return " (NaN and Infinity are not JSON numbers; every number must be finite)";
}

}  // namespace ringtune
