// libFuzzer target: config loading and validation, including --set overrides.
//
// Input layout: everything before the first blank line ("\n\n") is a list of --set
// assignments, one per line (empty lines skipped); everything after it is the config's JSON
// text. An input without a blank line is JSON text only, with no overrides.
//
// The contract under test (README "What ringtune guarantees"): a config either loads, or
// ParseConfig throws ringtune::ConfigError. Any other exception, a crash, a sanitizer report
// or a hang is a finding. A config that loads must also
//   - reload from its resolved JSON to the same resolved JSON (reports and journals embed it),
//   - resolve into a scenario batch whose plants can be built and whose leaders can be
//     evaluated at t = 0 (only for small batches, to keep each input fast).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/eval/scenarios.h"

namespace {

void SplitInput(const std::string& input, std::vector<std::string>* overrides,
                std::string* text) {
  const size_t blank = input.find("\n\n");
  if (blank == std::string::npos) {
    *text = input;
    return;
  }
  *text = input.substr(blank + 2);
  size_t start = 0;
  while (start < blank) {
    size_t end = input.find('\n', start);
    if (end == std::string::npos || end > blank) end = blank;
    if (end > start) overrides->push_back(input.substr(start, end - start));
    start = end + 1;
  }
}

[[noreturn]] void Finding(const char* what) {
  std::fprintf(stderr, "config_fuzzer: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> overrides;
  std::string text;
  SplitInput(input, &overrides, &text);

  ringtune::Config config;
  try {
    config = ringtune::ParseConfig(text, "fuzz", overrides);
  } catch (const ringtune::ConfigError&) {
    return 0;  // the documented way to reject a config
  }

  // The resolved config must load again, to itself.
  try {
    const ringtune::Config again = ringtune::ConfigFromJson(config.resolved, "other");
    if (again.resolved != config.resolved) Finding("resolved config does not round-trip");
  } catch (const ringtune::ConfigError& e) {
    std::fprintf(stderr, "config_fuzzer: resolved config rejected: %s\n", e.what());
    std::abort();
  }

  // A small batch must resolve into plants.
  long total = config.scenarios.include_base ? 1 : 0;
  total += static_cast<long>(config.scenarios.explicit_list.size());
  for (const ringtune::GeneratorSpec& g : config.scenarios.generators) total += g.count;
  if (total <= 64) {
    const std::vector<ringtune::ScenarioSpec> batch = ringtune::ResolveScenarios(config);
    if (static_cast<long>(batch.size()) != total) Finding("batch size differs from the config");
    for (const ringtune::ScenarioSpec& s : batch) {
      const ringtune::Plant plant = ringtune::MakePlant(config, s);
      (void)plant.leader.Eval(0.0);
    }
  }
  return 0;
}
