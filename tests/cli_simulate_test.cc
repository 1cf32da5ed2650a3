// `ringtune simulate` as a user runs it: outputs, exit statuses, determinism.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::WriteText;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(CliSimulate, DefaultIsPaperCase2WithSummary) {
  const auto r = RunRingtune("simulate");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("paper_case2_damped"), std::string::npos) << r.out;
  for (const char* key : {"final ring error", "f1 min / max", "f2 min / max", "u_x min / max",
                          "time saturated", "settling_time", "f2_oscillation_energy"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  }
}

TEST(CliSimulate, CsvHasTheExactColumnsAndEveryNRows) {
  const std::string dir = ScratchDir("csv");
  const auto r = RunRingtune("simulate builtin:paper_case2_damped --set sim.T=1 --csv " + dir +
                             "/a.csv --every 10");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto lines = Lines(ReadAll(dir + "/a.csv"));
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0],
            "t,pl_x,pl_y,pl_z,pf_x,pf_y,pf_z,vf_x,vf_y,vf_z,q_x,q_y,q_z,f1,f2,ring_error,"
            "vref_x,vref_y,vref_z,s_x,s_y,s_z,xi_x,xi_y,xi_z,ud_x,ud_y,ud_z,u_x,u_y,u_z");
  // T = 1 s, dt = 0.01: samples k = 0..100, every 10th -> 11 rows.
  ASSERT_EQ(lines.size(), 12u);
  EXPECT_EQ(lines[1].substr(0, 2), "0,");
  EXPECT_EQ(lines[2].substr(0, 4), "0.1,");
  EXPECT_EQ(lines[11].substr(0, 2), "1,");
  // Row 1: the initial state of the paper's example.
  EXPECT_EQ(lines[1].substr(0, 40), "0,-300,-500,1000,-350,-520,1010,25,0,-0,");
  for (const auto& l : lines) EXPECT_EQ(std::count(l.begin(), l.end(), ','), 30) << l;
}

TEST(CliSimulate, TwoRunsGiveBitIdenticalCsv) {
  const std::string dir = ScratchDir("det");
  for (const char* f : {"a", "b"}) {
    const auto r = RunRingtune("simulate builtin:paper_sturn --csv " + dir + "/" + f + ".csv");
    ASSERT_EQ(r.status, 0) << r.err;
  }
  const std::string a = ReadAll(dir + "/a.csv"), b = ReadAll(dir + "/b.csv");
  EXPECT_GT(a.size(), 1000000u);  // 12001 rows
  EXPECT_TRUE(a == b);
}

// --simd on simulate: the scalar simulator runs one scenario whatever the width, so the CSV and
// the JSON are the default width's bytes at every width the CPU has, and two runs at a width
// agree (the determinism test above, at each width). A width the CPU lacks is skipped.
class CliSimulateWidths : public ::testing::TestWithParam<const char*> {};

TEST_P(CliSimulateWidths, CsvAndJsonAreTheDefaultWidthsBytes) {
  const std::string dir = ScratchDir(std::string("simd-") + GetParam());
  const std::string args = "simulate builtin:paper_sturn --set sim.T=20";
  const auto ref = RunRingtune(args + " --csv " + dir + "/ref.csv --json " + dir + "/ref.json");
  ASSERT_EQ(ref.status, 0) << ref.err;
  for (const char* f : {"a", "b"}) {
    const auto r = RunRingtune(args + " --simd " + GetParam() + " --csv " + dir + "/" + f +
                               ".csv --json " + dir + "/" + f + ".json");
    if (r.status == 2 && r.err.find("this CPU has no") != std::string::npos) {
      GTEST_SKIP() << r.err;
    }
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, ref.out) << f;
  }
  const std::string csv = ReadAll(dir + "/ref.csv");
  EXPECT_GT(csv.size(), 300000u);  // 4001 rows
  EXPECT_TRUE(ReadAll(dir + "/a.csv") == csv);
  EXPECT_TRUE(ReadAll(dir + "/b.csv") == csv);
  EXPECT_TRUE(ReadAll(dir + "/a.json") == ReadAll(dir + "/ref.json"));
  EXPECT_TRUE(ReadAll(dir + "/b.json") == ReadAll(dir + "/ref.json"));
}

INSTANTIATE_TEST_SUITE_P(Widths, CliSimulateWidths, ::testing::Values("scalar", "avx2", "avx512"),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param);
                         });

// reference.feedforward through the binary: builtin:paper_sturn_ff is paper_sturn with the
// switch (the same CSV bytes as --set reference.feedforward=true, other bytes than without),
// and with a straight leader the switch changes no byte of the CSV.
TEST(CliSimulate, FeedForwardSwitch) {
  const std::string dir = ScratchDir("ff");
  auto csv = [&](const std::string& args, const std::string& name, std::string* out) {
    const auto r = RunRingtune("simulate " + args + " --set sim.T=30 --csv " + dir + "/" + name);
    EXPECT_EQ(r.status, 0) << r.err;
    if (out != nullptr) *out = r.out;
    return ReadAll(dir + "/" + name);
  };
  std::string out_ff, out_plain, out_straight;
  const std::string ff = csv("builtin:paper_sturn_ff", "ff.csv", &out_ff);
  const std::string set = csv("builtin:paper_sturn --set reference.feedforward=true", "set.csv", nullptr);
  const std::string plain = csv("builtin:paper_sturn", "plain.csv", &out_plain);
  EXPECT_GT(ff.size(), 100000u);
  EXPECT_TRUE(ff == set);
  EXPECT_FALSE(ff == plain);
  EXPECT_NE(out_ff.find("leader sturn, v_ref with feed-forward\n"), std::string::npos) << out_ff;
  EXPECT_EQ(out_plain.find("feed-forward"), std::string::npos) << out_plain;
  const std::string s0 = csv("builtin:paper_case2_damped", "s0.csv", nullptr);
  const std::string s1 =
      csv("builtin:paper_case2_damped --set reference.feedforward=true", "s1.csv", &out_straight);
  EXPECT_TRUE(s0 == s1);
  EXPECT_NE(out_straight.find("(zero: the leader frame does not turn)"), std::string::npos)
      << out_straight;
}

TEST(CliSimulate, JsonHoldsEveryMetricByName) {
  const std::string dir = ScratchDir("json");
  const auto r = RunRingtune("simulate builtin:paper_case1_gradient --json " + dir + "/m.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/m.json"));
  const auto& m = j.at("metrics");
  for (const char* key : {"settling_time", "settled", "overshoot", "overshoot_axial",
                          "overshoot_radial", "saturation_duration", "f2_oscillation_energy",
                          "final_ring_error", "control_effort", "peak_xi", "diverged"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_TRUE(m.at("settling_time").is_number());
  EXPECT_GT(m.at("f2_oscillation_energy").get<double>(), 0.0);  // case 1 oscillates
  EXPECT_EQ(j.at("config").at("gains").at("mu2"), 0.0);
}

TEST(CliSimulate, ConfigErrorsExitTwoWithTheMessage) {
  const std::string dir = ScratchDir("err");
  WriteText(dir + "/bad.json", R"({"sim": {"dt": -1}})");
  auto r = RunRingtune("simulate " + dir + "/bad.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: config error: sim.dt: -1 must be > 0\n");
  EXPECT_TRUE(r.out.empty());

  r = RunRingtune("simulate --set gains.mu1=0");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: config error: gains.mu1: 0 must be > 0\n");

  r = RunRingtune("simulate " + dir + "/missing.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot read config"), std::string::npos) << r.err;
}

TEST(CliSimulate, UsageErrorsExitTwo) {
  for (const char* args : {"", "simulate --every 0", "simulate --every x", "frobnicate",
                           "simulate --no-such-flag"}) {
    const auto r = RunRingtune(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_NE(r.err.find("ringtune: "), std::string::npos) << args << ": " << r.err;
  }
}

TEST(CliSimulate, UnwritableOutputIsReportedBeforeTheRun) {
  // A missing directory is created (CliOutPaths.*); a directory that cannot be is refused.
  const auto r = RunRingtune("simulate --csv /dev/null/x.csv");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "ringtune: cannot create the directory '/dev/null' for --csv "
                   "'/dev/null/x.csv': '/dev/null' exists and is not a directory\n");
  EXPECT_TRUE(r.out.empty());  // nothing simulated
}

}  // namespace
