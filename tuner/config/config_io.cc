#include "tuner/config/config_io.h"

#include "ringtune/config/json.h"

#include <algorithm>
#include <cstdio>

namespace ringtune {

std::string ShowNumber(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[40];
  if (x == std::floor(x) && std::fabs(x) < 1e16) {
    std::snprintf(buf, sizeof buf, "%.0f", x);  // integers without an exponent
    return buf;
  }
  // Shortest representation that round-trips.
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

std::string Show(const nlohmann::json& v) {
  if (v.is_number_float()) return ShowNumber(v.get<double>());
  // replace: a string that is not valid UTF-8 is shown with U+FFFD instead of throwing.
  std::string s = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (s.size() > 60) {
    // Cut at a character boundary, so the message stays valid UTF-8 (it may be embedded in
    // JSON output, e.g. evaluate --stdin's "error" lines).
    size_t cut = 57;
    while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
    s = s.substr(0, cut) + "...";
  }
  return s;
}

std::string Rule::Check(double x) const {
  if (!std::isfinite(x)) return "must be a finite number";
  if (integer && x != std::floor(x)) return "must be an integer";
  const bool lo_ok = lo_open ? x > lo : x >= lo;
  const bool hi_ok = hi_open ? x < hi : x <= hi;
  const bool has_lo = lo > -std::numeric_limits<double>::infinity();
  const bool has_hi = hi < std::numeric_limits<double>::max();
  if (lo_ok && hi_ok) return "";
  if (has_lo && has_hi) {
    return std::string("must be in ") + (lo_open ? "(" : "[") + ShowNumber(lo) + ", " +
           ShowNumber(hi) + (hi_open ? ")" : "]");
  }
  if (!lo_ok) return std::string("must be ") + (lo_open ? "> " : ">= ") + ShowNumber(lo);
  return std::string("must be ") + (hi_open ? "< " : "<= ") + ShowNumber(hi);
}

namespace {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

std::string DidYouMean(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::max<size_t>(2, key.size() / 3) + 1;
  for (const std::string& c : candidates) {
    const size_t d = EditDistance(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

JsonReader::JsonReader(const nlohmann::json* object, std::string path)
    : object_(object), path_(std::move(path)) {}

std::string JsonReader::PathOf(const std::string& key) const {
  return path_.empty() ? Clip(key) : path_ + "." + Clip(key);
}

bool JsonReader::Has(const std::string& key) const {
  return object_ != nullptr && object_->contains(key);
}

void JsonReader::Fail(const std::string& key, const std::string& message) const {
  throw ConfigError(PathOf(key) + ": " + message);
}

const nlohmann::json* JsonReader::Find(const std::string& key) {
  known_.push_back(key);
  seen_.insert(key);
  if (object_ == nullptr) return nullptr;
  auto it = object_->find(key);
  if (it == object_->end()) return nullptr;
  return &*it;
}

const nlohmann::json* JsonReader::Raw(const std::string& key) { return Find(key); }

double JsonReader::ReadNumber(const std::string& path, const nlohmann::json& v,
                              const Rule& rule) const {
  if (v.is_null() && rule.null_is_inf) return std::numeric_limits<double>::infinity();
  if (!v.is_number()) {
    std::string what = rule.null_is_inf ? "must be a number or null" : "must be a number";
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      std::string lower(s);
      std::transform(lower.begin(), lower.end(), lower.begin(), ::tolower);
      if (lower == "nan" || lower == "inf" || lower == "-inf" || lower == "infinity" ||
          lower == "+inf" || lower == "-infinity")
        what += " (NaN and Inf are not allowed)";
    }
    throw ConfigError(path + ": " + Show(v) + " " + what);
  }
  const double x = v.get<double>();
  const std::string broken = rule.Check(x);
  if (!broken.empty()) throw ConfigError(path + ": " + Show(v) + " " + broken);
  return x;
}

void JsonReader::Number(const std::string& key, double* x, const Rule& rule, const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v != nullptr) *x = ReadNumber(PathOf(key), *v, rule);
}

void JsonReader::Integer(const std::string& key, long* x, const Rule& rule, const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  Rule r = rule;
  r.integer = true;
  // A JSON integer beyond 2^53 has no exact double: 2^53 + 1 would be read as 2^53 and pass a
  // rule it breaks. It is refused, with the rule's text where it has a bound.
  constexpr unsigned long long kExact = 9007199254740992ULL;  // 2^53
  const bool inexact =
      (v->is_number_unsigned() && v->get<unsigned long long>() > kExact) ||
      (v->is_number_integer() && !v->is_number_unsigned() && v->get<long long>() < -static_cast<long long>(kExact));
  if (inexact) {
    const bool above = v->is_number_unsigned();
    const std::string broken = r.Check(above ? std::numeric_limits<double>::max()
                                             : -std::numeric_limits<double>::max());
    Fail(key, Show(*v) + " " +
                  (broken.empty() || broken == "must be an integer"
                       ? std::string("must be an integer within +-2^53 (a double holds no larger "
                                     "integer exactly)")
                       : broken));
  }
  *x = static_cast<long>(ReadNumber(PathOf(key), *v, r));
}

void JsonReader::Bool(const std::string& key, bool* x, const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  if (!v->is_boolean()) Fail(key, Show(*v) + " must be true or false");
  *x = v->get<bool>();
}

void JsonReader::String(const std::string& key, std::string* x, const StringRule&,
                        const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  if (!v->is_string()) Fail(key, Show(*v) + " must be a string");
  *x = v->get<std::string>();
}

void JsonReader::StringList(const std::string& key, std::vector<std::string>* x,
                            const StringRule&, const ListRule&, const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  if (!v->is_array() || v->empty()) Fail(key, Show(*v) + " must be a non-empty array of names");
  std::vector<std::string> out;
  for (size_t i = 0; i < v->size(); ++i) {
    if (!(*v)[i].is_string()) {
      throw ConfigError(PathOf(key) + "[" + std::to_string(i) + "]: " + Show((*v)[i]) +
                        " must be a string");
    }
    out.push_back((*v)[i].get<std::string>());
  }
  *x = out;
}

void JsonReader::Vector3(const std::string& key, Vec3* x, const Rule& rule, const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  if (!v->is_array() || v->size() != 3) Fail(key, Show(*v) + " must be an array of 3 numbers");
  for (int i = 0; i < 3; ++i)
    (*x)[i] = ReadNumber(PathOf(key) + "[" + std::to_string(i) + "]", (*v)[i], rule);
}

void JsonReader::Interval(const std::string& key, Range* x, const Rule& rule, const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  const std::string path = PathOf(key);
  if (v->is_number()) {
    x->lo = x->hi = ReadNumber(path, *v, rule);
    return;
  }
  if (!v->is_array() || v->size() != 2) {
    Fail(key, Show(*v) + " must be a number or an interval [min, max]");
  }
  const double lo = ReadNumber(path + "[0]", (*v)[0], rule);
  const double hi = ReadNumber(path + "[1]", (*v)[1], rule);
  if (lo > hi) Fail(key, "min " + ShowNumber(lo) + " > max " + ShowNumber(hi));
  x->lo = lo;
  x->hi = hi;
}

void JsonReader::Interval3(const std::string& key, Range3* x, const Rule& rule,
                           const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  if (!v->is_object()) Fail(key, Show(*v) + " must be an object {\"min\": [x, y, z], \"max\": [x, y, z]}");
  JsonReader sub(v, PathOf(key));
  Range3 r = *x;
  if (!sub.Has("min") || !sub.Has("max")) {
    Fail(key, Show(*v) + " must give both min and max");
  }
  sub.Vector3("min", &r.lo, rule);
  sub.Vector3("max", &r.hi, rule);
  sub.Finish();
  for (int i = 0; i < 3; ++i) {
    if (r.lo[i] > r.hi[i]) {
      Fail(key, "min " + ShowNumber(r.lo[i]) + " > max " + ShowNumber(r.hi[i]) + " on axis " +
                    "xyz"[i]);
    }
  }
  *x = r;
}

void JsonReader::Object(const std::string& key, const std::function<void(JsonReader*)>& visit,
                        const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v != nullptr && !v->is_object()) Fail(key, Show(*v) + " must be an object");
  JsonReader sub(v, PathOf(key));
  visit(&sub);
  sub.Finish();
}

void JsonReader::Finish() const {
  if (object_ == nullptr) return;
  for (auto it = object_->begin(); it != object_->end(); ++it) {
    if (seen_.count(it.key())) continue;
    const std::string hint = DidYouMean(it.key(), known_);
    throw ConfigError(PathOf(it.key()) + ": unknown key" +
                      (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
  }
}

void JsonWriter::Number(const std::string& key, double* x, const Rule& rule, const KeyDoc&) {
  if (std::isinf(*x) && rule.null_is_inf) {
    (*object_)[key] = nullptr;
  } else {
    (*object_)[key] = *x;
  }
}

void JsonWriter::Vector3(const std::string& key, Vec3* x, const Rule&, const KeyDoc&) {
  (*object_)[key] = nlohmann::json::array({(*x)[0], (*x)[1], (*x)[2]});
}

void JsonWriter::Interval(const std::string& key, Range* x, const Rule&, const KeyDoc&) {
  if (x->lo == x->hi) {
    (*object_)[key] = x->lo;
  } else {
    (*object_)[key] = nlohmann::json::array({x->lo, x->hi});
  }
}

void JsonWriter::Interval3(const std::string& key, Range3* x, const Rule&, const KeyDoc&) {
  (*object_)[key] = {{"min", {x->lo[0], x->lo[1], x->lo[2]}},
                     {"max", {x->hi[0], x->hi[1], x->hi[2]}}};
}

void JsonWriter::Object(const std::string& key, const std::function<void(JsonWriter*)>& visit,
                        const KeyDoc&) {
  nlohmann::json sub = nlohmann::json::object();
  JsonWriter w(&sub);
  visit(&w);
  (*object_)[key] = sub;
}

}  // namespace ringtune
