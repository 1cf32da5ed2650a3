// Loading: a file, an embedded config or JSON text, plus --set overrides, read through the
// section visitors and checked by the IsValid() boundaries.
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"
#include "tuner/config/json_text.h"
#include "tuner/config/sections.h"

namespace ringtune {

namespace {

void WriteResolved(Config* c) {
  c->resolved = nlohmann::json::object();
  JsonWriter writer(&c->resolved);
  VisitConfig(&writer, c);
}

}  // namespace

Config ConfigFromJson(const nlohmann::json& doc, const std::string& default_name) {
  if (!doc.is_object()) throw ConfigError("config: " + Show(doc) + " must be a JSON object");
  Config c;
  JsonReader reader(&doc, "");
  VisitConfig(&reader, &c);
  reader.Finish();
  Validate(c);
  if (c.name.empty()) c.name = default_name;
  for (size_t i = 0; i < c.scenarios.explicit_list.size(); ++i) {
    if (c.scenarios.explicit_list[i].name.empty())
      c.scenarios.explicit_list[i].name = "explicit-" + std::to_string(i);
  }

  WriteResolved(&c);
  return c;
}

void Resolve(Config* c) {
  Validate(*c);
  WriteResolved(c);
}

Config ParseConfig(const std::string& text, const std::string& origin,
                   const std::vector<std::string>& overrides) {
  try {
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
      throw ConfigError(origin + ": empty config (a config is a JSON object; {} gives the "
                                 "paper's defaults)");
    }
    nlohmann::json doc;
    try {
      doc = ParseJson(text, origin, "");
    } catch (const nlohmann::json::parse_error& e) {
      throw ConfigError(origin + ": not valid JSON: " + CleanJsonError(e.what()) +
                        NonFiniteLiteralHint(text, e.byte));
    } catch (const nlohmann::json::exception& e) {
      throw ConfigError(origin + ": not valid JSON: " + CleanJsonError(e.what()));
    }
    // Before any override, so that a root that is not an object is reported as such.
    if (!doc.is_object()) throw ConfigError("config: " + Show(doc) + " must be a JSON object");
    for (const std::string& o : overrides) ApplyOverride(o, &doc);
    return ConfigFromJson(doc, ValidUtf8(StemOf(origin)));
  } catch (const ConfigError& e) {
    // Messages may quote raw bytes (a file name, a parse error's "last read"); keep them
    // valid UTF-8 so that they can be embedded in JSON.
    const std::string what = e.what();
    const std::string clean = ValidUtf8(what);
    if (clean == what) throw;
    throw ConfigError(clean);
  }
}

Config LoadConfig(const std::string& source, const std::vector<std::string>& overrides) {
  if (source.rfind("builtin:", 0) == 0) {
    const std::string name = source.substr(8);
    const std::string text = BuiltinConfigText(name);
    if (text.empty()) {
      std::string list;
      for (const std::string& n : BuiltinConfigNames()) list += (list.empty() ? "" : ", ") + n;
      throw ConfigError("unknown builtin config '" + ValidUtf8(name) + "' (builtin configs: " +
                        list + ")");
    }
    return ParseConfig(text, source, overrides);
  }
  std::string text;
  try {
    text = ReadFile(source);
  } catch (const ConfigError& e) {
    throw ConfigError(ValidUtf8(e.what()));
  }
  return ParseConfig(text, source, overrides);
}

}  // namespace ringtune
