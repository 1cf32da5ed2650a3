// `ringtune evaluate` as a user runs it: JSON output, thread-count determinism, --stdin mode,
// usage errors, partial --gains.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"
#include "ringtune/eval/batch.h"
#include "ringtune/config/config.h"
#include "ringtune/eval/scenarios.h"

namespace ringtune {
namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;

// 20 scenarios (base, 3 explicit, 16 generated; mixed leaders, wind, gusts), T = 40 s, gains
// mu1=8, mu2=1.5, k=0.6, k2=2.5, k3=0.8, vref_max=25 (none of them the defaults).
const std::string kConfig = std::string(RINGTUNE_TEST_DATA) + "/evaluate_batch.json";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

bool SameDouble(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

/// Expects every metric of two "aggregate" objects to be the same double, bit for bit.
void ExpectSameAggregate(const nlohmann::json& a, const nlohmann::json& b) {
  for (const std::string& name : MetricNames()) {
    ASSERT_TRUE(a.contains(name) && b.contains(name)) << name;
    EXPECT_TRUE(SameDouble(a[name].get<double>(), b[name].get<double>()))
        << name << ": " << a[name] << " vs " << b[name];
  }
}

/// Runs `evaluate kConfig ARGS --json FILE` and returns the parsed file.
nlohmann::json EvaluateJson(const std::string& args) {
  const std::string path = ScratchDir("evj") + "/e.json";
  const auto r = RunRingtune("evaluate " + kConfig + " " + args + " --json " + path);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  return nlohmann::json::parse(ReadAll(path));
}

/// The JSON of `evaluate kConfig --gains mu1=6,k2=3 --threads T [--simd W]` (W empty: the
/// default width, auto).
std::string ThreadsJson(const std::string& threads, const std::string& width) {
  const std::string path = ScratchDir("evthreads") + "/" + threads + ".json";
  const auto r = RunRingtune("evaluate " + kConfig + " --gains mu1=6,k2=3 --threads " + threads +
                             (width.empty() ? "" : " --simd " + width) + " --json " + path);
  EXPECT_EQ(r.status, 0) << r.err;
  return ReadAll(path);
}

/// Thread-count determinism at every SIMD width the CPU has (a width it lacks is skipped with a
/// message): the JSON at 1 and 2 threads is the same bytes, and the same bytes as the default
/// width's (auto, 1 thread).
class CliEvaluateWidths : public ::testing::TestWithParam<SimdWidth> {
 protected:
  void SetUp() override {
    if (!SimdWidthSupported(GetParam())) {
      GTEST_SKIP() << "this CPU has no " << SimdWidthName(GetParam())
                   << " (supported: " << SupportedSimdWidths() << ")";
    }
  }
};

TEST_P(CliEvaluateWidths, JsonIsByteIdenticalAtOneAndTwoThreads) {
  static const std::string reference = ThreadsJson("1", "");
  const std::string w = SimdWidthName(GetParam());
  const std::string a = ThreadsJson("1", w), b = ThreadsJson("2", w);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "the JSON differs between 1 and 2 threads at --simd " << w;
  EXPECT_TRUE(a == reference) << "the JSON at --simd " << w << " differs from the default width's";
}

INSTANTIATE_TEST_SUITE_P(Widths, CliEvaluateWidths,
                         ::testing::Values(SimdWidth::kScalar, SimdWidth::kAvx2,
                                           SimdWidth::kAvx512),
                         [](const ::testing::TestParamInfo<SimdWidth>& info) {
                           return std::string(SimdWidthName(info.param));
                         });

TEST(CliEvaluate, JsonHoldsAggregateAndPerScenarioMetrics) {
  const nlohmann::json j = EvaluateJson("--gains mu1=6 --threads 2");
  const Config config = LoadConfig(kConfig);
  const std::vector<ScenarioSpec> specs = ResolveScenarios(config);

  ASSERT_TRUE(j.at("aggregate").is_object());
  EXPECT_EQ(j["aggregate"].size(), static_cast<size_t>(kNumMetrics));
  for (const std::string& name : MetricNames()) {
    ASSERT_TRUE(j["aggregate"].contains(name)) << name;
    EXPECT_TRUE(j["aggregate"][name].is_number()) << name;
  }
  EXPECT_EQ(j.at("scenarios"), specs.size());
  EXPECT_EQ(j.at("aggregation").at("settling_time"), "max");
  EXPECT_EQ(j.at("aggregation").at("overshoot"), "cvar:0.25");
  EXPECT_EQ(j.at("aggregation").at("saturation_duration"), "mean");

  const nlohmann::json& per = j.at("per_scenario");
  ASSERT_TRUE(per.is_array());
  ASSERT_EQ(per.size(), specs.size());
  long settled = 0, unsettled = 0;
  for (size_t i = 0; i < per.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(per[i].at("name"), specs[i].name);  // scenario order
    for (const std::string& name : MetricNames()) {
      ASSERT_TRUE(per[i].contains(name)) << name;
      EXPECT_TRUE(per[i][name].is_number()) << name;  // settling_time too, settled or not
    }
    ASSERT_TRUE(per[i].at("settled").is_boolean());
    (per[i]["settled"].get<bool>() ? settled : unsettled)++;
    EXPECT_EQ(per[i].at("diverged"), false);
  }
  EXPECT_GT(settled, 0);
  EXPECT_GT(unsettled, 0);  // settling_time is a number for these as well (checked above)
  EXPECT_EQ(j.at("settled"), settled);
  EXPECT_EQ(j.at("diverged"), 0);

  // The numbers are exactly what the library computes for the same gains.
  Gains g = config.gains;
  g.mu1 = 6;
  const Evaluation e = Evaluate(Batch(config), config.aggregation, g, 1);
  for (int m = 0; m < kNumMetrics; ++m) {
    const std::string& name = MetricNames()[m];
    EXPECT_TRUE(SameDouble(j["aggregate"][name].get<double>(), e.aggregate[m])) << name;
    for (size_t i = 0; i < per.size(); ++i) {
      EXPECT_TRUE(SameDouble(per[i][name].get<double>(), MetricAt(e.per_scenario[i], m)))
          << name << " " << i;
    }
  }
}

TEST(CliEvaluate, StdinGivesOneLinePerInputMatchingGains) {
  const std::string input =
      "{\"mu1\": 5, \"mu2\": 1}\n"
      "{\"k2\": 3, \"k3\": 0.5, \"vref_max\": null}\n"
      "{}\n";
  const auto r = RunRingtune("evaluate " + kConfig + " --stdin --threads 2", input);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const auto lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 3u) << r.out;
  std::vector<nlohmann::json> out;
  for (size_t i = 0; i < lines.size(); ++i) {
    out.push_back(nlohmann::json::parse(lines[i]));
    EXPECT_EQ(out[i].at("line"), i + 1);
    EXPECT_FALSE(out[i].contains("error")) << lines[i];
  }
  EXPECT_EQ(out[0].at("gains"), nlohmann::json::parse(
      R"({"mu1": 5, "mu2": 1, "k": 0.6, "k2": 2.5, "k3": 0.8, "vref_max": 25})"));
  EXPECT_TRUE(out[1].at("gains").at("vref_max").is_null());  // null removes the cap

  ExpectSameAggregate(out[0].at("aggregate"),
                      EvaluateJson("--gains mu1=5,mu2=1 --threads 1").at("aggregate"));
  ExpectSameAggregate(out[2].at("aggregate"),
                      EvaluateJson("--gains mu1=8").at("aggregate"));  // {} = the config's
  // Line 2 is compared with the library directly (--gains vref_max=null, which removes the
  // cap, is tested in cli_pick_test.cc).
  const Config config = LoadConfig(kConfig);
  Gains g = config.gains;
  g.k2 = 3, g.k3 = 0.5, g.vref_max = kInf;
  const Evaluation e = Evaluate(Batch(config), config.aggregation, g, 1);
  for (int m = 0; m < kNumMetrics; ++m) {
    EXPECT_TRUE(SameDouble(out[1]["aggregate"][MetricNames()[m]].get<double>(), e.aggregate[m]))
        << MetricNames()[m];
  }
  EXPECT_EQ(out[1].at("settled"), e.settled);
  EXPECT_EQ(out[1].at("diverged"), e.diverged);
}

TEST(CliEvaluate, StdinBadLinesGiveErrorLinesAndTheRestStillWork) {
  const std::string input =
      "{\"mu1\": 5}\n"
      "{\"mux\": 1}\n"
      "{\"mu1\": -1}\n"
      "this is not json\n"
      "[1, 2]\n"
      "{\"mu1\": 5}\n";
  const auto r = RunRingtune("evaluate " + kConfig + " --stdin --threads 1", input);
  EXPECT_EQ(r.status, 0) << r.err;
  const auto lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 6u) << r.out;
  std::vector<nlohmann::json> out;
  for (const std::string& l : lines) out.push_back(nlohmann::json::parse(l));
  for (size_t i = 0; i < out.size(); ++i) EXPECT_EQ(out[i].at("line"), i + 1);

  for (size_t i : {1u, 2u, 3u, 4u}) {
    ASSERT_TRUE(out[i].contains("error")) << lines[i];
    EXPECT_FALSE(out[i].contains("aggregate")) << lines[i];
  }
  // The messages name the line, the key, the value and the rule.
  EXPECT_EQ(out[1]["error"], "stdin line 2: mux: unknown key (did you mean \"mu1\"?)");
  EXPECT_EQ(out[2]["error"], "stdin line 3: mu1: -1 must be > 0");
  EXPECT_EQ(out[3]["error"], "stdin line 4: not valid JSON");
  EXPECT_EQ(out[4]["error"], "stdin line 5: [1,2] must be an object");

  // The good lines after the bad ones are evaluated, identically to the first.
  ASSERT_TRUE(out[5].contains("aggregate")) << lines[5];
  ExpectSameAggregate(out[0].at("aggregate"), out[5].at("aggregate"));
  ExpectSameAggregate(out[5].at("aggregate"), EvaluateJson("--gains mu1=5").at("aggregate"));
}

TEST(CliEvaluate, StdinAnswersBlankLinesWithErrorsAndEmptyInputIsFine) {
  auto r = RunRingtune("evaluate " + kConfig + " --stdin", "");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  r = RunRingtune("evaluate " + kConfig + " --stdin", "\n  \n{\"k\": 1}\n\n");
  EXPECT_EQ(r.status, 0) << r.err;
  const auto lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;  // one answer per line, a blank one's an error line
  for (size_t i : {0, 1, 3}) EXPECT_TRUE(nlohmann::json::parse(lines[i]).contains("error"));
  EXPECT_TRUE(nlohmann::json::parse(lines[2]).contains("aggregate"));
  // "line" is the physical line number, blank lines included.
  EXPECT_EQ(nlohmann::json::parse(lines[2]).at("line"), 3);
}

struct UsageCase {
  const char* args;
  const char* err;
};

TEST(CliEvaluate, UsageErrorsExitTwoWithTheMessage) {
  const UsageCase cases[] = {
      {"", "ringtune: evaluate needs --gains or --stdin\n"},
      {"--gains mu1=1 --stdin", "ringtune: --stdin and --gains exclude each other\n"},
      {"--stdin --gains mu1=1", "ringtune: --stdin and --gains exclude each other\n"},
      {"--gains mu1", "ringtune: --gains: 'mu1' must be NAME=VALUE (e.g. mu1=10,mu2=2)\n"},
      {"--gains =3", "ringtune: --gains: '=3' must be NAME=VALUE (e.g. mu1=10,mu2=2)\n"},
      {"--gains mu1=1,,k=2", "ringtune: --gains: '' must be NAME=VALUE (e.g. mu1=10,mu2=2)\n"},
      {"--gains mu1=abc", "ringtune: --gains: mu1=abc: 'abc' is not a number\n"},
      {"--gains mu1=", "ringtune: --gains: mu1=: '' is not a number\n"},
      {"--gains mu1=2x", "ringtune: --gains: mu1=2x: '2x' is not a number\n"},
      {"--gains mux=1", "ringtune: --gains: mux: unknown key (did you mean \"mu1\"?)\n"},
      {"--gains mu1=-1", "ringtune: --gains: mu1: -1 must be > 0\n"},
      {"--gains k2=0", "ringtune: --gains: k2: 0 must be > 0\n"},
      {"--gains mu2=-0.5", "ringtune: --gains: mu2: -0.5 must be >= 0\n"},
      {"--gains mu1=1e400", "ringtune: --gains: mu1: inf must be a finite number\n"},
  };
  for (const UsageCase& c : cases) {
    const auto r = RunRingtune("evaluate " + kConfig + " " + c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_EQ(r.err, c.err) << c.args;
    EXPECT_TRUE(r.out.empty()) << c.args << ": " << r.out;
  }
  // CLI11's own checks: still exit 2 with "ringtune: ..." (message text is CLI11's).
  for (const char* args : {"--gains mu1=1 --threads 0", "--gains mu1=1 --threads x",
                           "--gains mu1=1 --no-such-flag"}) {
    const auto r = RunRingtune("evaluate " + kConfig + " " + args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_EQ(r.err.rfind("ringtune: ", 0), 0u) << args << ": " << r.err;
  }
  // No config.
  const auto r = RunRingtune("evaluate --gains mu1=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("ringtune: ", 0), 0u) << r.err;
}

TEST(CliEvaluate, UnwritableJsonIsReportedBeforeTheRun) {
  const auto r =
      RunRingtune("evaluate " + kConfig + " --gains mu1=1 --json /dev/null/d/e.json");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "ringtune: cannot create the directory '/dev/null/d' for --json "
                   "'/dev/null/d/e.json': '/dev/null' exists and is not a directory\n");
  EXPECT_TRUE(r.out.empty());
}

TEST(CliEvaluate, PartialGainsKeepTheConfigsOtherGains) {
  const nlohmann::json j = EvaluateJson("--gains mu1=12");
  EXPECT_EQ(j.at("gains"), nlohmann::json::parse(
      R"({"mu1": 12, "mu2": 1.5, "k": 0.6, "k2": 2.5, "k3": 0.8, "vref_max": 25})"));
  // --set changes the config's gains, and --gains then overrides only what it names.
  const nlohmann::json s = EvaluateJson("--set gains.k3=0.2 --gains k=0.9,vref_max=18");
  EXPECT_EQ(s.at("gains"), nlohmann::json::parse(
      R"({"mu1": 8, "mu2": 1.5, "k": 0.9, "k2": 2.5, "k3": 0.2, "vref_max": 18})"));

  const Config config = LoadConfig(kConfig);
  Gains g = config.gains;
  g.mu1 = 12;
  const Evaluation e = Evaluate(Batch(config), config.aggregation, g, 2);
  for (int m = 0; m < kNumMetrics; ++m) {
    EXPECT_TRUE(SameDouble(j["aggregate"][MetricNames()[m]].get<double>(), e.aggregate[m]))
        << MetricNames()[m];
  }
}

TEST(CliEvaluate, HumanOutputNamesEveryMetric) {
  const auto r = RunRingtune("evaluate " + kConfig + " --gains mu1=8 --threads 1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("evaluate_batch: 20 scenarios, ", 0), 0u) << r.out;
  for (const std::string& name : MetricNames()) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace ringtune
