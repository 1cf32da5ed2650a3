// Every kind of output ringtune writes, validated against its JSON Schema in schemas/ with
// Debian's python3-jsonschema (tests/validate_json.py): a missing validator fails these tests,
// it never skips them. The reports of tune and sanity, evaluate --json, simulate --json,
// pick --format json/config and config show are validated where the tests of
// cli_pick_test.cc and cli_sanity_gate_test.cc write them; here: compare, scenarios,
// evaluate --stdin lines, the shipped configs and the committed results. The config schema and
// the config reference are the output of `ringtune config schema` and `config reference`, and
// the schema gives the loader's verdict on configs.
#include <gtest/gtest.h>

#include <dirent.h>

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::ValidateJson;
using ringtune_test::ValidateJsonIn;
using ringtune_test::WriteText;

std::vector<std::string> JsonFilesIn(const std::string& dir) {
  std::vector<std::string> files;
  if (DIR* d = opendir(dir.c_str())) {
    while (const dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".json") files.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  return files;
}

TEST(Schemas, TheValidatorRunsAndRejectsWhatBreaksASchema) {
  const std::string dir = ScratchDir("schema");
  WriteText(dir + "/sim.json", R"({"schema": "ringtune.simulate/1", "steps": "many"})");
  EXPECT_EQ(ValidateJson(dir + "/sim.json"), 1);
  WriteText(dir + "/unknown.json", R"({"schema": "ringtune.nothing/1"})");
  EXPECT_EQ(ValidateJson(dir + "/unknown.json"), 1);
  // A config with an unknown key, or a gain of the wrong type, fails the config schema.
  WriteText(dir + "/c1.json", R"({"tuner": {"budgte": 10}})");
  EXPECT_EQ(ValidateJson("--schema config.schema.json " + dir + "/c1.json"), 1);
  WriteText(dir + "/c2.json", R"({"gains": {"mu1": "ten"}})");
  EXPECT_EQ(ValidateJson("--schema config.schema.json " + dir + "/c2.json"), 1);
  WriteText(dir + "/c3.json", R"({"gains": {"mu1": 10}, "sanity": {"on_max_wall_time": "warn"}})");
  EXPECT_EQ(ValidateJson("--schema config.schema.json " + dir + "/c3.json"), 0);
}

TEST(Schemas, ShippedConfigsAndCommittedResultsAreValid) {
  const std::string src = RINGTUNE_SOURCE_DIR;
  std::string configs;
  for (const std::string& f : JsonFilesIn(src + "/configs")) configs += " " + f;
  for (const std::string& f : JsonFilesIn(src + "/tests/data")) configs += " " + f;
  ASSERT_FALSE(configs.empty());
  EXPECT_EQ(ValidateJson("--schema config.schema.json" + configs), 0) << configs;
  std::string results;
  for (const std::string& f : JsonFilesIn(src + "/results")) results += " " + f;
  if (!results.empty()) {
    EXPECT_EQ(ValidateJson(results), 0) << results;
  }
}

TEST(Schemas, CompareScenariosAndStdinLinesAreValid) {
  const std::string dir = ScratchDir("schema-out");
  auto r = RunRingtune("compare builtin:paper_case2_damped --budget 8 --threads 2 --set sim.T=20 "
                       "--set 'tuner.drivers=[\"nlopt\"]' --set tuner.scalarization.divisions=1 "
                       "--out " + dir + "/c.json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ValidateJson(dir + "/c.json"), 0);
  r = RunRingtune("scenarios builtin:ci_sanity --json " + dir + "/s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(ValidateJson(dir + "/s.json"), 0);
  r = RunRingtune("evaluate builtin:ci_sanity --set sim.T=5 --stdin --threads 1",
                  "{\"mu1\": 3}\n{\"mux\": 1}\n\n{\"vref_max\": null}\n");
  ASSERT_EQ(r.status, 0) << r.err;
  WriteText(dir + "/lines.jsonl", r.out);
  EXPECT_EQ(ValidateJson("--lines --schema evaluate-line.schema.json " + dir + "/lines.jsonl"), 0)
      << r.out;
  // A result line without its aggregate is not valid.
  WriteText(dir + "/bad.jsonl", "{\"line\": 1, \"gains\": {}, \"settled\": 0, \"diverged\": 0}\n");
  EXPECT_EQ(ValidateJson("--lines --schema evaluate-line.schema.json " + dir + "/bad.jsonl"), 1);
}

const char* const kRegenerate =
    "\nregenerate: ringtune config schema > schemas/config.schema.json; "
    "ringtune config reference > docs/config.md";

TEST(ConfigSchema, TheCommittedSchemaIsTheGeneratedOne) {
  const auto r = RunRingtune("config schema");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string committed =
      ReadAll(std::string(RINGTUNE_SOURCE_DIR) + "/schemas/config.schema.json");
  ASSERT_FALSE(committed.empty());
  EXPECT_TRUE(r.out == committed) << "schemas/config.schema.json differs from `ringtune config "
                                     "schema`" << kRegenerate;
  // Pretty-printed with a 2-space indent and a trailing newline, a valid JSON document.
  EXPECT_EQ(r.out.substr(0, 5), "{\n  \"");
  EXPECT_EQ(r.out.back(), '\n');
  const nlohmann::json schema = nlohmann::json::parse(r.out);
  EXPECT_EQ(schema["properties"]["sim"]["properties"]["dt"]["exclusiveMinimum"], 0);
  EXPECT_EQ(schema["properties"]["tuner"]["additionalProperties"], false);
}

TEST(ConfigSchema, TheCommittedReferenceIsTheGeneratedOne) {
  const auto r = RunRingtune("config reference");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string committed = ReadAll(std::string(RINGTUNE_SOURCE_DIR) + "/docs/config.md");
  ASSERT_FALSE(committed.empty());
  EXPECT_TRUE(r.out == committed) << "docs/config.md differs from `ringtune config reference`"
                                  << kRegenerate;
  // A row names the key by its full path, its unit, default and rule.
  EXPECT_NE(r.out.find("| `sim.dt` | number | s | `0.01` | > 0; <= `sim.T` |"), std::string::npos)
      << r.out.substr(0, 2000);
  EXPECT_NE(r.out.find("[commands.md](commands.md)"), std::string::npos);
  EXPECT_NE(r.out.find("[model.md](model.md)"), std::string::npos);
}

/// Every key path of a JSON object: "a.b" for key b of object a, "a[].b" for the key b of
/// the objects of array a.
void KeyPaths(const nlohmann::json& v, const std::string& prefix, std::vector<std::string>* out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      const std::string path = prefix.empty() ? it.key() : prefix + "." + it.key();
      out->push_back(path);
      KeyPaths(*it, path, out);
    }
  } else if (v.is_array()) {
    for (const nlohmann::json& e : v) KeyPaths(e, prefix + "[]", out);
  }
}

TEST(ConfigSchema, EveryKeyOfAResolvedConfigIsInTheReference) {
  const std::string page = ReadAll(std::string(RINGTUNE_SOURCE_DIR) + "/docs/config.md");
  ASSERT_FALSE(page.empty());
  const auto list = RunRingtune("config list");
  ASSERT_EQ(list.status, 0) << list.err;
  std::vector<std::string> sources;
  size_t start = 0;
  while (start < list.out.size()) {
    const size_t end = list.out.find('\n', start);
    sources.push_back(list.out.substr(start, end - start));
    start = end + 1;
  }
  ASSERT_GE(sources.size(), 3u) << list.out;
  // And the keys a resolved config writes only when they are not the default.
  const std::string dir = ScratchDir("schema-keys");
  WriteText(dir + "/rare.json", R"({
    "reference": {"feedforward": true},
    "follower": {"offset": [-30, 0, 0]},
    "leader": {"kind": "turn"},
    "tuner": {"fixed": {"mu2": 0}, "bounds": {"vref_max": {"min": 5, "max": 40}},
              "constraints": [{"metric": "settled_fraction", "min": 1},
                              {"metric": "overshoot", "max": 2}]},
    "compare": {"families": ["gradient", "damped", "damped_ff"]},
    "sanity": {"on_max_wall_time": "warn", "min_improvement": 0.1,
               "thresholds": [{"metric": "overshoot", "max": 1}]},
    "scenarios": {"explicit": [{"name": "x", "leader": {"kind": "sturn"}}],
                  "generators": [{"count": 2, "ring_radius": [5, 10],
                                  "ubar": {"min": [1, 1, 1], "max": [2, 2, 2]}}]}})");
  sources.push_back(dir + "/rare.json");
  size_t checked = 0;
  for (const std::string& source : sources) {
    const auto r = RunRingtune("config show " + source + " --resolved");
    ASSERT_EQ(r.status, 0) << source << ": " << r.err;
    std::vector<std::string> paths;
    KeyPaths(nlohmann::json::parse(r.out), "", &paths);
    for (const std::string& p : paths) {
      EXPECT_NE(page.find("`" + p + "`"), std::string::npos)
          << source << ": `" << p << "` is not in docs/config.md";
      ++checked;
    }
  }
  // The walk found the rare keys, so it would miss them if the page did.
  EXPECT_GT(checked, 200u);
  EXPECT_NE(page.find("`scenarios.generators[].ubar.min`"), std::string::npos);
  EXPECT_NE(page.find("`reference.feedforward`"), std::string::npos);
}

TEST(ConfigSchema, TheSchemaAndTheLoaderGiveTheSameVerdict) {
  const std::string dir = ScratchDir("schema-verdict");
  const auto schema = RunRingtune("config schema");
  ASSERT_EQ(schema.status, 0) << schema.err;
  // The generated schema alone, so that the verdicts are the generator's.
  ASSERT_EQ(system(("mkdir -p " + dir + "/schemas").c_str()), 0);
  WriteText(dir + "/schemas/config.schema.json", schema.out);
  const std::vector<std::pair<bool, std::string>> cases = {
      {true, R"({})"},
      {true, R"({"leader": {"kind": "sturn", "amplitude": 0.3, "period": 20}})"},
      {true, R"({"gains": {"vref_max": null}, "aggregation": {"default": "cvar:0.25"}})"},
      {true, R"({"tuner": {"budget": 3.0,
                           "constraints": [{"metric": "settled_fraction", "min": 1}]}})"},
      {true, R"({"compare": {"families": ["damped", "gradient_ff", "gradient"]}})"},
      {true, R"({"scenarios": {"generators": [{"count": 2, "ring_radius": [5, 10],
                 "ubar": {"min": [1, 1, 1], "max": [2, 2, 2]}}]}})"},
      // A leader key of its own kind, or of the kind it inherits from the top level.
      {true, R"({"leader": {"kind": "sturn", "gamma0": 0}})"},
      {true, R"({"leader": {"kind": "sturn"},
                 "scenarios": {"explicit": [{"leader": {"amplitude": 0.2}}]}})"},
      {false, R"({"leader": {"kind": "turn", "amplitude": 0.3}})"},
      {false, R"({"leader": {"kind": "sturn", "gamma0": 0.1}})"},
      {false, R"({"scenarios": {"explicit": [{"leader": {"kind": "straight", "turn_rate": 0.1}}]}})"},
      // Unknown keys, at every depth.
      {false, R"({"tuner": {"budgte": 10}})"},
      {false, R"({"leader": {"sped": 3}})"},
      {false, R"({"scenarios": {"explicit": [{"leader": {"climb_rate": 1}}]}})"},
      {false, R"({"scenarios": {"generators": [{"wind": {"gusts": 1}}]}})"},
      // Out of range.
      {false, R"({"sim": {"dt": -0.01}})"},
      {false, R"({"ring": {"radius": 0}})"},
      {false, R"({"leader": {"chi0": 7}})"},
      {false, R"({"tuner": {"budget": 0}})"},
      {false, R"({"tuner": {"scalarization": {"rho": 2}}})"},
      {false, R"({"scenarios": {"generators": [{"count": 0}]}})"},
      // Wrong types and shapes.
      {false, R"({"gains": {"mu1": "ten"}})"},
      {false, R"({"tuner": {"budget": 1.5}})"},
      {false, R"({"controller": {"ubar": [1, 2]}})"},
      {false, R"({"scenarios": {"generators": [{"ubar": [1, 2, 3]}]}})"},
      {false, R"({"sim": null})"},
      // Names, lists and required keys.
      {false, R"({"leader": {"kind": "zigzag"}})"},
      {false, R"({"aggregation": {"overshoot": "median"}})"},
      {false, R"({"tuner": {"objectives": ["settling_tme"]}})"},
      {false, R"({"tuner": {"objectives": ["overshoot", "overshoot"]}})"},
      {false, R"({"tuner": {"objectives": ["settling_time", "overshoot", "saturation_duration",
                 "f2_oscillation_energy", "control_effort"]}})"},
      {false, R"({"tuner": {"nlopt": {"algorithm": "LD_LBFGS"}}})"},
      {false, R"({"tuner": {"nlopt": {"local_algorithm": "GN_DIRECT"}}})"},
      {false, R"({"compare": {"families": ["gradient"]}})"},
      {false, R"({"compare": {"families": ["gradient", "gradient"]}})"},
      {false, R"({"tuner": {"constraints": [{"metric": "overshoot"}]}})"},
      {false, R"({"tuner": {"bounds": {"mu1": {"min": 1}}}})"},
      {false, R"({"sanity": {"thresholds": [{"metric": "settled_fraction", "max": 1}]}})"},
      {false, R"({"follower": {"position": [0, 0, 0], "offset": [1, 1, 1]}})"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string file = dir + "/c" + std::to_string(i) + ".json";
    WriteText(file, cases[i].second);
    const auto load = RunRingtune("config show " + file + " --resolved");
    const int valid = ValidateJsonIn(dir + "/schemas", "--schema config.schema.json " + file);
    ASSERT_NE(valid, 2) << "the validator could not run";
    EXPECT_EQ(load.status == 0, cases[i].first) << cases[i].second << "\n" << load.err;
    EXPECT_EQ(valid == 0, cases[i].first) << cases[i].second;
  }
}

}  // namespace
