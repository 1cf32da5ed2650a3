// ringtune config show SOURCE [--resolved] [--set k=v ...]
// ringtune config list
//
// `show builtin:NAME` prints an embedded config's text as shipped (configs/NAME.json), to copy
// and edit; `show FILE` prints the file. --resolved (or any --set) prints the fully resolved
// config instead: every field, defaults included, as reports record it. `list` prints the
// names of the embedded configs.
#include <fmt/format.h>

#include <memory>

#include "ringtune/config/config.h"
#include "ringtune/config/json.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"
#include "tuner/config/schema.h"

namespace ringtune {

namespace {

struct ConfigShowOptions {
  std::string source;
  std::vector<std::string> sets;
  bool resolved = false;
};

int RunShow(const ConfigShowOptions& o) {
  // Loading validates the config (and names an unknown builtin with the list of names).
  const Config config = LoadConfig(o.source, o.sets);
  if (o.resolved || !o.sets.empty()) {
    std::fputs((config.resolved.dump(2) + "\n").c_str(), stdout);
    return kExitOk;
  }
  if (o.source.rfind("builtin:", 0) == 0) {
    std::fputs(BuiltinConfigText(o.source.substr(8)).c_str(), stdout);
    return kExitOk;
  }
  // The text as written (it loaded above); read again with the one bounded reader.
  const std::string text = ReadInputFile(o.source, "cannot read config '" + o.source + "': ");
  std::fwrite(text.data(), 1, text.size(), stdout);
  return kExitOk;
}

}  // namespace

void AddConfigCommand(CLI::App* app, int* status) {
  CLI::App* cmd = app->add_subcommand("config", "Show a config (builtin:NAME or a file), list the builtins");
  cmd->require_subcommand(1);
  auto o = std::make_shared<ConfigShowOptions>();
  CLI::App* show = cmd->add_subcommand("show", "Print a config: builtin:NAME as shipped, or a file");
  show->add_option("SOURCE", o->source, "builtin:NAME or a config file")->required();
  AddSetOption(show, &o->sets);
  show->add_flag("--resolved", o->resolved, "Print the resolved config (every field, defaults included)");
  show->callback([o, status]() { *status = RunShow(*o); });
  CLI::App* list = cmd->add_subcommand("list", "Print the names of the builtin configs");
  list->callback([status]() {
    for (const std::string& n : BuiltinConfigNames()) std::printf("builtin:%s\n", n.c_str());
    *status = kExitOk;
  });
  // The config's JSON Schema and its Markdown reference, both generated from the loader's
  // section visitors: schemas/config.schema.json and docs/config.md are their output.
  cmd->add_subcommand("schema", "Print the config's JSON Schema (schemas/config.schema.json)")
      ->callback([status]() {
        std::fputs(ConfigSchemaText().c_str(), stdout);
        *status = kExitOk;
      });
  cmd->add_subcommand("reference", "Print the config reference in Markdown (docs/config.md)")
      ->callback([status]() {
        std::fputs(ConfigReferenceText().c_str(), stdout);
        *status = kExitOk;
      });
}

}  // namespace ringtune
