// The config's JSON Schema and its reference page, both generated from the section visitors
// (sections.h) by SchemaWriter: `ringtune config schema` prints ConfigSchemaText(), which is
// schemas/config.schema.json, and `ringtune config reference` prints ConfigReferenceText(),
// which is docs/config.md. Private to ringtune (the CLI).
#pragma once

#include <string>
#include <vector>

#include "tuner/config/schema_writer.h"

namespace ringtune {

/// Every key of the config, in visiting order, with what the reference says of it.
std::vector<KeyRow> ConfigKeyRows();

/// The JSON Schema (draft 2020-12) of a config: pretty-printed with a 2-space indent, keys in
/// visiting order, and a trailing newline.
std::string ConfigSchemaText();

/// The Markdown config reference: an introduction, then one table per section.
std::string ConfigReferenceText();

}  // namespace ringtune
