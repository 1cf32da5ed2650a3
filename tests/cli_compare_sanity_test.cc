// `ringtune compare` and `ringtune sanity`, run as a user runs them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;

// The paper's claim on its own example: at the paper's gains the damped reference (case 2)
// beats the capped gradient one (case 1) on overshoot, saturation and f2 oscillation.
TEST(CliCompare, ConfiguredVerdictOnThePapersExampleIsDamped) {
  const std::string dir = ScratchDir("cmp");
  const auto r = RunRingtune(
      "compare builtin:paper_case2_damped --budget 20 --threads 2 --set sim.T=30 "
      "--set 'tuner.drivers=[\"nlopt\"]' --set tuner.scalarization.divisions=1 --out " +
      dir + "/c.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/c.json"));
  EXPECT_EQ(j.at("schema"), "ringtune.compare/1");
  const auto& v = j.at("configured").at("verdict");
  EXPECT_EQ(v.at("overshoot"), "damped");
  EXPECT_EQ(v.at("saturation_duration"), "damped");
  EXPECT_EQ(v.at("f2_oscillation_energy"), "damped");
  // The configured gains are the paper's two cases.
  const auto& g = j.at("configured").at("gradient").at("gains");
  EXPECT_EQ(g.at("mu2"), 0.0);
  EXPECT_EQ(g.at("vref_max"), 20.0);
  EXPECT_TRUE(j.at("configured").at("damped").at("gains").at("vref_max").is_null());
  EXPECT_EQ(j.at("configured").at("damped").at("gains").at("mu2"), 2.0);
  // Case 2 has no f2 oscillation; case 1 has.
  EXPECT_EQ(j.at("configured").at("damped").at("objectives").at("f2_oscillation_energy"), 0.0);
  EXPECT_GT(j.at("configured").at("gradient").at("objectives").at("f2_oscillation_energy").get<double>(), 0.0);
  // Both families were tuned with the same budget; the gradient family kept mu2 = 0.
  ASSERT_EQ(j.at("families").size(), 2u);
  EXPECT_EQ(j.at("families")[0].at("name"), "gradient");
  EXPECT_EQ(j.at("families")[1].at("name"), "damped");
  for (const auto& p : j.at("families")[0].at("pareto")) EXPECT_EQ(p.at("gains").at("mu2"), 0.0);
  for (const auto& p : j.at("families")[1].at("pareto")) EXPECT_TRUE(p.at("gains").at("vref_max").is_null());
  EXPECT_LE(j.at("families")[0].at("evaluations").get<long>(), 20);
  // One normalisation for both hypervolumes.
  EXPECT_EQ(j.at("families")[0].at("hypervolume").at("normalization"),
            j.at("families")[1].at("hypervolume").at("normalization"));
  EXPECT_NE(r.out.find("configured gains"), std::string::npos) << r.out;
}

TEST(CliSanity, PassesOnTheShippedConfig) {
  const std::string dir = ScratchDir("san");
  const auto r2 = RunRingtune(std::string("sanity ") + RINGTUNE_SOURCE_DIR +
                              "/configs/ci_sanity.json --threads 2 --out " + dir + "/s.json");
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_NE(r2.out.find("sanity: PASS"), std::string::npos) << r2.out;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/s.json"));
  EXPECT_EQ(j.at("schema"), "ringtune.pareto/1");
  EXPECT_LT(j.at("wall_time_s").get<double>(), 60.0);
  // The gate passed through a point the search found, not through the baseline's gains, and
  // by a margin; the report says which point and validates against its schema.
  const auto& s = j.at("sanity");
  EXPECT_TRUE(s.at("passed").get<bool>());
  EXPECT_FALSE(s.at("point").at("is_baseline_gains").get<bool>());
  EXPECT_NE(s.at("point").at("id"), 0);
  bool improved = false;
  for (const auto& c : s.at("checks")) {
    EXPECT_TRUE(c.at("passed").get<bool>()) << c.dump();
    if (c.at("name") == "improves_on_baseline") improved = c.at("margin").get<double>() > 0;
  }
  EXPECT_TRUE(improved) << s.dump();
  EXPECT_NE(r2.out.find("sanity: passing point: pareto["), std::string::npos) << r2.out;
  EXPECT_EQ(ringtune_test::ValidateJson(dir + "/s.json"), 0);
}

TEST(CliSanity, ImpossibleThresholdFailsAndSaysByHowMuch) {
  const auto r = RunRingtune(
      "sanity builtin:ci_sanity --threads 2 --set tuner.budget=30 "
      "--set 'sanity.thresholds=[{\"metric\": \"settling_time\", \"max\": 0.5}]'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("sanity: FAIL: thresholds: no front point meets them all; the closest, "
                       "pareto["),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("settling_time = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("> 0.5 (over by "), std::string::npos) << r.err;
}

TEST(CliSanity, WallTimeLimitIsChecked) {
  const auto r = RunRingtune("sanity builtin:ci_sanity --threads 2 --set tuner.budget=10 "
                             "--set sanity.max_wall_time_s=1e-9");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("sanity: FAIL: wall time: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("> max 0.0 s (over by "), std::string::npos) << r.err;
}

TEST(CliSanity, ThresholdOnAMetricThatIsNotAnObjectiveIsAConfigError) {
  const auto r = RunRingtune(
      "sanity builtin:ci_sanity --set 'sanity.thresholds=[{\"metric\": \"peak_xi\", \"max\": 1}]'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "ringtune: config error: sanity.thresholds[0].metric: \"peak_xi\" is not one of "
            "tuner.objectives (settling_time, overshoot, saturation_duration, "
            "f2_oscillation_energy)\n");
}

}  // namespace
