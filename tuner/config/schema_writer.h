// The third archive of the section visitors (config_io.h): SchemaWriter visits a config as the
// loader does, but records each key's JSON Schema (its type, range, names, required keys) and
// a row of the config reference (type, unit, default, rule, meaning), instead of reading or
// writing values. The values it sees are the defaults, so the defaults of the reference are
// the loader's. schema.cc turns the result into schemas/config.schema.json and
// docs/config.md. Private to ringtune::config.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tuner/config/config_io.h"

namespace ringtune {

/// One key of the config reference.
struct KeyRow {
  std::string path;           ///< full dotted path: "controller.ubar", "scenarios.explicit[].name"
  std::string type;           ///< "number", "[3 numbers]", "object", ...
  std::string unit;           ///< empty for none
  std::string default_value;  ///< JSON text, or the KeyDoc's words
  bool default_words = false; ///< default_value is words, not JSON text
  std::string rule;           ///< what the loader accepts
  std::string meaning;
  bool object = false;        ///< an object, whose keys follow it
};

/// The default of a key as the reference shows it: JSON text, numbers in their shortest
/// round-trip form.
std::string DefaultText(const nlohmann::json& v);
/// A rule's range as text ("> 0", "in [-π, π]"), "" for Rule::Any().
std::string RuleText(const Rule& rule);

class SchemaWriter {
 public:
  static constexpr bool kReading = false;
  static constexpr bool kSchema = true;
  using Json = nlohmann::ordered_json;

  /// `path` is the object's path ("" for the root); rows are appended to `rows`.
  SchemaWriter(std::string path, std::vector<KeyRow>* rows)
      : path_(std::move(path)), rows_(rows) {}

  bool Has(const std::string&) const { return true; }
  void Number(const std::string& key, double* x, const Rule& rule = Rule::Any(),
              const KeyDoc& doc = {});
  void Integer(const std::string& key, long* x, const Rule& rule, const KeyDoc& doc = {});
  void Bool(const std::string& key, bool* x, const KeyDoc& doc = {});
  void String(const std::string& key, std::string* x, const StringRule& rule = {},
              const KeyDoc& doc = {});
  void StringList(const std::string& key, std::vector<std::string>* x,
                  const StringRule& items = {}, const ListRule& list = {},
                  const KeyDoc& doc = {});
  void Vector3(const std::string& key, Vec3* x, const Rule& rule = Rule::Any(),
               const KeyDoc& doc = {});
  void Interval(const std::string& key, Range* x, const Rule& rule = Rule::Any(),
                const KeyDoc& doc = {});
  void Interval3(const std::string& key, Range3* x, const Rule& rule = Rule::Any(),
                 const KeyDoc& doc = {});
  template <class E>
  void Enum(const std::string& key, E* x, const std::vector<std::pair<const char*, E>>& names,
            const KeyDoc& doc = {}) {
    std::string text;
    for (const auto& n : names) {
      if (n.second == *x) text = n.first;
    }
    String(key, &text, StringRule{NamesOf(names), ""}, doc);
  }
  template <class E>
  void EnumList(const std::string& key, std::vector<E>* x,
                const std::vector<std::pair<const char*, E>>& names, const ListRule& list = {},
                const KeyDoc& doc = {}) {
    std::vector<std::string> texts;
    for (const E& e : *x) {
      for (const auto& n : names) {
        if (n.second == e) texts.push_back(n.first);
      }
    }
    StringList(key, &texts, StringRule{NamesOf(names), ""}, list, doc);
  }
  /// The array's items are described by visiting a copy of `proto`; its default is `*x`.
  template <class T, class F>
  void ObjectArray(const std::string& key, std::vector<T>* x, const T& proto, F visit,
                   const KeyDoc& doc = {}) {
    nlohmann::json def = nlohmann::json::array();
    for (T& item : *x) {
      nlohmann::json sub = nlohmann::json::object();
      JsonWriter w(&sub);
      visit(&w, &item);
      def.push_back(sub);
    }
    const size_t row = AddRow(key, "array of objects", DefaultText(def), "", doc);
    (*rows_)[row].object = true;
    SchemaWriter items(PathOf(key) + "[]", rows_);
    items.items_default_ = doc.items_default.empty() ? items_default_ : doc.items_default;
    T item = proto;
    visit(&items, &item);
    Json s = {{"type", "array"}, {"items", items.Finish()}};
    Describe(&s, doc);
    properties_[key] = s;
  }
  void Object(const std::string& key, const std::function<void(SchemaWriter*)>& visit,
              const KeyDoc& doc = {});
  void Require(const std::string& key, const std::string&) { required_.push_back(key); }
  void RequireAny(const std::vector<std::string>& keys, const std::string&, const std::string&) {
    Json any = Json::array();
    for (const std::string& k : keys) any.push_back({{"required", {k}}});
    any_of_.push_back(any);
  }
  void Exclusive(const std::string& first, const std::string& second, const std::string&) {
    exclusive_.push_back({first, second});
  }

  /// Where `selector` is given and is not `value`, `key` must be absent. The schema states
  /// such a rule of a visitor where it can: on the object's own `selector` (a value that an
  /// object inherits, as a scenario's leader kind, is not in the object).
  void OnlyWhen(const std::string& key, const std::string& selector, const std::string& value) {
    conditions_.push_back(
        {{"if", {{"required", {selector}}, {"properties", {{selector, {{"not", {{"const", value}}}}}}}}},
         {"then", {{"not", {{"required", {key}}}}}}});
  }
  /// Where `selector` is given and is `value`, `key` can only be `constant`.
  void ConstWhen(const std::string& key, const std::string& selector, const std::string& value,
                 const Json& constant) {
    conditions_.push_back(
        {{"if", {{"required", {selector}}, {"properties", {{selector, {{"const", value}}}}}}},
         {"then", {{"properties", {{key, {{"const", constant}}}}}}}});
  }

  /// The schema of the object visited: its properties, no other key, the required ones.
  Json Finish() const;

 private:
  template <class E>
  static std::vector<std::string> NamesOf(const std::vector<std::pair<const char*, E>>& names) {
    std::vector<std::string> out;
    for (const auto& n : names) out.emplace_back(n.first);
    return out;
  }
  std::string PathOf(const std::string& key) const {
    return path_.empty() ? key : path_ + "." + key;
  }
  /// Appends the reference's row of `key`; returns its index.
  size_t AddRow(const std::string& key, const std::string& type, const std::string& def,
                const std::string& rule, const KeyDoc& doc);
  /// Adds the description (meaning and unit) to a property's schema.
  static void Describe(Json* schema, const KeyDoc& doc);

  std::string path_;
  std::vector<KeyRow>* rows_;
  std::string items_default_;  ///< the default of every key below, in words (KeyDoc)
  Json properties_ = Json::object();
  std::vector<std::string> required_;
  std::vector<Json> any_of_;
  std::vector<std::pair<std::string, std::string>> exclusive_;
  std::vector<Json> conditions_;  ///< OnlyWhen, ConstWhen
};

}  // namespace ringtune
