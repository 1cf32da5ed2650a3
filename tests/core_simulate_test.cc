// The RK4 simulator (core/simulate.h):
//   - RK4's order 4, measured on a smooth (unsaturated) configuration;
//   - bit-identical reruns;
//   - divergence handling.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"
#include "tests/core_paper_cases.h"
#include "tests/core_series.h"

namespace ringtune {
namespace {

// ---------------------------------------------------------------------------------------------
// RK4's order.

/// The full state at T as one vector.
Eigen::Matrix<double, 15, 1> FinalState(const Plant& plant, const Gains& gains) {
  Eigen::Matrix<double, 15, 1> v;
  v.setConstant(std::numeric_limits<double>::quiet_NaN());
  const long n = plant.sim.Steps();
  Simulate(plant, gains, [&](const Sample& s) {
    if (s.k != n) return;
    v << s.x.p, s.x.v, s.x.xi, s.x.x1, s.x.x2;
  });
  return v;
}

/// Runs a smooth (never saturated) version of a case at dt, dt/2 and dt/32, returns
/// err(dt) / err(dt/2).
double Rk4Ratio(PaperCase c, const char* name) {
  c.plant.controller.ubar = Vec3::Constant(1e6);  // nothing saturates
  c.plant.controller.switching = Switching::kTanh;
  c.plant.sim.T = 10.0;
  const double dt = 0.02;
  // Confirm the configuration really is smooth: no saturated sample at the coarse step.
  bool saturated = false;
  Plant coarse = c.plant;
  coarse.sim.dt = dt;
  Simulate(coarse, c.gains, [&](const Sample& s) {
    for (int a = 0; a < 3; ++a) saturated = saturated || std::fabs(s.out.ud[a]) > 1e6;
  });
  EXPECT_FALSE(saturated) << name;
  auto at = [&](double h) {
    Plant p = c.plant;
    p.sim.dt = h;
    return FinalState(p, c.gains);
  };
  const auto ref = at(dt / 32.0);
  const double e1 = (at(dt) - ref).cwiseAbs().maxCoeff();
  const double e2 = (at(dt / 2.0) - ref).cwiseAbs().maxCoeff();
  const double ratio = e1 / e2;
  std::printf("RK4 %s: err(%.3g)=%.3e err(%.3g)=%.3e ratio %.3f\n", name, dt, e1, dt / 2, e2, ratio);
  EXPECT_TRUE(ref.allFinite()) << name;
  EXPECT_GT(e2, 1e-11) << name << ": round-off would dominate";
  return ratio;
}

TEST(CoreRk4, FourthOrderStraightLeader) {
  const double ratio = Rk4Ratio(PaperCase2Damped(), "straight");
  RecordProperty("ratio", std::to_string(ratio));
  EXPECT_GE(ratio, 12.0);
  EXPECT_LE(ratio, 20.0);
}

TEST(CoreRk4, FourthOrderSturnLeader) {
  const double ratio = Rk4Ratio(PaperSturn(), "sturn");
  RecordProperty("ratio", std::to_string(ratio));
  EXPECT_GE(ratio, 12.0);
  EXPECT_LE(ratio, 20.0);
}

// ---------------------------------------------------------------------------------------------
// Determinism.

TEST(CoreDeterminism, RerunsAreBitIdentical) {
  for (int which = 0; which < 3; ++which) {
    const PaperCase c = which == 0 ? PaperCase1Gradient() : which == 1 ? PaperCase2Damped() : PaperSturn();
    const Series a = Record(c.plant, c.gains);
    const Series b = Record(c.plant, c.gains);
    const Series& cached = which == 0 ? Case1() : which == 1 ? Case2() : Sturn();
    ASSERT_EQ(a.raw.size(), b.raw.size());
    ASSERT_EQ(a.raw.size(), cached.raw.size());
    ASSERT_GT(a.raw.size(), 6000u * 50u);
    EXPECT_EQ(std::memcmp(a.raw.data(), b.raw.data(), a.raw.size() * sizeof(double)), 0) << which;
    EXPECT_EQ(std::memcmp(a.raw.data(), cached.raw.data(), a.raw.size() * sizeof(double)), 0) << which;
    EXPECT_EQ(a.status.steps, b.status.steps);
  }
}

// ---------------------------------------------------------------------------------------------
// Divergence.

TEST(CoreDivergence, AbsurdGainsStopEarlyWithFiniteSamples) {
  for (int which = 0; which < 3; ++which) {
    PaperCase c = which == 0 ? PaperCase1Gradient() : which == 1 ? PaperCase2Damped() : PaperSturn();
    c.gains.k2 = 1e9;
    c.plant.sim.dt = 0.01;
    const Series s = Record(c.plant, c.gains);
    std::printf("k2=1e9 case %d: %s after %ld steps (t=%.2f)\n", which,
                TerminationName(s.status.termination), s.status.steps, s.status.t_end);
    EXPECT_TRUE(s.status.diverged()) << which;
    EXPECT_NE(s.status.termination, Termination::kCompleted);
    EXPECT_LT(s.status.steps, c.plant.sim.Steps()) << which;
    EXPECT_EQ(static_cast<long>(s.size()), s.status.steps + 1);
    EXPECT_DOUBLE_EQ(s.status.t_end, s.t.back());
    EXPECT_TRUE(s.all_finite) << which << ": the observer saw a non-finite value";
  }
}

TEST(CoreDivergence, NanInitialStateIsNonFinite) {
  PaperCase c = PaperCase2Damped();
  c.plant.follower.position.y() = std::numeric_limits<double>::quiet_NaN();
  const Series s = Record(c.plant, c.gains);
  EXPECT_EQ(s.status.termination, Termination::kNonFinite);
  EXPECT_TRUE(s.status.diverged());
  EXPECT_EQ(s.status.steps, -1);  // no sample observed

  PaperCase d = PaperCase2Damped();
  d.plant.follower.velocity.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Record(d.plant, d.gains).status.termination, Termination::kNonFinite);
}

// Simulate() checks the initial state before the first observer call: a non-finite initial
// state never reaches the observer (spec section 3: NaN never reaches a report), and an initial
// state outside a bound is flagged at once.
TEST(CoreDivergence, NonFiniteInitialStateIsNeverObserved) {
  PaperCase c = PaperCase2Damped();
  c.plant.follower.position.y() = std::numeric_limits<double>::quiet_NaN();
  const Series s = Record(c.plant, c.gains);
  EXPECT_EQ(s.status.termination, Termination::kNonFinite);
  EXPECT_EQ(s.status.steps, -1);
  EXPECT_TRUE(s.all_finite) << "the observer saw sample 0 with a NaN state";

  PaperCase far = PaperCase2Damped();
  far.plant.sim.max_distance = 10.0;  // |p_d(0)| = 54.77 m
  const Series f = Record(far.plant, far.gains);
  EXPECT_EQ(f.status.termination, Termination::kDistance);
  EXPECT_EQ(f.status.steps, -1);
}

TEST(CoreDivergence, DistanceAndSpeedBounds) {
  PaperCase c = PaperCase2Damped();
  c.plant.follower.velocity = Vec3(25.0, 0.0, 0.0);
  // |p_d| starts at 54.77 m and peaks at 55.66 m (t = 0.39 s) as the slower follower drops back.
  c.plant.sim.max_distance = 55.2;
  const Series s = Record(c.plant, c.gains);
  EXPECT_EQ(s.status.termination, Termination::kDistance);
  EXPECT_GT(s.status.steps, 0);
  EXPECT_LT(s.status.t_end, 0.39);
  EXPECT_TRUE(s.all_finite);

  PaperCase d = PaperCase2Damped();
  d.plant.sim.max_speed = 5.5;  // |v_f - v_l| = 5 at t = 0 and peaks at 9.37 m/s
  EXPECT_EQ(Record(d.plant, d.gains).status.termination, Termination::kSpeed);

  PaperCase e = PaperCase2Damped();
  e.plant.sim.max_internal = 12.0;  // max |xi_i| is 12.84 m/s, early in the run
  EXPECT_EQ(Record(e.plant, e.gains).status.termination, Termination::kInternal);
}

}  // namespace
}  // namespace ringtune
