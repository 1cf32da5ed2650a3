// `ringtune scenarios` against the library's resolution of the same batch.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"
#include "ringtune/config/config.h"
#include "ringtune/eval/scenarios.h"

namespace ringtune {
namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;

TEST(CliScenarios, PrintsOneRowPerScenarioAndWritesJson) {
  const std::string config = std::string(RINGTUNE_TEST_DATA) + "/scenarios_mixed.json";
  const std::string dir = ScratchDir("scen");
  const auto r = RunRingtune("scenarios " + config + " --json " + dir + "/s.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto list = ResolveScenarios(LoadConfig(config));
  ASSERT_EQ(list.size(), 1u + 2u + 6u + 3u);

  std::vector<std::string> lines;
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  // Title, column header, one row per scenario, units footnote.
  ASSERT_EQ(lines.size(), list.size() + 3) << r.out;
  EXPECT_EQ(lines[0], "scenarios_mixed: 12 scenarios");
  for (size_t i = 0; i < list.size(); ++i) {
    std::istringstream row(lines[2 + i]);
    std::string index, name, kind;
    row >> index >> name >> kind;
    EXPECT_EQ(index, std::to_string(i));
    EXPECT_EQ(name, list[i].name);
    EXPECT_EQ(kind, LeaderKindName(list[i].leader.kind));
  }

  const auto j = nlohmann::json::parse(ReadAll(dir + "/s.json"));
  EXPECT_EQ(j.at("schema"), "ringtune.scenarios/1");
  EXPECT_EQ(j.at("config"), "scenarios_mixed");
  ASSERT_EQ(j.at("scenarios").size(), list.size());
  for (size_t i = 0; i < list.size(); ++i) EXPECT_EQ(j["scenarios"][i], ScenarioJson(list[i])) << i;

  // A config error exits 2 with the message and writes nothing.
  const auto bad = RunRingtune("scenarios " + config + " --set scenarios.generators.0.count=0");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err,
            "ringtune: config error: scenarios.generators[0].count: 0 must be in [1, 100000]\n");
  EXPECT_TRUE(bad.out.empty());
}

}  // namespace
}  // namespace ringtune

namespace ringtune {
namespace {

// Regression: an explicit scenario may switch back to an inertial position when the base
// scenario uses a leader-frame offset.

}  // namespace
}  // namespace ringtune
