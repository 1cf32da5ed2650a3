// SchemaWriter, and the schema and reference it makes of the config's visitors.
#include "tuner/config/schema.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "tuner/config/sections.h"

namespace ringtune {

namespace {

using Json = SchemaWriter::Json;

/// A bound as the reference writes it: multiples of π by name, powers of ten from 1e6 on as
/// 1eN, 2^53 as such.
std::string BoundText(double x) {
  for (int m : {1, 2}) {
    if (x == m * M_PI) return m == 1 ? "π" : "2π";
    if (x == -m * M_PI) return m == 1 ? "-π" : "-2π";
  }
  if (x == 9007199254740992.0) return "2^53";
  for (int e = 6; e <= 15; ++e) {
    if (x == std::pow(10.0, e)) return "1e" + std::to_string(e);
  }
  return ShowNumber(x);
}

/// A number of the schema: whole numbers as JSON integers ("minimum": 0, not 0.0).
Json SchemaNumber(double x) {
  if (x == std::floor(x) && std::fabs(x) <= 9007199254740992.0) {
    return static_cast<std::int64_t>(x);
  }
  return x;
}

bool HasLo(const Rule& r) { return r.lo > -std::numeric_limits<double>::infinity(); }
bool HasHi(const Rule& r) { return r.hi < std::numeric_limits<double>::max(); }

Json NumberSchema(const Rule& r) {
  Json s = Json::object();
  if (r.integer) {
    s["type"] = "integer";
  } else if (r.null_is_inf) {
    s["type"] = {"number", "null"};
  } else {
    s["type"] = "number";
  }
  if (HasLo(r)) s[r.lo_open ? "exclusiveMinimum" : "minimum"] = SchemaNumber(r.lo);
  if (HasHi(r)) s[r.hi_open ? "exclusiveMaximum" : "maximum"] = SchemaNumber(r.hi);
  return s;
}

Json Vector3Schema(const Rule& r) {
  return Json{{"type", "array"}, {"items", NumberSchema(r)}, {"minItems", 3}, {"maxItems", 3}};
}

Json StringSchema(const StringRule& r) {
  Json s = {{"type", "string"}};
  if (!r.one_of.empty()) s["enum"] = r.one_of;
  if (!r.pattern.empty()) s["pattern"] = r.pattern;
  return s;
}

std::string Join(const std::vector<std::string>& parts, const std::string& sep) {
  std::string out;
  for (const std::string& p : parts) {
    if (p.empty()) continue;
    out += (out.empty() ? "" : sep) + p;
  }
  return out;
}

/// The names a string may take, as the reference writes them. A long list (the NLopt
/// algorithms) is left to the schema and the KeyDoc's rule.
std::string NamesText(const std::vector<std::string>& names) {
  if (names.empty()) return "";
  if (names.size() > 12) {
    return "one of " + std::to_string(names.size()) + " names (the schema lists them)";
  }
  std::vector<std::string> quoted;
  for (const std::string& n : names) quoted.push_back("`" + n + "`");
  if (quoted.size() == 1) return quoted[0];
  std::string out = "one of ";
  for (size_t i = 0; i < quoted.size(); ++i) {
    out += (i == 0 ? "" : (i + 1 == quoted.size() ? " or " : ", ")) + quoted[i];
  }
  return out;
}

std::string ListText(const ListRule& l) {
  std::string n;
  if (l.max_items == 0) {
    n = l.min_items <= 1 ? "non-empty" : "at least " + std::to_string(l.min_items);
  } else {
    n = std::to_string(l.min_items) + " to " + std::to_string(l.max_items);
  }
  return n + (l.unique ? ", each at most once" : "");
}

}  // namespace

std::string DefaultText(const nlohmann::json& v) {
  if (v.is_number_float()) return ShowNumber(v.get<double>());
  if (v.is_array()) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + DefaultText(v[i]);
    return out + "]";
  }
  if (v.is_object()) {
    std::string out = "{";
    bool first = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      out += (first ? "" : ", ") + nlohmann::json(it.key()).dump() + ": " + DefaultText(*it);
      first = false;
    }
    return out + "}";
  }
  return v.dump();
}

std::string RuleText(const Rule& r) {
  std::string text;
  if (HasLo(r) && HasHi(r)) {
    text = std::string("in ") + (r.lo_open ? "(" : "[") + BoundText(r.lo) + ", " +
           BoundText(r.hi) + (r.hi_open ? ")" : "]");
  } else if (HasLo(r)) {
    text = std::string(r.lo_open ? "> " : ">= ") + BoundText(r.lo);
  } else if (HasHi(r)) {
    text = std::string(r.hi_open ? "< " : "<= ") + BoundText(r.hi);
  }
  if (r.null_is_inf) text += text.empty() ? "or null (none)" : ", or null (none)";
  return text;
}

namespace {
bool type_is_object(const std::string& type) {
  return type == "object" || type == "array of objects";
}
}  // namespace

size_t SchemaWriter::AddRow(const std::string& key, const std::string& type,
                            const std::string& def, const std::string& rule,
                            const KeyDoc& doc) {
  KeyRow row;
  row.path = PathOf(key);
  row.type = type;
  row.unit = doc.unit;
  row.default_value = doc.default_text.empty() ? def : doc.default_text;
  row.default_words = !doc.default_text.empty() || def == "—";
  // Below an array whose items take their defaults from elsewhere (the explicit scenarios,
  // from the top level), that is every key's default, but for a direct key of the items
  // that says its own.
  const bool direct = path_.size() >= 2 && path_.compare(path_.size() - 2, 2, "[]") == 0;
  if (!items_default_.empty() && !type_is_object(type) && !(direct && !doc.default_text.empty())) {
    row.default_value = items_default_;
    row.default_words = true;
  }
  row.rule = Join({rule, doc.rule}, "; ");
  row.meaning = doc.meaning;
  rows_->push_back(row);
  return rows_->size() - 1;
}

void SchemaWriter::Describe(Json* schema, const KeyDoc& doc) {
  if (doc.meaning.empty()) return;
  (*schema)["description"] = doc.meaning + (doc.unit.empty() ? "" : " [" + doc.unit + "]");
}

void SchemaWriter::Number(const std::string& key, double* x, const Rule& rule,
                          const KeyDoc& doc) {
  const nlohmann::json def =
      std::isinf(*x) && rule.null_is_inf ? nlohmann::json(nullptr) : nlohmann::json(*x);
  AddRow(key, rule.null_is_inf ? "number or null" : "number", DefaultText(def), RuleText(rule),
         doc);
  Json s = NumberSchema(rule);
  Describe(&s, doc);
  properties_[key] = s;
}

void SchemaWriter::Integer(const std::string& key, long* x, const Rule& rule,
                           const KeyDoc& doc) {
  Rule r = rule;
  r.integer = true;
  AddRow(key, "integer", std::to_string(*x), RuleText(r), doc);
  Json s = NumberSchema(r);
  Describe(&s, doc);
  properties_[key] = s;
}

void SchemaWriter::Bool(const std::string& key, bool* x, const KeyDoc& doc) {
  AddRow(key, "boolean", *x ? "true" : "false", "", doc);
  Json s = {{"type", "boolean"}};
  Describe(&s, doc);
  properties_[key] = s;
}

void SchemaWriter::String(const std::string& key, std::string* x, const StringRule& rule,
                          const KeyDoc& doc) {
  AddRow(key, "string", nlohmann::json(*x).dump(), NamesText(rule.one_of), doc);
  Json s = StringSchema(rule);
  Describe(&s, doc);
  properties_[key] = s;
}

void SchemaWriter::StringList(const std::string& key, std::vector<std::string>* x,
                              const StringRule& items, const ListRule& list,
                              const KeyDoc& doc) {
  const std::string names = NamesText(items.one_of);
  AddRow(key, "array of strings", DefaultText(nlohmann::json(*x)),
         Join({ListText(list), names.empty() ? "" : "each " + names}, "; "), doc);
  Json s = {{"type", "array"}, {"items", StringSchema(items)}};
  s["minItems"] = list.min_items;
  if (list.max_items > 0) s["maxItems"] = list.max_items;
  if (list.unique) s["uniqueItems"] = true;
  Describe(&s, doc);
  properties_[key] = s;
}

void SchemaWriter::Vector3(const std::string& key, Vec3* x, const Rule& rule,
                           const KeyDoc& doc) {
  const std::string r = RuleText(rule);
  AddRow(key, "[3 numbers]", DefaultText(nlohmann::json::array({(*x)[0], (*x)[1], (*x)[2]})),
         r.empty() ? "" : "each " + r, doc);
  Json s = Vector3Schema(rule);
  Describe(&s, doc);
  properties_[key] = s;
}

void SchemaWriter::Interval(const std::string& key, Range* x, const Rule& rule,
                            const KeyDoc& doc) {
  const nlohmann::json def =
      x->lo == x->hi ? nlohmann::json(x->lo) : nlohmann::json::array({x->lo, x->hi});
  AddRow(key, "number or [min, max]", DefaultText(def),
         Join({RuleText(rule), "min <= max"}, "; "), doc);
  const Json number = NumberSchema(rule);
  Json s = {{"anyOf",
             {number,
              {{"type", "array"}, {"items", number}, {"minItems", 2}, {"maxItems", 2}}}}};
  Describe(&s, doc);
  properties_[key] = s;
}

void SchemaWriter::Interval3(const std::string& key, Range3* x, const Rule& rule,
                             const KeyDoc& doc) {
  const std::string r = RuleText(rule);
  const std::string box_rule = Join(
      {"both `min` and `max`, min <= max on each axis", r.empty() ? "" : "each " + r}, "; ");
  const size_t row = AddRow(key, "object", "—", box_rule, doc);
  (*rows_)[row].object = true;
  SchemaWriter box(PathOf(key), rows_);
  box.items_default_ = items_default_;
  box.Vector3("min", &x->lo, rule, {doc.unit, "the lower corner", "", doc.default_text});
  box.Vector3("max", &x->hi, rule, {doc.unit, "the upper corner", "", doc.default_text});
  box.Require("min", "");
  box.Require("max", "");
  Json s = box.Finish();
  Describe(&s, doc);
  properties_[key] = s;
}

void SchemaWriter::Object(const std::string& key, const std::function<void(SchemaWriter*)>& visit,
                          const KeyDoc& doc) {
  const size_t row = AddRow(key, "object", "—", "", doc);
  (*rows_)[row].object = true;
  SchemaWriter sub(PathOf(key), rows_);
  sub.items_default_ = items_default_;
  visit(&sub);
  Json s = sub.Finish();
  Describe(&s, doc);
  properties_[key] = s;
}

SchemaWriter::Json SchemaWriter::Finish() const {
  Json s = {{"type", "object"}, {"properties", properties_}, {"additionalProperties", false}};
  if (!required_.empty()) s["required"] = required_;
  std::vector<Json> conditions;
  for (const Json& any : any_of_) conditions.push_back({{"anyOf", any}});
  for (const auto& e : exclusive_) {
    conditions.push_back({{"not", {{"required", {e.first, e.second}}}}});
  }
  for (const Json& c : conditions_) conditions.push_back(c);
  if (conditions.size() == 1) {
    for (auto it = conditions[0].begin(); it != conditions[0].end(); ++it) s[it.key()] = *it;
  } else if (conditions.size() > 1) {
    s["allOf"] = conditions;
  }
  return s;
}

std::vector<KeyRow> ConfigKeyRows() {
  std::vector<KeyRow> rows;
  Config c;
  SchemaWriter root("", &rows);
  VisitConfig(&root, &c);
  return rows;
}

std::string ConfigSchemaText() {
  std::vector<KeyRow> rows;
  Config c;
  SchemaWriter root("", &rows);
  VisitConfig(&root, &c);
  Json schema = {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
                 {"$id", "https://ringtune.invalid/schemas/config.schema.json"},
                 {"title", "ringtune config"},
                 {"description",
                  "A ringtune config (configs/*.json, pick --format config, the \"config\" of "
                  "every report). Every key is optional: an absent one takes its default. "
                  "Generated by `ringtune config schema` from the loader's section visitors; "
                  "the loader also checks the rules between keys (docs/config.md)."}};
  const Json body = root.Finish();
  for (auto it = body.begin(); it != body.end(); ++it) schema[it.key()] = *it;
  return schema.dump(2) + "\n";
}

namespace {

std::string Cell(const std::string& text) {
  std::string out;
  for (char ch : text) {
    if (ch == '|') out += "\\|";
    else if (ch == '\n') out += ' ';
    else out += ch;
  }
  return out.empty() ? "—" : out;
}

const char* const kIntroduction = R"(# Config reference

A config is one JSON object, and every key of it is optional. A run's config is layered:
the built-in defaults (the paper's example, [model.md](model.md)), then the config it is given
(a file, or `builtin:NAME`, one of `configs/*.json` embedded in the binary), then each
`--set path=value` in the order given ([commands.md](commands.md)). Every layer goes through
the same validation. `ringtune config show CONFIG --resolved` prints the result, every key with
its value, as every report records it.

The loader rejects an unknown key, with a suggestion when a known key is close, and every error
names the JSON path, the value and the rule it breaks: `sim.dt: -0.01 must be > 0`,
`leader.sped: unknown key (did you mean "speed"?)`. JSON null means "none" where a key allows
it. The symbols of the meanings (p_l, Rr, ubar, mu1, ...) are those of [model.md](model.md).

**Paths.** A key is written with its full dotted path: `controller.ubar` is the key `ubar` of
the object `controller`. `[]` stands for every element of an array of objects:
`scenarios.explicit[].name` is the `name` of each explicit scenario. `--set` writes an array
element by its index (`--set scenarios.generators.0.count=4`, `--set controller.ubar.1=7`),
and error messages write it in brackets (`tuner.constraints[0].metric`).

**Columns.** *type* is the JSON type, `[3 numbers]` an array of three (x, y, z: the inertial
frame has z up). *rule* is what the loader accepts for the key alone, then the rules between
keys, most of which `schemas/config.schema.json` does not express (the loader checks all).
*default* is the value of a key that a config leaves out.

This page and `schemas/config.schema.json` are generated from the loader's section visitors
(`tuner/config/sections*.h`) by `ringtune config reference` and `ringtune config schema`, and
the test suite checks that the committed files are their output.
)";

}  // namespace

std::string ConfigReferenceText() {
  const std::vector<KeyRow> rows = ConfigKeyRows();
  std::string out = kIntroduction;
  const std::string header =
      "| key | type | unit | default | rule | meaning |\n|---|---|---|---|---|---|\n";
  auto line = [](const KeyRow& r) {
    const std::string def = r.default_words ? r.default_value : "`" + r.default_value + "`";
    return "| `" + r.path + "` | " + Cell(r.type) + " | " + Cell(r.unit) + " | " + Cell(def) +
           " | " + Cell(r.rule) + " | " + Cell(r.meaning) + " |\n";
  };
  // The top level's own keys, then one section per top-level object.
  out += "\n## Top level\n\n" + header;
  for (const KeyRow& r : rows) {
    if (r.path.find('.') == std::string::npos && !r.object) out += line(r);
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    const KeyRow& s = rows[i];
    if (!s.object || s.path.find('.') != std::string::npos) continue;
    out += "\n## `" + s.path + "`\n\n";
    if (!s.meaning.empty()) out += s.meaning + ".\n";
    if (!s.rule.empty()) out += "\n" + s.rule + ".\n";
    out += "\n" + header;
    const std::string prefix = s.path + ".";
    for (const KeyRow& r : rows) {
      if (r.path.compare(0, prefix.size(), prefix) == 0) out += line(r);
    }
  }
  return out;
}

}  // namespace ringtune
