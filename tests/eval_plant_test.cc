// Plant assembly from a config: the follower's leader-frame offset, and the shipped paper
// configs as the spec pins them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ringtune/config/config.h"
#include "ringtune/eval/batch.h"
#include "ringtune/eval/plant.h"

namespace ringtune {
namespace {

TEST(ConfigTest, FollowerOffsetIsInTheLeaderFrame) {
  // Leader heading 90 deg: the leader-frame offset (-10, 0, 0) is 10 m behind, i.e. -y.
  const Config c = ParseConfig(
      R"({"leader": {"kind": "straight", "position": [1, 2, 3], "chi0": 1.5707963267948966},
          "follower": {"offset": [-10, 0, 0], "speed": 20, "heading_error": 0}})",
      "x");
  const Plant p = MakePlant(c, BaseScenario(c));
  EXPECT_NEAR(p.follower.position.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.follower.position.y(), -8.0, 1e-12);
  EXPECT_NEAR(p.follower.position.z(), 3.0, 1e-12);
  EXPECT_NEAR(p.follower.velocity.x(), 0.0, 1e-12);
  EXPECT_NEAR(p.follower.velocity.y(), 20.0, 1e-12);
}

// Spec section 2 pins the three paper configs.
TEST(ConfigTest, ShippedPaperConfigsMatchTheSpec) {
  for (const char* name : {"paper_case1_gradient", "paper_case2_damped", "paper_sturn"}) {
    SCOPED_TRACE(name);
    const Config file = LoadConfig(std::string(RINGTUNE_SOURCE_DIR) + "/configs/" + name + ".json");
    const Config builtin = LoadConfig(std::string("builtin:") + name);
    EXPECT_EQ(file.resolved, builtin.resolved);
    const Plant p = MakePlant(file, BaseScenario(file));
    const LeaderState l0 = p.leader.Eval(0.0);
    EXPECT_EQ(l0.p, Vec3(-300, -500, 1000));
    EXPECT_EQ(p.leader.params().speed, 30.0);
    EXPECT_EQ(p.ring.radius, 10.0);
    EXPECT_EQ(p.ring.center, Vec3(-10, 0, 0));
    EXPECT_EQ(p.ring.frame, RingFrame::kInertial);
    EXPECT_EQ(p.controller.ubar, Vec3(10, 5, 5));
    EXPECT_EQ(p.controller.switching, Switching::kTanh);
    EXPECT_EQ(p.controller.beta, 5.0);
    EXPECT_EQ(p.filter.wn, 20.0);
    EXPECT_EQ(p.filter.zeta, 0.9);
    EXPECT_TRUE(std::isinf(p.filter.magnitude_limit));
    EXPECT_TRUE(std::isinf(p.filter.rate_limit));
    EXPECT_EQ(p.sim.dt, 0.01);
    EXPECT_EQ(file.gains.mu1, 10.0);
    EXPECT_EQ(file.gains.k, 0.5);
    EXPECT_EQ(file.gains.k2, 2.0);
    EXPECT_EQ(file.gains.k3, 1.0);
    EXPECT_NEAR((p.follower.velocity - Vec3(25, 0, 0)).norm(), 0.0, 1e-12);
  }
  const Config c1 = LoadConfig("builtin:paper_case1_gradient");
  EXPECT_EQ(c1.gains.mu2, 0.0);
  EXPECT_EQ(c1.gains.vref_max, 20.0);
  EXPECT_EQ(c1.sim.T, 60.0);
  EXPECT_EQ(c1.follower.position, Vec3(-350, -520, 1010));
  const Config c2 = LoadConfig("builtin:paper_case2_damped");
  EXPECT_EQ(c2.gains.mu2, 2.0);
  EXPECT_TRUE(std::isinf(c2.gains.vref_max));
  EXPECT_EQ(c2.leader.kind, LeaderKind::kStraight);
  const Config s = LoadConfig("builtin:paper_sturn");
  EXPECT_EQ(s.leader.kind, LeaderKind::kSturn);
  EXPECT_EQ(s.leader.amplitude, 0.6);
  EXPECT_EQ(s.leader.period, 40.0);
  EXPECT_EQ(s.sim.T, 120.0);
  EXPECT_EQ(s.gains.mu2, 2.0);
  EXPECT_EQ(s.follower.position, Vec3(-320, -550, 1050));
}

// paper_sturn_ff is paper_sturn with reference.feedforward, and the switch reaches every plant
// of a batch; the resolved config writes the section only when it is on.
TEST(ConfigTest, PaperSturnFfIsPaperSturnWithTheFeedForward) {
  const Config s = LoadConfig("builtin:paper_sturn");
  const Config ff = LoadConfig("builtin:paper_sturn_ff");
  EXPECT_FALSE(s.reference.feedforward);
  EXPECT_TRUE(ff.reference.feedforward);
  EXPECT_FALSE(s.resolved.contains("reference"));
  EXPECT_EQ(ff.resolved.at("reference").at("feedforward"), true);
  nlohmann::json a = s.resolved, b = ff.resolved;
  for (nlohmann::json* j : {&a, &b}) {
    j->erase("name");
    j->erase("description");
    j->erase("reference");
  }
  EXPECT_EQ(a, b);
  EXPECT_FALSE(MakePlant(s, BaseScenario(s)).reference.feedforward);
  EXPECT_TRUE(MakePlant(ff, BaseScenario(ff)).reference.feedforward);
  const Config batch = LoadConfig("builtin:paper_tune", {"reference.feedforward=true"});
  const Batch b16(batch);
  ASSERT_GT(b16.size(), 1u);
  for (size_t i = 0; i < b16.size(); ++i) EXPECT_TRUE(b16.plant(i).reference.feedforward) << i;
  const Batch plain(LoadConfig("builtin:paper_tune"));
  for (size_t i = 0; i < plain.size(); ++i) EXPECT_FALSE(plain.plant(i).reference.feedforward);
}

}  // namespace
}  // namespace ringtune
