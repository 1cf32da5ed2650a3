// Simulate() allocates nothing (core/simulate.h's contract), checked by counting every call of the
// global operator new while it runs: straight, sturn and turn leaders, with disturbances on, and
// with the optional paths (leader ring frame, sign switching, v_ref cap, filter limits, the
// reference's feed-forward).
//
// The counting operators (tests/alloc_counter.h) are global for the whole ringtune_core_tests binary. They only
// count (one relaxed atomic increment) and forward to malloc/free, so the other tests are
// unaffected. Eigen's own dynamic allocations would go through malloc, not operator new; the core
// uses fixed-size Eigen types only, which never allocate.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"
#include "tests/alloc_counter.h"
#include "tests/core_paper_cases.h"

namespace ringtune {
namespace {

long Allocations() { return AllocationCount(); }

// Kept where the optimiser cannot drop the allocation that the sanity test makes.
std::vector<double>* volatile g_escape = nullptr;

/// A disturbance with every part on: constant wind and a gust on each axis.
Disturbance Windy() {
  Disturbance d;
  d.constant = Vec3(0.3, -0.2, 0.1);
  d.gust_amplitude = Vec3(0.5, 0.4, 0.2);
  d.gust_frequency = Vec3(0.1, 0.2, 0.05);
  d.gust_phase = Vec3(0.0, 1.0, 2.0);
  return d;
}

Plant WithLeader(Plant plant, LeaderKind kind) {
  LeaderParams lp = plant.leader.params();
  lp.kind = kind;
  if (kind == LeaderKind::kSturn) lp.gamma0 = 0.0;
  plant.leader = LeaderModel(lp);
  return plant;
}

struct CountedRun {
  long allocations = 0;
  SimStatus status;
  long samples = 0;
  double error_sum = 0.0;
};

/// Simulate() with a trivial observer; counts the allocations of the call alone.
CountedRun CountSimulate(const Plant& plant, const Gains& gains) {
  CountedRun r;
  auto observer = [&r](const Sample& s) {
    ++r.samples;
    r.error_sum += s.ring_error;
  };
  const long before = Allocations();
  r.status = Simulate(plant, gains, observer);
  r.allocations = Allocations() - before;
  return r;
}

void ExpectNoAllocation(const Plant& plant, const Gains& gains) {
  const CountedRun r = CountSimulate(plant, gains);
  EXPECT_EQ(r.allocations, 0);
  // The whole horizon ran (so the zero covers every step), and the observer saw every sample.
  EXPECT_FALSE(r.status.diverged()) << TerminationName(r.status.termination);
  EXPECT_EQ(r.status.steps, plant.sim.Steps());
  EXPECT_EQ(r.samples, plant.sim.Steps() + 1);
  EXPECT_TRUE(std::isfinite(r.error_sum));
}

TEST(CoreAlloc, CounterSeesOperatorNew) {
  const long before = Allocations();
  g_escape = new std::vector<double>(100, 1.0);
  const long after = Allocations();
  delete g_escape;
  g_escape = nullptr;
  EXPECT_GE(after - before, 2);  // the vector object and its buffer
}

TEST(CoreAlloc, SimulateStraightLeader) {
  const test::PaperCase c = test::PaperCase2Damped();
  ExpectNoAllocation(c.plant, c.gains);
  Plant windy = c.plant;
  windy.disturbance = Windy();
  ExpectNoAllocation(windy, c.gains);
}

TEST(CoreAlloc, SimulateSturnLeader) {
  const test::PaperCase c = test::PaperSturn();
  ASSERT_EQ(c.plant.leader.params().kind, LeaderKind::kSturn);
  ExpectNoAllocation(c.plant, c.gains);
  Plant windy = c.plant;
  windy.disturbance = Windy();
  ExpectNoAllocation(windy, c.gains);
}

TEST(CoreAlloc, SimulateTurnLeader) {
  const test::PaperCase c = test::PaperCase2Damped();
  Plant turn = WithLeader(c.plant, LeaderKind::kTurn);
  ExpectNoAllocation(turn, c.gains);
  turn.disturbance = Windy();
  ExpectNoAllocation(turn, c.gains);
}

TEST(CoreAlloc, SimulateOptionalPaths) {
  // Case 1's v_ref cap, the leader ring frame, sign switching and both filter limits, on every
  // leader kind, with wind.
  const test::PaperCase c = test::PaperCase1Gradient();
  for (LeaderKind kind : {LeaderKind::kStraight, LeaderKind::kSturn, LeaderKind::kTurn}) {
    SCOPED_TRACE(LeaderKindName(kind));
    Plant p = WithLeader(c.plant, kind);
    p.disturbance = Windy();
    p.ring.frame = RingFrame::kLeader;
    p.controller.switching = Switching::kSign;
    p.filter.magnitude_limit = 25.0;
    p.filter.rate_limit = 40.0;
    const CountedRun r = CountSimulate(p, c.gains);
    EXPECT_EQ(r.allocations, 0);
    EXPECT_EQ(r.samples, r.status.steps + 1);
  }
}

TEST(CoreAlloc, SimulateWithFeedForward) {
  // reference.feedforward's loop, in both ring frames, on the leaders whose frame turns.
  const test::PaperCase c = test::PaperSturn();
  for (LeaderKind kind : {LeaderKind::kSturn, LeaderKind::kTurn}) {
    for (RingFrame frame : {RingFrame::kInertial, RingFrame::kLeader}) {
      SCOPED_TRACE(LeaderKindName(kind));
      Plant p = WithLeader(c.plant, kind);
      p.ring.frame = frame;
      p.reference.feedforward = true;
      ASSERT_TRUE(UsesFeedForward(p));
      ExpectNoAllocation(p, c.gains);
    }
  }
}

TEST(CoreAlloc, DivergedRunAllocatesNothing) {
  // A run stopped by a divergence bound takes the early exit; that path allocates nothing either.
  test::PaperCase c = test::PaperCase2Damped();
  c.plant.sim.max_speed = 1.0;  // |v_f - v_l| = 5 m/s at t = 0: stops before the first sample
  CountedRun r = CountSimulate(c.plant, c.gains);
  EXPECT_EQ(r.allocations, 0);
  EXPECT_TRUE(r.status.diverged());
  c = test::PaperCase2Damped();
  c.plant.sim.max_distance = 55.0;  // |p_f - p_l| starts at ~54.8 m and grows at first
  r = CountSimulate(c.plant, c.gains);
  EXPECT_EQ(r.allocations, 0);
  EXPECT_TRUE(r.status.diverged());
  EXPECT_GT(r.samples, 0);
}

}  // namespace
}  // namespace ringtune
