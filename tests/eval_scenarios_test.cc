// Scenario batches: the counter-based Monte Carlo generator (reproducible, index-stable,
// inside its intervals), explicit scenarios, batch order, the scenarios section's config
// errors (`ringtune scenarios` is in integration_scenarios_test.cc).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/eval/scenarios.h"

namespace ringtune {
namespace {

std::vector<std::string> Dumps(const std::vector<ScenarioSpec>& list) {
  std::vector<std::string> out;
  for (const ScenarioSpec& s : list) out.push_back(ScenarioJson(s).dump());
  return out;
}

/// The ConfigError message of parsing `text`, or "" if it loads.
std::string ErrorOf(const std::string& text) {
  try {
    ParseConfig(text, "test.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// A generator that draws every field it can, over wide intervals.
const char* kWideGenerator = R"({
  "name": "wide", "count": 200, "seed": 12345,
  "follower": {"offset": {"min": [-70, -30, -20], "max": [-20, 35, 25]},
               "speed": [18, 31], "heading_error": [-0.3, 0.25]},
  "leader": {"kinds": ["straight", "sturn", "turn"], "speed": [22, 34], "chi0": [-1.2, 0.8],
             "amplitude": [0.2, 0.7], "period": [25, 55], "turn_rate": [-0.06, 0.04]},
  "wind": {"constant": {"min": [-0.5, -0.4, -0.2], "max": [0.6, 0.3, 0.1]},
           "gust_amplitude": {"min": [0, 0.1, 0], "max": [0.4, 0.3, 0.2]},
           "gust_frequency": [0.05, 0.3]},
  "ring_radius": [6, 14],
  "ubar": {"min": [6, 3, 3], "max": [12, 7, 6]}
})";

Config WideConfig(const std::string& base_extra = "") {
  return ParseConfig(std::string(R"({)") + base_extra + R"("leader": {"gamma0": 0.05},
      "scenarios": {"include_base": false, "generators": [)" + kWideGenerator + "]}}",
                     "wide.json");
}

// ---- UniformDraw --------------------------------------------------------------------------

std::uint64_t TestSplitMix64(std::uint64_t x) {  // Vigna's finaliser, re-typed from its paper
  x += 0x9E3779B97F4A7C15ULL;
  std::uint64_t z = x;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// The formula documented in tuner/scenarios.h, implemented independently.
double DocumentedDraw(std::uint64_t s, std::uint64_t i, std::uint64_t j) {
  const std::uint64_t h = TestSplitMix64(TestSplitMix64(TestSplitMix64(s) ^ i) ^ j);
  return std::ldexp(static_cast<double>(h >> 11), -53);
}

TEST(UniformDraw, RegressionPins) {
  // Regression pins: computed once (from the implementation and, independently, with Python's
  // integers) when the generator was introduced. If these change, every Monte Carlo batch of
  // every existing config changes: that must be a deliberate, documented break.
  EXPECT_EQ(UniformDraw(1, 0, 0), 0x1.631405e8db1b0p-1);  // 0.6935121390102292
  EXPECT_EQ(UniformDraw(42, 7, 3), 0x1.eabc84a9a8caap-1);  // 0.958469529829377
  EXPECT_EQ(UniformDraw(9007199254740992ULL, 99999, 26), 0x1.93dd9a52198acp-3);
}

TEST(UniformDraw, MatchesTheDocumentedFormulaAndLiesInUnitInterval) {
  for (std::uint64_t s : {0ULL, 1ULL, 2ULL, 7ULL, 12345ULL, 9007199254740992ULL}) {
    for (std::uint64_t i = 0; i < 200; i += 7) {
      for (std::uint64_t j = 0; j < 27; ++j) {
        const double u = UniformDraw(s, i, j);
        ASSERT_EQ(u, DocumentedDraw(s, i, j)) << s << " " << i << " " << j;
        ASSERT_GE(u, 0.0);
        ASSERT_LT(u, 1.0);
      }
    }
  }
  // Each argument matters.
  EXPECT_NE(UniformDraw(1, 0, 0), UniformDraw(2, 0, 0));
  EXPECT_NE(UniformDraw(1, 0, 0), UniformDraw(1, 1, 0));
  EXPECT_NE(UniformDraw(1, 0, 0), UniformDraw(1, 0, 1));
}

TEST(UniformDraw, IsRoughlyUniform) {
  // 10 bins over 20000 draws: each bin expects 2000, sd ~42; 1800..2200 is > 4.5 sd.
  int bins[10] = {};
  for (std::uint64_t i = 0; i < 20000; ++i) ++bins[static_cast<int>(UniformDraw(3, i, 5) * 10)];
  for (int b = 0; b < 10; ++b) {
    EXPECT_GT(bins[b], 1800) << b;
    EXPECT_LT(bins[b], 2200) << b;
  }
}

// ---- Generator ----------------------------------------------------------------------------

TEST(Generator, TwoResolutionsAreIdentical) {
  const Config a = WideConfig(), b = WideConfig();
  const auto da = Dumps(ResolveScenarios(a)), db = Dumps(ResolveScenarios(b));
  ASSERT_EQ(da.size(), 200u);
  EXPECT_EQ(da, db);
  // And the same config resolved twice.
  EXPECT_EQ(Dumps(ResolveScenarios(a)), da);
}

TEST(Generator, ScenarioIDoesNotDependOnTheCount) {
  const std::string gen = R"({"name": "g", "seed": 9, "leader": {"kinds": ["sturn", "turn"],
      "speed": [20, 35]}, "wind": {"constant": {"min": [-1, -1, -1], "max": [1, 1, 1]}}, "count": )";
  const Config c5 = ParseConfig(R"({"scenarios": {"generators": [)" + gen + "5}]}}", "a");
  const Config c50 = ParseConfig(R"({"scenarios": {"generators": [)" + gen + "50}]}}", "b");
  const auto d5 = Dumps(ResolveScenarios(c5)), d50 = Dumps(ResolveScenarios(c50));
  ASSERT_EQ(d5.size(), 6u);  // base + 5
  ASSERT_EQ(d50.size(), 51u);
  for (size_t i = 0; i < d5.size(); ++i) EXPECT_EQ(d5[i], d50[i]) << i;
}

TEST(Generator, ScenarioIDoesNotDependOnWhatComesBeforeIt) {
  const std::string gen = R"({"name": "g", "seed": 9, "count": 5,
      "leader": {"kinds": ["straight", "sturn", "turn"], "chi0": [-1, 1]},
      "follower": {"speed": [20, 30]}})";
  const Config alone = ParseConfig(R"({"scenarios": {"generators": [)" + gen + "]}}", "a");
  const Config crowded = ParseConfig(
      R"({"scenarios": {"include_base": false,
          "explicit": [{"name": "e0"}, {"name": "e1", "leader": {"speed": 20}}],
          "generators": [{"name": "other", "seed": 9, "count": 7,
                          "leader": {"kinds": ["turn"]}}, )" + gen + "]}}",
      "b");
  const auto a = Dumps(ResolveScenarios(alone)), b = Dumps(ResolveScenarios(crowded));
  ASSERT_EQ(a.size(), 6u);    // base + g-0..4
  ASSERT_EQ(b.size(), 14u);   // e0, e1, other-0..6, g-0..4
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(a[1 + i], b[9 + i]) << i;
  // GenerateScenario is the same function of the index.
  const GeneratorSpec& g = crowded.scenarios.generators[1];
  for (long i = 0; i < 5; ++i)
    EXPECT_EQ(ScenarioJson(GenerateScenario(crowded, g, i)).dump(), b[9 + i]) << i;
}

TEST(Generator, DifferentSeedsGiveDifferentScenarios) {
  const std::string gen = R"({"count": 10, "follower": {"speed": [20, 30]}, "seed": )";
  const auto a = ResolveScenarios(ParseConfig(R"({"scenarios": {"include_base": false,
      "generators": [)" + gen + "1}]}}", "a"));
  const auto b = ResolveScenarios(ParseConfig(R"({"scenarios": {"include_base": false,
      "generators": [)" + gen + "2}]}}", "b"));
  ASSERT_EQ(a.size(), 10u);
  ASSERT_EQ(b.size(), 10u);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NE(a[i].follower.offset, b[i].follower.offset) << i;
    EXPECT_NE(a[i].follower.speed, b[i].follower.speed) << i;
  }
}

TEST(Generator, EveryDrawLiesInItsInterval) {
  const Config c = WideConfig();
  const auto list = ResolveScenarios(c);
  ASSERT_EQ(list.size(), 200u);
  std::set<LeaderKind> kinds;
  auto in = [](double x, double lo, double hi) { return lo <= x && x <= hi; };
  const Vec3 off_lo(-70, -30, -20), off_hi(-20, 35, 25);
  const Vec3 wind_lo(-0.5, -0.4, -0.2), wind_hi(0.6, 0.3, 0.1);
  const Vec3 gust_lo(0, 0.1, 0), gust_hi(0.4, 0.3, 0.2);
  const Vec3 ubar_lo(6, 3, 3), ubar_hi(12, 7, 6);
  double speed_min = 1e9, speed_max = -1e9;
  for (size_t n = 0; n < list.size(); ++n) {
    SCOPED_TRACE(n);
    const ScenarioSpec& s = list[n];
    EXPECT_EQ(s.name, "wide-" + std::to_string(n));
    kinds.insert(s.leader.kind);
    ASSERT_TRUE(s.follower.has_offset);
    EXPECT_FALSE(s.follower.has_position);
    for (int a = 0; a < 3; ++a) {
      EXPECT_TRUE(in(s.follower.offset[a], off_lo[a], off_hi[a])) << s.follower.offset[a];
      EXPECT_TRUE(in(s.disturbance.constant[a], wind_lo[a], wind_hi[a]));
      EXPECT_TRUE(in(s.disturbance.gust_amplitude[a], gust_lo[a], gust_hi[a]));
      EXPECT_TRUE(in(s.disturbance.gust_frequency[a], 0.05, 0.3));
      EXPECT_TRUE(in(s.disturbance.gust_phase[a], 0.0, 2 * M_PI));
      EXPECT_TRUE(in(s.ubar[a], ubar_lo[a], ubar_hi[a]));
    }
    EXPECT_TRUE(in(s.follower.speed, 18, 31));
    EXPECT_TRUE(in(s.follower.heading_error, -0.3, 0.25));
    EXPECT_TRUE(in(s.leader.speed, 22, 34));
    EXPECT_TRUE(in(s.leader.chi0, -1.2, 0.8));
    EXPECT_TRUE(in(s.leader.amplitude, 0.2, 0.7));
    EXPECT_TRUE(in(s.leader.period, 25, 55));
    EXPECT_TRUE(in(s.leader.turn_rate, -0.06, 0.04));
    EXPECT_TRUE(in(s.ring_radius, 6, 14));
    // The base leader's position, and its gamma0 unless the kind flies level.
    EXPECT_EQ(s.leader.position, Vec3(-300, -500, 1000));
    EXPECT_EQ(s.leader.gamma0, s.leader.kind == LeaderKind::kSturn ? 0.0 : 0.05);
    speed_min = std::min(speed_min, s.follower.speed);
    speed_max = std::max(speed_max, s.follower.speed);
  }
  EXPECT_EQ(kinds.size(), 3u);  // every configured kind appears
  // The draws spread over the interval (200 uniform draws: the extremes are within ~1/200).
  EXPECT_LT(speed_min, 18.5);
  EXPECT_GT(speed_max, 30.5);
}

TEST(Generator, KindsAreDrawnOnlyFromTheList) {
  const auto list = ResolveScenarios(ParseConfig(
      R"({"scenarios": {"include_base": false, "generators": [{"count": 100,
          "leader": {"kinds": ["turn", "sturn"]}}]}})", "k"));
  int turns = 0, sturns = 0;
  for (const ScenarioSpec& s : list) {
    ASSERT_NE(s.leader.kind, LeaderKind::kStraight);
    (s.leader.kind == LeaderKind::kTurn ? turns : sturns)++;
  }
  EXPECT_GT(turns, 25);  // 100 draws of a fair coin
  EXPECT_GT(sturns, 25);
}

TEST(Generator, FixedValuesAreExact) {
  const auto list = ResolveScenarios(ParseConfig(R"({"scenarios": {"include_base": false,
      "generators": [{"count": 30, "seed": 3,
        "follower": {"offset": {"min": [-31.7, 2.3, -4.1], "max": [-31.7, 2.3, -4.1]},
                     "speed": [23.3, 23.3], "heading_error": 0.1},
        "leader": {"kinds": ["sturn"], "speed": 27.7, "chi0": [0.3, 0.3], "amplitude": 0.45,
                   "period": [33.3, 33.3]},
        "wind": {"constant": {"min": [0.1, -0.2, 0.3], "max": [0.1, -0.2, 0.3]},
                 "gust_amplitude": {"min": [0.7, 0, 0.3], "max": [0.7, 0, 0.3]},
                 "gust_frequency": 0.13},
        "ring_radius": 7.5, "ubar": {"min": [9, 4, 3], "max": [9, 4, 3]}}]}})", "f"));
  ASSERT_EQ(list.size(), 30u);
  for (const ScenarioSpec& s : list) {
    EXPECT_EQ(s.follower.offset, Vec3(-31.7, 2.3, -4.1));
    EXPECT_EQ(s.follower.speed, 23.3);
    EXPECT_EQ(s.follower.heading_error, 0.1);
    EXPECT_EQ(s.leader.kind, LeaderKind::kSturn);
    EXPECT_EQ(s.leader.speed, 27.7);
    EXPECT_EQ(s.leader.chi0, 0.3);
    EXPECT_EQ(s.leader.amplitude, 0.45);
    EXPECT_EQ(s.leader.period, 33.3);
    EXPECT_EQ(s.disturbance.constant, Vec3(0.1, -0.2, 0.3));
    EXPECT_EQ(s.disturbance.gust_amplitude, Vec3(0.7, 0, 0.3));
    EXPECT_EQ(s.disturbance.gust_frequency, Vec3(0.13, 0.13, 0.13));
    EXPECT_EQ(s.ring_radius, 7.5);
    EXPECT_EQ(s.ubar, Vec3(9, 4, 3));
  }
}

TEST(Generator, AbsentRadiusAndUbarKeepTheBase) {
  const auto list = ResolveScenarios(ParseConfig(
      R"({"ring": {"radius": 12}, "controller": {"ubar": [8, 6, 4]},
          "scenarios": {"generators": [{"count": 3}]}})", "r"));
  ASSERT_EQ(list.size(), 4u);
  for (const ScenarioSpec& s : list) {
    EXPECT_EQ(s.ring_radius, 12.0);
    EXPECT_EQ(s.ubar, Vec3(8, 6, 4));
  }
}

// ---- Explicit scenarios and batch order ---------------------------------------------------

const char* kBaseOnly = R"(
  "leader": {"kind": "straight", "position": [-100, 200, 900], "speed": 28, "chi0": 0.2},
  "follower": {"position": [-140, 190, 905], "speed": 24, "heading_error": 0.05},
  "disturbance": {"constant": [0.1, 0.2, 0]},
  "ring": {"radius": 11}, "controller": {"ubar": [9, 6, 4]})";

TEST(Explicit, DefaultsToTheBaseAndOverridesWhatItSets) {
  const Config c = ParseConfig(std::string("{") + kBaseOnly + R"(,
      "scenarios": {"explicit": [
        {"name": "slow", "leader": {"speed": 22}},
        {},
        {"follower": {"heading_error": -0.1}, "ring_radius": 9, "ubar": [7, 5, 5],
         "disturbance": {"gust_amplitude": [0.5, 0, 0], "gust_frequency": [0.2, 0, 0]}},
        {"leader": {"kind": "sturn", "amplitude": 0.3}}]}})", "x");
  const auto list = ResolveScenarios(c);
  ASSERT_EQ(list.size(), 5u);
  const ScenarioSpec base = BaseScenario(c);
  auto json_as = [](ScenarioSpec s, const std::string& name) {
    s.name = name;
    return ScenarioJson(s);
  };
  EXPECT_EQ(ScenarioJson(list[0]), ScenarioJson(base));

  ScenarioSpec slow = base;
  slow.leader.speed = 22;
  EXPECT_EQ(ScenarioJson(list[1]), json_as(slow, "slow"));

  EXPECT_EQ(ScenarioJson(list[2]), json_as(base, "explicit-1"));  // unnamed: its index

  ScenarioSpec third = base;
  third.follower.heading_error = -0.1;
  third.ring_radius = 9;
  third.ubar = Vec3(7, 5, 5);
  third.disturbance.gust_amplitude = Vec3(0.5, 0, 0);
  third.disturbance.gust_frequency = Vec3(0.2, 0, 0);
  EXPECT_EQ(ScenarioJson(list[3]), json_as(third, "explicit-2"));

  EXPECT_EQ(list[4].leader.kind, LeaderKind::kSturn);
  EXPECT_EQ(list[4].leader.amplitude, 0.3);
  EXPECT_EQ(list[4].leader.period, 40.0);  // the sturn default
  EXPECT_EQ(list[4].leader.speed, 28.0);   // the base's
  EXPECT_EQ(list[4].leader.chi0, 0.2);
  EXPECT_EQ(list[4].follower.position, Vec3(-140, 190, 905));
}

TEST(Explicit, IncludeBaseFalseDropsTheBase) {
  const auto list = ResolveScenarios(ParseConfig(std::string("{") + kBaseOnly + R"(,
      "scenarios": {"include_base": false, "explicit": [{"name": "only"}]}})", "x"));
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].name, "only");
  EXPECT_EQ(list[0].leader.speed, 28.0);  // still defaults to the base values
}

TEST(Explicit, BatchOrderIsBaseThenExplicitThenGenerators) {
  const auto list = ResolveScenarios(ParseConfig(R"({"scenarios": {
      "generators": [{"name": "a", "count": 2}, {"name": "b", "count": 3, "seed": 4}],
      "explicit": [{"name": "e1"}, {}]}})", "x"));
  std::vector<std::string> names;
  for (const ScenarioSpec& s : list) names.push_back(s.name);
  EXPECT_EQ(names, (std::vector<std::string>{"base", "e1", "explicit-1", "a-0", "a-1", "b-0",
                                             "b-1", "b-2"}));
}

// ---- Config errors ------------------------------------------------------------------------

struct ErrorCase {
  const char* name;
  const char* json;
  const char* message;
};

class ScenariosErrorTest : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ScenariosErrorTest, MessageNamesPathValueAndRule) {
  EXPECT_EQ(ErrorOf(GetParam().json), GetParam().message);
}

const ErrorCase kErrorCases[] = {
    {"IntervalMinAboveMax", R"({"scenarios": {"generators": [{"leader": {"speed": [35, 25]}}]}})",
     "scenarios.generators[0].leader.speed: min 35 > max 25"},
    {"IntervalEndBreaksRule",
     R"({"scenarios": {"generators": [{"leader": {"speed": [-1, 25]}}]}})",
     "scenarios.generators[0].leader.speed[0]: -1 must be >= 0"},
    {"IntervalWrongShape",
     R"({"scenarios": {"generators": [{"leader": {"speed": [1, 2, 3]}}]}})",
     "scenarios.generators[0].leader.speed: [1,2,3] must be a number or an interval [min, max]"},
    {"Interval3MinAboveMaxOnAnAxis",
     R"({"scenarios": {"generators": [{"follower":
         {"offset": {"min": [0, 0, 0], "max": [1, -1, 1]}}}]}})",
     "scenarios.generators[0].follower.offset: min 0 > max -1 on axis y"},
    {"Interval3WithoutMax",
     R"({"scenarios": {"generators": [{"follower": {"offset": {"min": [0, 0, 0]}}}]}})",
     R"(scenarios.generators[0].follower.offset: {"min":[0,0,0]} must give both min and max)"},
    // Integral bounds print without an exponent.
    {"CountZero", R"({"scenarios": {"generators": [{"count": 0}]}})",
     "scenarios.generators[0].count: 0 must be in [1, 100000]"},
    {"CountTooLarge", R"({"scenarios": {"generators": [{"name": "x"}, {"count": 100001}]}})",
     "scenarios.generators[1].count: 100001 must be in [1, 100000]"},
    {"CountNotInteger", R"({"scenarios": {"generators": [{"count": 2.5}]}})",
     "scenarios.generators[0].count: 2.5 must be an integer"},
    {"NegativeSeed", R"({"scenarios": {"generators": [{"seed": -1}]}})",
     "scenarios.generators[0].seed: -1 must be in [0, 9007199254740992]"},
    {"UnknownKindInList",
     R"({"scenarios": {"generators": [{"leader": {"kinds": ["straight", "strun"]}}]}})",
     R"(scenarios.generators[0].leader.kinds[1]: "strun" must be one of straight, sturn, turn (did you mean "sturn"?))"},
    {"EmptyKindList", R"({"scenarios": {"generators": [{"leader": {"kinds": []}}]}})",
     "scenarios.generators[0].leader.kinds: [] must be a non-empty array of names"},
    {"EmptyBatch", R"({"scenarios": {"include_base": false}})",
     "scenarios: the batch is empty (include_base is false and there are no explicit "
     "scenarios or generators)"},
    {"EmptyBatchWithEmptyLists",
     R"({"scenarios": {"include_base": false, "explicit": [], "generators": []}})",
     "scenarios: the batch is empty (include_base is false and there are no explicit "
     "scenarios or generators)"},
    {"UnknownKeyInGenerator", R"({"scenarios": {"generators": [{"cout": 3}]}})",
     R"(scenarios.generators[0].cout: unknown key (did you mean "count"?))"},
    {"UnknownKeyInGeneratorSubsection",
     R"({"scenarios": {"generators": [{"follower": {"sped": [1, 2]}}]}})",
     R"(scenarios.generators[0].follower.sped: unknown key (did you mean "speed"?))"},
    {"UnknownKeyInExplicit", R"({"scenarios": {"explicit": [{}, {"leader": {"sped": 3}}]}})",
     R"(scenarios.explicit[1].leader.sped: unknown key (did you mean "speed"?))"},
    {"ExplicitNotObject", R"({"scenarios": {"explicit": [3]}})",
     "scenarios.explicit[0]: 3 must be an object"},
    {"GeneratorsNotArray", R"({"scenarios": {"generators": {}}})",
     "scenarios.generators: {} must be an array of objects"},
    {"IncludeBaseNotBool", R"({"scenarios": {"include_base": 1}})",
     "scenarios.include_base: 1 must be true or false"},
    {"NonPositiveRadiusInterval", R"({"scenarios": {"generators": [{"ring_radius": [0, 1]}]}})",
     "scenarios.generators[0].ring_radius[0]: 0 must be > 0"},
    {"UnknownAggregationMetric", R"({"aggregation": {"overshot": "max"}})",
     R"(aggregation.overshot: unknown key (did you mean "overshoot"?))"},
    {"CvarAlphaAboveOne", R"({"aggregation": {"overshoot": "cvar:1.5"}})",
     "aggregation.overshoot: cvar alpha 1.5 must be in (0, 1]"},
    {"CvarAlphaZero", R"({"aggregation": {"settling_time": "cvar:0"}})",
     "aggregation.settling_time: cvar alpha 0 must be in (0, 1]"},
    {"CvarAlphaNotNumber", R"({"aggregation": {"overshoot": "cvar:x"}})",
     "aggregation.overshoot: cvar alpha 'x' is not a number (expected cvar:ALPHA with 0 < "
     "ALPHA <= 1)"},
    {"UnknownAggregation", R"({"aggregation": {"default": "median"}})",
     "aggregation.default: unknown aggregation 'median' (expected mean, max or cvar:ALPHA "
     "with 0 < ALPHA <= 1)"},
    {"AggregationNotString", R"({"aggregation": {"overshoot": 3}})",
     "aggregation.overshoot: 3 must be a string"},
};

INSTANTIATE_TEST_SUITE_P(All, ScenariosErrorTest, ::testing::ValuesIn(kErrorCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Aggregation, DefaultAppliesToEveryMetricNotNamed) {
  const Config c = ParseConfig(
      R"({"aggregation": {"default": "cvar:0.2", "overshoot": "max"}})", "a");
  for (int m = 0; m < kNumMetrics; ++m) {
    SCOPED_TRACE(MetricNames()[m]);
    if (MetricNames()[m] == "overshoot") {
      EXPECT_EQ(c.aggregation.For(m).kind, AggregationKind::kMax);
    } else {
      EXPECT_EQ(c.aggregation.For(m).kind, AggregationKind::kCvar);
      EXPECT_EQ(c.aggregation.For(m).alpha, 0.2);
    }
  }
  // The resolved config reloads to the same aggregation.
  const Config again = ConfigFromJson(c.resolved, "b");
  for (int m = 0; m < kNumMetrics; ++m) {
    EXPECT_EQ(again.aggregation.For(m).kind, c.aggregation.For(m).kind);
    EXPECT_EQ(again.aggregation.For(m).alpha, c.aggregation.For(m).alpha);
  }
}

TEST(Scenarios, ResolvedConfigReloadsToTheSameBatch) {
  const Config a = WideConfig();
  const Config b = ConfigFromJson(a.resolved, "other");
  EXPECT_EQ(Dumps(ResolveScenarios(a)), Dumps(ResolveScenarios(b)));
}

// ---- ringtune scenarios -------------------------------------------------------------------

TEST(Explicit, CanSetPositionWhenTheBaseUsesAnOffset) {
  const Config c = ParseConfig(R"({"follower": {"offset": [-30, 0, 0]},
      "scenarios": {"explicit": [{"follower": {"position": [-350, -520, 1010]}}]}})", "x");
  const auto list = ResolveScenarios(c);
  ASSERT_EQ(list.size(), 2u);
  EXPECT_TRUE(list[1].follower.has_position);
  EXPECT_FALSE(list[1].follower.has_offset);
  EXPECT_EQ(list[1].follower.position, Vec3(-350, -520, 1010));
}

}  // namespace
}  // namespace ringtune
