// One visitor per config section, two archives: JsonReader validates while it reads, JsonWriter
// writes the fully resolved config. A section's fields, defaults, units and rules are therefore
// written once, in its Visit() function (after Drake's simulator_config).
//
//   template <class Archive> void Visit(Archive* a, SimSettings* s) {
//     a->Number("dt", &s->dt, Rule::Positive());  // s, RK4 step
//   }
//
// Every error names the JSON path, the offending value and the rule it breaks, e.g.
//   sim.dt: -0.01 must be > 0
//   leader.sped: unknown key (did you mean "speed"?)
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ringtune/config/errors.h"
#include "ringtune/config/config.h"
#include "ringtune/core/types.h"

namespace ringtune {

/// The admissible range of a number. `null_is_inf` lets JSON null mean "none" (+inf).
struct Rule {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool null_is_inf = false;
  bool integer = false;

  static Rule Any() { return Rule{}; }
  static Rule Positive() { return Rule{0.0, kHuge(), true, false, false, false}; }
  static Rule NonNegative() { return Rule{0.0, kHuge(), false, false, false, false}; }
  static Rule PositiveOrNone() { return Rule{0.0, kHuge(), true, false, true, false}; }
  static Rule Closed(double lo, double hi) { return Rule{lo, hi, false, false, false, false}; }
  static Rule OpenClosed(double lo, double hi) { return Rule{lo, hi, true, false, false, false}; }
  static Rule Count(double lo, double hi) { return Rule{lo, hi, false, false, false, true}; }

  /// Empty if x satisfies the rule, else the rule's text ("must be > 0").
  std::string Check(double x) const;

 private:
  static double kHuge() { return std::numeric_limits<double>::max(); }
};

/// Formats a JSON value for a message: numbers shortest round-trip, strings quoted.
std::string Show(const nlohmann::json& v);
/// Formats a double for a message.
std::string ShowNumber(double x);

/// Closest candidate within a small edit distance, or "".
std::string DidYouMean(const std::string& key, const std::vector<std::string>& candidates);

/// Reads one JSON object, validating each field as it is visited. Finish() rejects unknown keys.
class JsonReader {
 public:
  static constexpr bool kReading = true;

  /// `path` is the object's JSON path ("" for the root, "sim", "tuner.bounds").
  JsonReader(const nlohmann::json* object, std::string path);

  const std::string& path() const { return path_; }
  std::string PathOf(const std::string& key) const;
  bool Has(const std::string& key) const;

  void Number(const std::string& key, double* x, const Rule& rule = Rule::Any());
  void Integer(const std::string& key, long* x, const Rule& rule);
  void Bool(const std::string& key, bool* x);
  void String(const std::string& key, std::string* x);
  void Vector3(const std::string& key, Vec3* x, const Rule& rule = Rule::Any());
  /// A number x (the range [x, x]) or an array [lo, hi] with lo <= hi.
  void Interval(const std::string& key, Range* x, const Rule& rule = Rule::Any());
  /// An object {"min": [3 numbers], "max": [3 numbers]} with min <= max per axis.
  void Interval3(const std::string& key, Range3* x, const Rule& rule = Rule::Any());
  /// A fixed set of names mapped to values.
  template <class E>
  void Enum(const std::string& key, E* x, const std::vector<std::pair<const char*, E>>& names);
  /// A non-empty array of such names.
  template <class E>
  void EnumList(const std::string& key, std::vector<E>* x,
                const std::vector<std::pair<const char*, E>>& names);
  /// An array of objects, each visited with a reader whose path is key[i]; every element
  /// starts as a copy of `proto`.
  template <class T, class F>
  void ObjectArray(const std::string& key, std::vector<T>* x, const T& proto, F visit);
  /// A sub-object; `visit` is called with a reader for it (also when absent: defaults stay).
  void Object(const std::string& key, const std::function<void(JsonReader*)>& visit);
  /// Raw access for sections with their own structure (arrays of objects, maps).
  const nlohmann::json* Raw(const std::string& key);

  /// Throws ConfigError naming the first key that no visitor asked for.
  void Finish() const;

  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

 private:
  const nlohmann::json* Find(const std::string& key);
  double ReadNumber(const std::string& path, const nlohmann::json& v, const Rule& rule) const;

  const nlohmann::json* object_;
  std::string path_;
  std::set<std::string> seen_;
  std::vector<std::string> known_;  // every key a visitor asked for, for suggestions
};

/// Writes the visited fields into a JSON object (the resolved config).
class JsonWriter {
 public:
  static constexpr bool kReading = false;

  explicit JsonWriter(nlohmann::json* object) : object_(object) {}

  bool Has(const std::string&) const { return true; }
  void Number(const std::string& key, double* x, const Rule& rule = Rule::Any());
  void Integer(const std::string& key, long* x, const Rule&) { (*object_)[key] = *x; }
  void Bool(const std::string& key, bool* x) { (*object_)[key] = *x; }
  void String(const std::string& key, std::string* x) { (*object_)[key] = *x; }
  void Vector3(const std::string& key, Vec3* x, const Rule& rule = Rule::Any());
  void Interval(const std::string& key, Range* x, const Rule& rule = Rule::Any());
  void Interval3(const std::string& key, Range3* x, const Rule& rule = Rule::Any());
  template <class E>
  void Enum(const std::string& key, E* x, const std::vector<std::pair<const char*, E>>& names);
  template <class E>
  void EnumList(const std::string& key, std::vector<E>* x,
                const std::vector<std::pair<const char*, E>>& names) {
    nlohmann::json a = nlohmann::json::array();
    for (const E& e : *x) {
      for (const auto& n : names) {
        if (n.second == e) a.push_back(n.first);
      }
    }
    (*object_)[key] = a;
  }
  template <class T, class F>
  void ObjectArray(const std::string& key, std::vector<T>* x, const T&, F visit) {
    nlohmann::json a = nlohmann::json::array();
    for (T& item : *x) {
      nlohmann::json sub = nlohmann::json::object();
      JsonWriter w(&sub);
      visit(&w, &item);
      a.push_back(sub);
    }
    (*object_)[key] = a;
  }
  void Object(const std::string& key, const std::function<void(JsonWriter*)>& visit);
  /// Writes a raw JSON value.
  void Raw(const std::string& key, const nlohmann::json& value) { (*object_)[key] = value; }

 private:
  nlohmann::json* object_;
};

/// Maps the JSON string v at `path` to one of `names`, or throws ConfigError.
template <class E>
E ParseEnum(const std::string& path, const nlohmann::json& v,
            const std::vector<std::pair<const char*, E>>& names) {
  std::string list;
  std::vector<std::string> candidates;
  for (const auto& n : names) {
    list += (list.empty() ? "" : ", ") + std::string(n.first);
    candidates.emplace_back(n.first);
  }
  if (!v.is_string()) throw ConfigError(path + ": " + Show(v) + " must be one of " + list);
  const std::string s = v.get<std::string>();
  for (const auto& n : names) {
    if (s == n.first) return n.second;
  }
  const std::string hint = DidYouMean(s, candidates);
  throw ConfigError(path + ": " + Show(v) + " must be one of " + list +
                    (hint.empty() ? "" : " (did you mean \"" + hint + "\"?)"));
}

template <class E>
void JsonReader::Enum(const std::string& key, E* x,
                      const std::vector<std::pair<const char*, E>>& names) {
  const nlohmann::json* v = Find(key);
  if (v != nullptr) *x = ParseEnum(PathOf(key), *v, names);
}

template <class E>
void JsonReader::EnumList(const std::string& key, std::vector<E>* x,
                          const std::vector<std::pair<const char*, E>>& names) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  if (!v->is_array() || v->empty()) Fail(key, Show(*v) + " must be a non-empty array of names");
  std::vector<E> out;
  for (size_t i = 0; i < v->size(); ++i)
    out.push_back(ParseEnum(PathOf(key) + "[" + std::to_string(i) + "]", (*v)[i], names));
  *x = out;
}

template <class T, class F>
void JsonReader::ObjectArray(const std::string& key, std::vector<T>* x, const T& proto, F visit) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  if (!v->is_array()) Fail(key, Show(*v) + " must be an array of objects");
  std::vector<T> out;
  for (size_t i = 0; i < v->size(); ++i) {
    const std::string path = PathOf(key) + "[" + std::to_string(i) + "]";
    if (!(*v)[i].is_object()) throw ConfigError(path + ": " + Show((*v)[i]) + " must be an object");
    JsonReader sub(&(*v)[i], path);
    T item = proto;
    visit(&sub, &item);
    sub.Finish();
    out.push_back(item);
  }
  *x = out;
}

template <class E>
void JsonWriter::Enum(const std::string& key, E* x,
                      const std::vector<std::pair<const char*, E>>& names) {
  for (const auto& n : names) {
    if (n.second == *x) (*object_)[key] = n.first;
  }
}

}  // namespace ringtune
