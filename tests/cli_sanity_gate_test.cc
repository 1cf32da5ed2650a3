// The CI gate through the real binary: the "sanity" block of the report, --junit, the shipped
// gate's demand that the search improve on the baseline, and sanity.on_max_wall_time = "warn".
// Every report these tests write is validated against schemas/pareto.schema.json.
#include <gtest/gtest.h>

#include <string>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::ValidateJson;

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

const nlohmann::json& CheckNamed(const nlohmann::json& sanity, const std::string& name) {
  for (const auto& c : sanity.at("checks")) {
    if (c.at("name") == name) return c;
  }
  ADD_FAILURE() << "no check " << name;
  return sanity.at("checks").at(0);
}

// A search that cannot improve (one evaluation: the baseline) fails the shipped gate, and
// says why: the only point is the baseline's gains, which improve on nothing.
TEST(CliSanityGate, ASearchThatCannotImproveFailsTheShippedGate) {
  const std::string dir = ScratchDir("gate");
  const auto r = RunRingtune("sanity builtin:ci_sanity --threads 2 --set tuner.budget=1 --out " + dir +
                             "/s.json --junit " + dir + "/s.xml");
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("sanity: FAIL: thresholds: no front point meets them all; the closest, "
                       "pareto[0], has an improvement on the baseline of 0 (on settling_time) < "
                       "sanity.min_improvement 0.25 (short by 0.25)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("sanity: FAIL improves_on_baseline, margin -0.25 normalised"), std::string::npos)
      << r.out;
  // Evaluation 0 is the baseline re-evaluated (its gains back from the log-scaled search space).
  EXPECT_NE(r.out.find("sanity: closest point: pareto[0], evaluation 0, --gains mu1=10"), std::string::npos)
      << r.out;
  EXPECT_EQ(ValidateJson(dir + "/s.json"), 0);
  const auto j = nlohmann::json::parse(ReadAll(dir + "/s.json"));
  const auto& s = j.at("sanity");
  EXPECT_FALSE(s.at("passed").get<bool>());
  EXPECT_TRUE(s.at("point").at("is_baseline_gains").get<bool>());
  EXPECT_EQ(s.at("point").at("id"), 0);
  const auto& imp = CheckNamed(s, "improves_on_baseline");
  EXPECT_FALSE(imp.at("passed").get<bool>());
  EXPECT_EQ(imp.at("margin").get<double>(), -0.25);
  EXPECT_TRUE(CheckNamed(s, "threshold:saturation_duration").at("passed").get<bool>());
  EXPECT_EQ(s.at("failures").size(), 1u);
  // JUnit: one testcase per check, exactly one failure, the improvement check.
  const std::string xml = ReadAll(dir + "/s.xml");
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites ", 0), 0u) << xml;
  EXPECT_EQ(Count(xml, "<testcase "), s.at("checks").size()) << xml;
  EXPECT_EQ(Count(xml, "<failure "), 1u) << xml;
  EXPECT_NE(xml.find("failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"improves_on_baseline\" time=\"0\">\n      <failure message=\"an "
                     "improvement on the baseline of 0 (on settling_time) &lt; "
                     "sanity.min_improvement 0.25"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testsuite name=\"ringtune.sanity.ci_sanity\""), std::string::npos) << xml;
}

// Without the improvement demand, the same one-evaluation run passes through the baseline
// itself: a gate that cannot fail when the search does not improve.
TEST(CliSanityGate, WithoutMinImprovementTheBaselineAlonePasses) {
  const std::string dir = ScratchDir("gate0");
  const auto r = RunRingtune("sanity builtin:ci_sanity --threads 2 --set tuner.budget=1 "
                             "--set sanity.min_improvement=0 --out " + dir + "/s.json");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("sanity: passing point: pareto[0], evaluation 0"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/s.json"));
  EXPECT_TRUE(j.at("sanity").at("passed").get<bool>());
  EXPECT_TRUE(j.at("sanity").at("point").at("is_baseline_gains").get<bool>());
  for (const auto& c : j.at("sanity").at("checks")) EXPECT_NE(c.at("name"), "improves_on_baseline");
  EXPECT_EQ(ValidateJson(dir + "/s.json"), 0);
  // pick reads a sanity report: the passing point's gains, by its id.
  const auto p = RunRingtune("pick " + dir + "/s.json --format json --point " +
                             std::to_string(j.at("sanity").at("point").at("id").get<long>()));
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_EQ(nlohmann::json::parse(p.out), j.at("sanity").at("point").at("gains"));
}

TEST(CliSanityGate, WallTimeCanBeAWarningOnly) {
  const std::string dir = ScratchDir("gatew");
  const auto r = RunRingtune("sanity builtin:ci_sanity --threads 2 --set tuner.budget=1 "
                             "--set sanity.min_improvement=0 --set sanity.max_wall_time_s=1e-9 "
                             "--set sanity.on_max_wall_time=warn --out " + dir + "/s.json --junit " +
                             dir + "/s.xml");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("sanity: warning: wall time: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(sanity.on_max_wall_time = \"warn\": not a failure)"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("sanity: PASS"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/s.json"));
  const auto& wall = CheckNamed(j.at("sanity"), "wall_time");
  EXPECT_FALSE(wall.at("passed").get<bool>());
  EXPECT_TRUE(wall.at("warning").get<bool>());
  EXPECT_LT(wall.at("margin").get<double>(), 0.0);
  EXPECT_EQ(j.at("sanity").at("warnings").size(), 1u);
  const std::string xml = ReadAll(dir + "/s.xml");
  EXPECT_EQ(Count(xml, "<failure "), 0u) << xml;
  EXPECT_NE(xml.find("<system-out>warning: wall time"), std::string::npos) << xml;
  EXPECT_EQ(ValidateJson(dir + "/s.json"), 0);

  // "fail" (the default) fails the run.
  const auto f = RunRingtune("sanity builtin:ci_sanity --threads 2 --set tuner.budget=4 "
                             "--set sanity.max_wall_time_s=1e-9 --set sanity.on_max_wall_time=fail");
  EXPECT_EQ(f.status, 1);
  EXPECT_NE(f.err.find("sanity: FAIL: wall time: "), std::string::npos) << f.err;
  const auto bad = RunRingtune("sanity builtin:ci_sanity --set sanity.on_max_wall_time=sometimes");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("sanity.on_max_wall_time"), std::string::npos) << bad.err;
  const auto neg = RunRingtune("sanity builtin:ci_sanity --set sanity.min_improvement=-1");
  EXPECT_EQ(neg.status, 2);
  EXPECT_NE(neg.err.find("sanity.min_improvement: -1"), std::string::npos) << neg.err;
}

TEST(CliSanityGate, JunitPathIsCheckedBeforeTheRun) {
  const std::string dir = ScratchDir("gatej");
  auto r = RunRingtune("sanity builtin:ci_sanity --set tuner.budget=1 --out " + dir +
                       "/a --junit " + dir + "/a");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --junit and --out name the same file '" + dir + "/a'\n");
  r = RunRingtune("sanity builtin:ci_sanity --set tuner.budget=1 --junit " + dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--junit"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");  // refused before the run: no table
}

}  // namespace
