// Every kind of output ringtune writes, validated against its JSON Schema in schemas/ with
// Debian's python3-jsonschema (tests/validate_json.py): a missing validator fails these tests,
// it never skips them. The reports of tune and sanity, evaluate --json, simulate --json,
// pick --format json/config and config show are validated where the tests of
// cli_pick_test.cc and cli_sanity_gate_test.cc write them; here: compare, scenarios,
// evaluate --stdin lines, the shipped configs and the committed results.
#include <gtest/gtest.h>

#include <dirent.h>

#include <string>
#include <vector>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::ValidateJson;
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

}  // namespace
