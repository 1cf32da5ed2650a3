// One visitor per config section, three archives: JsonReader validates while it reads,
// JsonWriter writes the fully resolved config, and SchemaWriter (schema_writer.h) records the
// config's JSON Schema and reference. A section's fields, defaults, units and rules are
// therefore written once, in its Visit() function (after Drake's simulator_config):
//
//   template <class Archive> void Visit(Archive* a, SimSettings* s) {
//     a->Number("dt", &s->dt, Rule::Positive(), {"s", "the RK4 step", "<= `sim.T`"});
//   }
//
// The KeyDoc (unit, meaning, a rule that spans keys) is for the reference and the schema's
// descriptions; the readers and writers ignore it. Code that only one archive runs is under
// `if constexpr (A::kReading)` or `(A::kSchema)`.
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

/// What the config reference (docs/config.md) and the schema's descriptions say of a key,
/// written next to the key in its visitor. The JSON readers and writers ignore it.
struct KeyDoc {
  KeyDoc() = default;
  KeyDoc(std::string unit_, std::string meaning_, std::string rule_ = "",
         std::string default_text_ = "", std::string items_default_ = "")
      : unit(std::move(unit_)),
        meaning(std::move(meaning_)),
        rule(std::move(rule_)),
        default_text(std::move(default_text_)),
        items_default(std::move(items_default_)) {}

  std::string unit;          ///< "m/s", "rad"; empty for none
  std::string meaning;       ///< what the key is, in a phrase
  std::string rule;          ///< a rule beyond the key's own range (one that spans fields)
  std::string default_text;  ///< the default in words, where the value alone would mislead
  /// Of an array of objects: the default of every key of its items, in words.
  std::string items_default;
};

/// The size rule of an array of names. The schema states it; the loader enforces it where it
/// resolves the names (validate.cc), so that its messages name the names.
struct ListRule {
  size_t min_items = 1;
  size_t max_items = 0;  ///< 0: no limit
  bool unique = false;
};

/// The names or the pattern a string key takes. The schema states them; the loader checks
/// them where it resolves the string (validate.cc, ParseAggregation, CheckMetricName), so that
/// its messages can suggest a name.
struct StringRule {
  std::vector<std::string> one_of;  ///< empty: any string
  std::string pattern;              ///< an ECMA-262 regular expression, or empty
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
  static constexpr bool kSchema = false;

  /// `path` is the object's JSON path ("" for the root, "sim", "tuner.bounds").
  JsonReader(const nlohmann::json* object, std::string path);

  const std::string& path() const { return path_; }
  std::string PathOf(const std::string& key) const;
  bool Has(const std::string& key) const;

  void Number(const std::string& key, double* x, const Rule& rule = Rule::Any(),
              const KeyDoc& doc = {});
  void Integer(const std::string& key, long* x, const Rule& rule, const KeyDoc& doc = {});
  void Bool(const std::string& key, bool* x, const KeyDoc& doc = {});
  /// A string; `rule` is for the schema (see StringRule).
  void String(const std::string& key, std::string* x, const StringRule& rule = {},
              const KeyDoc& doc = {});
  /// A non-empty array of strings; `items` and `list` are for the schema (see StringRule and
  /// ListRule), but for its non-emptiness.
  void StringList(const std::string& key, std::vector<std::string>* x,
                  const StringRule& items = {}, const ListRule& list = {},
                  const KeyDoc& doc = {});
  void Vector3(const std::string& key, Vec3* x, const Rule& rule = Rule::Any(),
               const KeyDoc& doc = {});
  /// A number x (the range [x, x]) or an array [lo, hi] with lo <= hi.
  void Interval(const std::string& key, Range* x, const Rule& rule = Rule::Any(),
                const KeyDoc& doc = {});
  /// An object {"min": [3 numbers], "max": [3 numbers]} with min <= max per axis.
  void Interval3(const std::string& key, Range3* x, const Rule& rule = Rule::Any(),
                 const KeyDoc& doc = {});
  /// A fixed set of names mapped to values.
  template <class E>
  void Enum(const std::string& key, E* x, const std::vector<std::pair<const char*, E>>& names,
            const KeyDoc& doc = {});
  /// A non-empty array of such names; `list` is for the schema (see ListRule).
  template <class E>
  void EnumList(const std::string& key, std::vector<E>* x,
                const std::vector<std::pair<const char*, E>>& names, const ListRule& list = {},
                const KeyDoc& doc = {});
  /// An array of objects, each visited with a reader whose path is key[i]; every element
  /// starts as a copy of `proto`.
  template <class T, class F>
  void ObjectArray(const std::string& key, std::vector<T>* x, const T& proto, F visit,
                   const KeyDoc& doc = {});
  /// A sub-object; `visit` is called with a reader for it (also when absent: defaults stay).
  void Object(const std::string& key, const std::function<void(JsonReader*)>& visit,
              const KeyDoc& doc = {});
  /// Raw access for sections with their own structure (arrays of objects, maps).
  const nlohmann::json* Raw(const std::string& key);

  /// Fails with `message` at `key` if the object has no `key`.
  void Require(const std::string& key, const std::string& message) const {
    if (!Has(key)) Fail(key, message);
  }
  /// Fails with `message` at `fail_key` if the object has none of `keys`.
  void RequireAny(const std::vector<std::string>& keys, const std::string& fail_key,
                  const std::string& message) const {
    for (const std::string& k : keys) {
      if (Has(k)) return;
    }
    Fail(fail_key, message);
  }
  /// Fails with `message` at `second` if the object has both keys.
  void Exclusive(const std::string& first, const std::string& second,
                 const std::string& message) const {
    if (Has(first) && Has(second)) Fail(second, message);
  }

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
  static constexpr bool kSchema = false;

  explicit JsonWriter(nlohmann::json* object) : object_(object) {}

  bool Has(const std::string&) const { return true; }
  void Number(const std::string& key, double* x, const Rule& rule = Rule::Any(),
              const KeyDoc& doc = {});
  void Integer(const std::string& key, long* x, const Rule&, const KeyDoc& = {}) {
    (*object_)[key] = *x;
  }
  void Bool(const std::string& key, bool* x, const KeyDoc& = {}) { (*object_)[key] = *x; }
  void String(const std::string& key, std::string* x, const StringRule& = {},
              const KeyDoc& = {}) {
    (*object_)[key] = *x;
  }
  void StringList(const std::string& key, std::vector<std::string>* x, const StringRule& = {},
                  const ListRule& = {}, const KeyDoc& = {}) {
    (*object_)[key] = nlohmann::json(*x);
  }
  void Vector3(const std::string& key, Vec3* x, const Rule& rule = Rule::Any(),
               const KeyDoc& doc = {});
  void Interval(const std::string& key, Range* x, const Rule& rule = Rule::Any(),
                const KeyDoc& doc = {});
  void Interval3(const std::string& key, Range3* x, const Rule& rule = Rule::Any(),
                 const KeyDoc& doc = {});
  template <class E>
  void Enum(const std::string& key, E* x, const std::vector<std::pair<const char*, E>>& names,
            const KeyDoc& doc = {});
  template <class E>
  void EnumList(const std::string& key, std::vector<E>* x,
                const std::vector<std::pair<const char*, E>>& names, const ListRule& = {},
                const KeyDoc& = {}) {
    nlohmann::json a = nlohmann::json::array();
    for (const E& e : *x) {
      for (const auto& n : names) {
        if (n.second == e) a.push_back(n.first);
      }
    }
    (*object_)[key] = a;
  }
  template <class T, class F>
  void ObjectArray(const std::string& key, std::vector<T>* x, const T&, F visit,
                   const KeyDoc& = {}) {
    nlohmann::json a = nlohmann::json::array();
    for (T& item : *x) {
      nlohmann::json sub = nlohmann::json::object();
      JsonWriter w(&sub);
      visit(&w, &item);
      a.push_back(sub);
    }
    (*object_)[key] = a;
  }
  void Object(const std::string& key, const std::function<void(JsonWriter*)>& visit,
              const KeyDoc& doc = {});
  /// Writes a raw JSON value.
  void Raw(const std::string& key, const nlohmann::json& value) { (*object_)[key] = value; }
  void Require(const std::string&, const std::string&) const {}
  void RequireAny(const std::vector<std::string>&, const std::string&,
                  const std::string&) const {}
  void Exclusive(const std::string&, const std::string&, const std::string&) const {}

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
                      const std::vector<std::pair<const char*, E>>& names, const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v != nullptr) *x = ParseEnum(PathOf(key), *v, names);
}

template <class E>
void JsonReader::EnumList(const std::string& key, std::vector<E>* x,
                          const std::vector<std::pair<const char*, E>>& names, const ListRule&,
                          const KeyDoc&) {
  const nlohmann::json* v = Find(key);
  if (v == nullptr) return;
  if (!v->is_array() || v->empty()) Fail(key, Show(*v) + " must be a non-empty array of names");
  std::vector<E> out;
  for (size_t i = 0; i < v->size(); ++i)
    out.push_back(ParseEnum(PathOf(key) + "[" + std::to_string(i) + "]", (*v)[i], names));
  *x = out;
}

template <class T, class F>
void JsonReader::ObjectArray(const std::string& key, std::vector<T>* x, const T& proto, F visit,
                             const KeyDoc&) {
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
                      const std::vector<std::pair<const char*, E>>& names, const KeyDoc&) {
  for (const auto& n : names) {
    if (n.second == *x) (*object_)[key] = n.first;
  }
}

}  // namespace ringtune
