// The validation boundaries: IsValid() per spec struct, and Resolve() after a typed edit.
#include <gtest/gtest.h>

#include <string>

#include "ringtune/config/config.h"
#include "ringtune/config/errors.h"

namespace ringtune {
namespace {

TEST(ConfigValidate, DefaultsAreValid) {
  std::string error = "untouched";
  EXPECT_TRUE(IsValid(LoadConfig("builtin:paper_tune"), &error));
  EXPECT_EQ(error, "untouched");
}

TEST(ConfigValidate, EachSpecStructNamesThePathValueAndRule) {
  std::string error;
  TunerSpec t;
  t.bounds[0] = {5.0, 1.0, false};
  EXPECT_FALSE(IsValid(t, &error));
  EXPECT_EQ(error, "tuner.bounds.mu1: min 5 > max 1");

  t = TunerSpec{};
  t.bounds[2] = {0.0, 2.0, true};
  EXPECT_FALSE(IsValid(t, &error));
  EXPECT_EQ(error, "tuner.bounds.k.min: 0 must be > 0 for a log-scale gain");

  t = TunerSpec{};
  t.budget = 0;
  EXPECT_FALSE(IsValid(t, &error));
  EXPECT_EQ(error, "tuner.budget: 0 must be >= 1");

  SimSettings sim;
  sim.dt = 0.03;
  sim.T = 1.0;
  EXPECT_FALSE(IsValid(sim, &error));
  EXPECT_EQ(error, "sim.T: 1 must be a whole multiple of sim.dt (0.03)");

  ScenariosSpec scenarios;
  scenarios.include_base = false;
  EXPECT_FALSE(IsValid(scenarios, &error));
  EXPECT_NE(error.find("scenarios: the batch is empty"), std::string::npos) << error;

  CompareSpec compare;
  compare.gradient_vref_max = {30.0, 10.0, false};
  EXPECT_FALSE(IsValid(compare, &error));
  EXPECT_EQ(error, "compare.gradient_vref_max: min 30 > max 10");

  SanitySpec sanity;
  sanity.thresholds.push_back({"peak_xi", 1.0});
  EXPECT_FALSE(IsValid(sanity, TunerSpec{}, &error));
  EXPECT_EQ(error.rfind("sanity.thresholds[0].metric: \"peak_xi\" is not one of tuner.objectives", 0),
            0u)
      << error;
}

TEST(ConfigValidate, TheFileAndTheTypedPathGiveTheSameMessage) {
  try {
    ParseConfig(R"({"tuner": {"bounds": {"mu1": {"min": 5, "max": 1}}}})", "x");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "tuner.bounds.mu1: min 5 > max 1");
  }
  Config c = LoadConfig("builtin:paper_tune");
  c.tuner.bounds[0] = {5.0, 1.0, false};
  try {
    Resolve(&c);
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "tuner.bounds.mu1: min 5 > max 1");
  }
}

TEST(ConfigValidate, ResolveRewritesTheResolvedConfig) {
  Config c = LoadConfig("builtin:paper_tune");
  c.tuner.budget = 123;
  c.tuner.seed = 7;
  Resolve(&c);
  EXPECT_EQ(c.resolved["tuner"]["budget"], 123);
  EXPECT_EQ(c.resolved["tuner"]["seed"], 7);
  // The typed edit and the --set path give the same resolved config.
  const Config s = LoadConfig("builtin:paper_tune", {"tuner.budget=123", "tuner.seed=7"});
  EXPECT_EQ(c.resolved, s.resolved);
}

TEST(ConfigValidate, DriversAreEnumsWithTheirNames) {
  const Config c = LoadConfig("builtin:paper_tune", {"tuner.drivers=[\"ceres\", \"nlopt\"]"});
  ASSERT_EQ(c.tuner.drivers.size(), 2u);
  EXPECT_EQ(c.tuner.drivers[0], DriverKind::kCeres);
  EXPECT_EQ(c.tuner.drivers[1], DriverKind::kNlopt);
  EXPECT_EQ(c.resolved["tuner"]["drivers"], nlohmann::json::parse(R"(["ceres", "nlopt"])"));
  DriverKind k;
  EXPECT_FALSE(ParseDriverKind("cere", &k));
}

}  // namespace
}  // namespace ringtune
