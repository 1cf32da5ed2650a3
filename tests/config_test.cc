// Config loading: every error path's message text, overrides, resolved output, and the
// shipped configs against spec section 2.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/config/json.h"

namespace ringtune {
namespace {

/// The ConfigError message of parsing `text` (with overrides), or "" if it loads.
std::string ErrorOf(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    ParseConfig(text, "test.json", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

struct ErrorCase {
  const char* name;
  const char* json;
  const char* message;
};

class ConfigErrorTest : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ConfigErrorTest, MessageNamesPathValueAndRule) {
  EXPECT_EQ(ErrorOf(GetParam().json), GetParam().message);
}

const ErrorCase kErrorCases[] = {
    {"UnknownKeyWithSuggestion", R"({"leader": {"sped": 30}})",
     R"(leader.sped: unknown key (did you mean "speed"?))"},
    {"UnknownTopLevelKey", R"({"gainz": {}})", R"(gainz: unknown key (did you mean "gains"?))"},
    {"UnknownKeyNoSuggestion", R"({"sim": {"zzzzzz": 1}})", "sim.zzzzzz: unknown key"},
    {"WrongType", R"({"sim": {"dt": "fast"}})", R"(sim.dt: "fast" must be a number)"},
    {"NanAsString", R"({"gains": {"mu1": "NaN"}})",
     R"(gains.mu1: "NaN" must be a number (NaN and Inf are not allowed))"},
    {"InfAsString", R"({"gains": {"k2": "inf"}})",
     R"(gains.k2: "inf" must be a number (NaN and Inf are not allowed))"},
    {"NegativeDt", R"({"sim": {"dt": -0.01}})", "sim.dt: -0.01 must be > 0"},
    {"ZeroT", R"({"sim": {"T": 0}})", "sim.T: 0 must be > 0"},
    {"DtLargerThanT", R"({"sim": {"dt": 2, "T": 1}})", "sim.dt: 2 must be <= sim.T (1)"},
    {"TNotMultipleOfDt", R"({"sim": {"dt": 0.01, "T": 1.005}})",
     "sim.T: 1.005 must be a whole multiple of sim.dt (0.01)"},
    {"ZeroRadius", R"({"ring": {"radius": 0}})", "ring.radius: 0 must be > 0"},
    {"NegativeLimitComponent", R"({"controller": {"ubar": [10, -5, 5]}})",
     "controller.ubar[1]: -5 must be > 0"},
    {"VectorOfWrongSize", R"({"controller": {"ubar": [10, 5]}})",
     "controller.ubar: [10,5] must be an array of 3 numbers"},
    {"UnknownEnum", R"({"leader": {"kind": "zigzag"}})",
     R"(leader.kind: "zigzag" must be one of straight, sturn, turn)"},
    {"EnumTypo", R"({"leader": {"kind": "strait"}})",
     R"(leader.kind: "strait" must be one of straight, sturn, turn (did you mean "straight"?))"},
    {"FieldOfAnotherKind", R"({"leader": {"kind": "straight", "amplitude": 0.5}})",
     "leader.amplitude: applies to leader kind sturn only, not to straight"},
    {"Gamma0ForSturn", R"({"leader": {"kind": "sturn", "gamma0": 0.1}})",
     "leader.gamma0: does not apply to leader kind sturn (it flies level, gamma = 0)"},
    {"PositionAndOffset", R"({"follower": {"position": [0,0,0], "offset": [1,0,0]}})",
     "follower.offset: give either position or offset, not both"},
    {"SectionNotObject", R"({"sim": 5})", "sim: 5 must be an object"},
    {"RootNotObject", R"([1, 2])", "config: [1,2] must be a JSON object"},
    {"NullWhereNumberRequired", R"({"gains": {"mu1": null}})",
     "gains.mu1: null must be a number"},
    {"BadNullableType", R"({"gains": {"vref_max": "none"}})",
     R"(gains.vref_max: "none" must be a number or null)"},
    {"NonPositiveCap", R"({"gains": {"vref_max": 0}})", "gains.vref_max: 0 must be > 0"},
    {"NegativeMu2", R"({"gains": {"mu2": -1}})", "gains.mu2: -1 must be >= 0"},
    {"DesignPerGainNegative", R"({"tuner": {"initial_design_per_gain": -1}})",
     "tuner.initial_design_per_gain: -1 must be in [0, 1000]"},
    {"DesignPerGainFraction", R"({"tuner": {"initial_design_per_gain": 2.5}})",
     "tuner.initial_design_per_gain: 2.5 must be an integer"},
    {"AmplitudeTooLarge", R"({"leader": {"kind": "sturn", "amplitude": 4}})",
     "leader.amplitude: 4 must be in [-3.141592653589793, 3.141592653589793]"},
    {"NameNotString", R"({"name": 3})", "name: 3 must be a string"},
    {"TooLargeForDouble", R"({"sim": {"T": 1e400}})",
     "sim.T: 1e400 must be a finite number (too large for a double)"},
};

INSTANTIATE_TEST_SUITE_P(All, ConfigErrorTest, ::testing::ValuesIn(kErrorCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ConfigTest, InvalidAndTruncatedJsonNameTheOrigin) {
  const std::string truncated = ErrorOf(R"({"sim": {"dt": 0.01)");
  EXPECT_EQ(truncated.rfind("test.json: not valid JSON: parse error at line 1, column 20", 0), 0u)
      << truncated;
  const std::string garbage = ErrorOf("hello");
  EXPECT_EQ(garbage.rfind("test.json: not valid JSON: parse error at line 1, column 1", 0), 0u)
      << garbage;
}

TEST(ConfigTest, MissingFileNamesThePath) {
  try {
    LoadConfig("/nonexistent/dir/cfg.json");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "cannot read config '/nonexistent/dir/cfg.json': No such file or directory");
  }
}

TEST(ConfigTest, UnknownBuiltinListsTheKnownOnes) {
  try {
    LoadConfig("builtin:nope");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind("unknown builtin config 'nope' (builtin configs: ", 0), 0u) << msg;
    EXPECT_NE(msg.find("paper_case2_damped"), std::string::npos) << msg;
  }
}

TEST(ConfigTest, EmptyObjectGivesThePaperDefaults) {
  const Config c = ParseConfig("{}", "dir/my_run.json");
  EXPECT_EQ(c.name, "my_run");
  EXPECT_EQ(c.gains.mu1, 10.0);
  EXPECT_EQ(c.gains.mu2, 2.0);
  EXPECT_EQ(c.gains.k, 0.5);
  EXPECT_EQ(c.gains.k2, 2.0);
  EXPECT_EQ(c.gains.k3, 1.0);
  EXPECT_TRUE(std::isinf(c.gains.vref_max));
  EXPECT_EQ(c.sim.dt, 0.01);
  EXPECT_EQ(c.sim.T, 60.0);
  EXPECT_EQ(c.ring.radius, 10.0);
  EXPECT_EQ(c.controller.ubar, Vec3(10, 5, 5));
}

TEST(ConfigTest, OverridesGoThroughValidation) {
  const Config c = ParseConfig("{}", "x", {"gains.mu1=1", "leader.kind=sturn",
                                           "controller.ubar.1=7", "gains.vref_max=20"});
  EXPECT_EQ(c.gains.mu1, 1.0);
  EXPECT_EQ(c.leader.kind, LeaderKind::kSturn);
  EXPECT_EQ(c.controller.ubar, Vec3(10, 7, 5));
  EXPECT_EQ(c.gains.vref_max, 20.0);

  EXPECT_EQ(ErrorOf("{}", {"gains.mu1=-1"}), "gains.mu1: -1 must be > 0");
  EXPECT_EQ(ErrorOf("{}", {"gains.mu=1"}), R"(gains.mu: unknown key (did you mean "mu1"?))");
  EXPECT_EQ(ErrorOf("{}", {"gains.mu1"}), "--set gains.mu1: expected path=value");
  EXPECT_EQ(ErrorOf(R"({"sim": {"dt": 0.01}})", {"sim.dt.x=1"}),
            "--set sim.dt.x: sim.dt is 0.01, not an object");
  EXPECT_EQ(ErrorOf(R"({"controller": {"ubar": [1,2,3]}})", {"controller.ubar.3=1"}),
            "--set controller.ubar.3: controller.ubar is an array of 3, index '3' is not in it");
  EXPECT_EQ(ErrorOf("{}", {"gains..k=1"}), "--set gains..k=1: empty path segment");
}

TEST(ConfigTest, ResolvedConfigReloadsToTheSameConfig) {
  const Config a = LoadConfig("builtin:paper_sturn", {"follower.heading_error=0.1"});
  const Config b = ConfigFromJson(a.resolved, "other");
  EXPECT_EQ(a.resolved, b.resolved);
  EXPECT_EQ(b.name, "paper_sturn");
  EXPECT_EQ(b.follower.heading_error, 0.1);
  EXPECT_TRUE(a.resolved["gains"]["vref_max"].is_null());
  EXPECT_EQ(a.resolved["leader"]["kind"], "sturn");
}

}  // namespace
}  // namespace ringtune

namespace {

// Numbers in messages: rounded to 10 significant digits, then the shortest text.
TEST(HumanNumber, DropsRoundingNoiseAndKeepsTenDigits) {
  EXPECT_EQ(ringtune::HumanNumber(10.000000000000002), "10");
  EXPECT_EQ(ringtune::HumanNumber(1.0000000000000004e-06), "1e-06");
  EXPECT_EQ(ringtune::HumanNumber(0.30000000000000004), "0.3");
  EXPECT_EQ(ringtune::HumanNumber(60), "60");
  EXPECT_EQ(ringtune::HumanNumber(0.12345678912345), "0.1234567891");
  EXPECT_EQ(ringtune::HumanNumber(-2.5e-300), "-2.5e-300");
  EXPECT_EQ(ringtune::HumanNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(ringtune::HumanNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(ringtune::HumanNumber(std::nan("")), "nan");
}

}  // namespace
