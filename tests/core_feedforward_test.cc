// The feed-forward of the ring's own motion (reference.feedforward; core/ring.h RingFeedForward,
// core/model.h UsesFeedForward, core/simulate.h):
//   - the analytic term against central differences of the leader model, at 100 seeded random
//     times for sturn and turn leaders: d(R c^L)/dt (inertial frame) and d/dt(R R(t0)^T p_d)
//     (leader frame);
//   - on paper_sturn with the term, the radial ring error |rho - Rr| over [40, 120] s is at most
//     0.01 m, against at least 0.5 m without it (inertial frame; the leader frame likewise);
//   - with a leader whose frame does not turn (straight, in both ring frames, a turn at rate 0,
//     an S-turn of amplitude 0), the switch changes no bit of any sample;
//   - the switch reaches x1(0) = v_ref(0) and shifts v_ref and s by exactly the term.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"
#include "tests/core_paper_cases.h"
#include "tests/core_scalar.h"

namespace ringtune {
namespace {

using test::PaperCase;
using test::PaperCase2Damped;
using test::PaperSturn;

struct NamedLeader {
  std::string name;
  LeaderParams params;
};

/// The leaders whose frame turns: the paper's S-turn, an S-turn with a negative amplitude and
/// an offset course, a level turn, a helix with a negative rate.
std::vector<NamedLeader> TurningLeaders() {
  std::vector<NamedLeader> out;
  LeaderParams s;
  s.kind = LeaderKind::kSturn;
  s.amplitude = 0.6;
  s.period = 40.0;
  out.push_back({"sturn_paper", s});
  LeaderParams sn = s;
  sn.amplitude = -0.9;
  sn.chi0 = 0.7;
  sn.period = 25.0;
  out.push_back({"sturn_negative", sn});
  LeaderParams t;
  t.kind = LeaderKind::kTurn;
  t.turn_rate = 0.05;
  out.push_back({"turn_level", t});
  LeaderParams h = t;
  h.turn_rate = -0.2;
  h.gamma0 = 0.3;
  h.chi0 = -1.0;
  out.push_back({"turn_helix", h});
  return out;
}

/// |a - b| <= 1e-6 |a|, with |a| bounded away from zero by 1e-9 (a central difference cannot
/// resolve a relative error at a value that is itself at rounding level).
void ExpectRelative(const Vec3& analytic, const Vec3& numeric, const std::string& what) {
  const double scale = std::max(analytic.norm(), 1e-9);
  EXPECT_LE((analytic - numeric).norm(), 1e-6 * scale)
      << what << ": analytic " << analytic.transpose() << ", difference " << numeric.transpose();
}

TEST(CoreFeedForward, InertialTermIsTheDerivativeOfTheRingCentre) {
  RingParams ring;  // c^L = (-10, 0, 0), inertial
  RingParams offset = ring;
  offset.center = Vec3(-12.0, 4.0, -3.0);  // every component of c^L moves
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> time(0.0, 200.0);
  const double h = 1e-4;
  for (const NamedLeader& nl : TurningLeaders()) {
    const LeaderModel leader(nl.params);
    ASSERT_TRUE(leader.Rotates()) << nl.name;
    for (const RingParams* r : {&ring, &offset}) {
      for (int i = 0; i < 100; ++i) {
        const double t = time(rng);
        const LeaderState l = leader.Eval(t);
        const Vec3 analytic = RingFeedForward(*r, l.R, l.omega, Vec3(1e3, -2e3, 5e2));
        const Vec3 numeric =
            (leader.Eval(t + h).R * r->center - leader.Eval(t - h).R * r->center) / (2.0 * h);
        ExpectRelative(analytic, numeric, nl.name + " t=" + std::to_string(t));
      }
    }
  }
}

TEST(CoreFeedForward, LeaderFrameTermIsTheVelocityOfTheFramePoint) {
  // q = R^T p_d - c^L is constant for p_d(t) = R(t) R(t0)^T p_d(t0): the leader-frame term is
  // that point's velocity at t0, dR/dt R^T p_d.
  RingParams ring;
  ring.frame = RingFrame::kLeader;
  std::mt19937_64 rng(61);
  std::uniform_real_distribution<double> time(0.0, 200.0), coord(-60.0, 60.0);
  const double h = 1e-4;
  for (const NamedLeader& nl : TurningLeaders()) {
    const LeaderModel leader(nl.params);
    for (int i = 0; i < 100; ++i) {
      const double t = time(rng);
      const Vec3 p_d(coord(rng), coord(rng), coord(rng));
      const LeaderState l = leader.Eval(t);
      const Vec3 analytic = RingFeedForward(ring, l.R, l.omega, p_d);
      const Vec3 body = l.R.transpose() * p_d;
      const Vec3 numeric = (leader.Eval(t + h).R * body - leader.Eval(t - h).R * body) / (2.0 * h);
      ExpectRelative(analytic, numeric, nl.name + " t=" + std::to_string(t));
    }
  }
}

/// max |rho - Rr| over t in [t0, T], rho = |(q_y, q_z)|, and the series' min/mean/max of the
/// full ring error over the same window.
struct Radial {
  double max_radial = 0.0;
  double err_min = 1e300, err_max = 0.0, err_mean = 0.0;
  SimStatus status;
};

Radial RadialError(const PaperCase& c, double t0) {
  Radial r;
  double sum = 0.0;
  long n = 0;
  const double Rr = c.plant.ring.radius;
  r.status = Simulate(c.plant, c.gains, [&](const Sample& s) {
    if (s.t < t0 - 1e-9) return;
    const Vec3& q = s.out.ring.q;
    const double rho = std::sqrt(q.y() * q.y() + q.z() * q.z());
    r.max_radial = std::max(r.max_radial, std::fabs(rho - Rr));
    r.err_min = std::min(r.err_min, s.ring_error);
    r.err_max = std::max(r.err_max, s.ring_error);
    sum += s.ring_error;
    ++n;
  });
  r.err_mean = sum / static_cast<double>(n);
  return r;
}

TEST(CoreFeedForward, PaperSturnHoldsTheRingWithTheTerm) {
  for (RingFrame frame : {RingFrame::kInertial, RingFrame::kLeader}) {
    const char* name = frame == RingFrame::kInertial ? "inertial" : "leader";
    PaperCase off = PaperSturn();
    off.plant.ring.frame = frame;
    PaperCase on = off;
    on.plant.reference.feedforward = true;
    ASSERT_TRUE(UsesFeedForward(on.plant));
    const Radial a = RadialError(off, 40.0), b = RadialError(on, 40.0);
    ASSERT_FALSE(a.status.diverged());
    ASSERT_FALSE(b.status.diverged());
    std::printf("paper_sturn, %s frame, t in [40, 120] s: max |rho - Rr| %.6g m without the "
                "feed-forward, %.6g m with it; ring error min/mean/max %.4f/%.4f/%.4f m "
                "without, %.4f/%.4f/%.4f m with\n",
                name, a.max_radial, b.max_radial, a.err_min, a.err_mean, a.err_max, b.err_min,
                b.err_mean, b.err_max);
    EXPECT_GE(a.max_radial, 0.5) << name;
    EXPECT_LE(b.max_radial, 0.01) << name;
  }
  // The last period of the paper's run (t in [80, 120] s), as the README states it.
  const Radial last = RadialError(PaperSturn(), 80.0);
  std::printf("paper_sturn, last period: ring error min %.4f, mean %.4f, max %.4f m\n",
              last.err_min, last.err_mean, last.err_max);
  EXPECT_LT(last.err_min, 0.5);
  EXPECT_GT(last.err_max, 1.0);
}

/// Every double of every sample (state, outputs, ring error), in order.
std::vector<double> RawSeries(const Plant& plant, const Gains& gains, SimStatus* status) {
  std::vector<double> raw;
  auto put = [&raw](const Vec3& v) { raw.insert(raw.end(), v.data(), v.data() + 3); };
  *status = Simulate(plant, gains, [&](const Sample& s) {
    put(s.x.p), put(s.x.v), put(s.x.xi), put(s.x.x1), put(s.x.x2);
    put(s.out.vref), put(s.out.s), put(s.out.ud), put(s.out.u), put(s.out.ring.q);
    raw.push_back(s.out.ring.f1);
    raw.push_back(s.out.ring.f2);
    raw.push_back(s.ring_error);
  });
  return raw;
}

TEST(CoreFeedForward, BitIdenticalWhenTheLeaderFrameDoesNotTurn) {
  std::vector<std::pair<std::string, Plant>> plants;
  const PaperCase base = PaperCase2Damped();
  plants.push_back({"straight", base.plant});
  LeaderParams climb = base.plant.leader.params();
  climb.gamma0 = 0.3;
  climb.chi0 = -2.0;
  Plant p = base.plant;
  p.leader = LeaderModel(climb);
  plants.push_back({"straight_climb", p});
  LeaderParams still_turn = base.plant.leader.params();
  still_turn.kind = LeaderKind::kTurn;
  still_turn.turn_rate = 0.0;
  p.leader = LeaderModel(still_turn);
  plants.push_back({"turn_rate_0", p});
  LeaderParams flat_sturn = base.plant.leader.params();
  flat_sturn.kind = LeaderKind::kSturn;
  flat_sturn.amplitude = 0.0;
  p.leader = LeaderModel(flat_sturn);
  plants.push_back({"sturn_amplitude_0", p});
  for (auto& [name, plant] : plants) {
    for (RingFrame frame : {RingFrame::kInertial, RingFrame::kLeader}) {
      SCOPED_TRACE(name + (frame == RingFrame::kInertial ? " inertial" : " leader"));
      Plant off = plant, on = plant;
      off.ring.frame = on.ring.frame = frame;
      on.reference.feedforward = true;
      EXPECT_FALSE(UsesFeedForward(on));
      SimStatus sa, sb;
      const std::vector<double> a = RawSeries(off, base.gains, &sa);
      const std::vector<double> b = RawSeries(on, base.gains, &sb);
      ASSERT_EQ(a.size(), b.size());
      ASSERT_GT(a.size(), 1000u);
      EXPECT_EQ(sa.termination, sb.termination);
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
    }
  }
  // And the switch does change a turning leader's run.
  PaperCase on = PaperSturn();
  on.plant.reference.feedforward = true;
  SimStatus sa, sb;
  const std::vector<double> a = RawSeries(PaperSturn().plant, on.gains, &sa);
  const std::vector<double> b = RawSeries(on.plant, on.gains, &sb);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NE(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(CoreFeedForward, TermEntersVrefAndItsInitialValueOnly) {
  for (RingFrame frame : {RingFrame::kInertial, RingFrame::kLeader}) {
    PaperCase off = PaperSturn();
    off.plant.ring.frame = frame;
    off.gains.vref_max = 3.0;  // the cap applies to (11) alone, before the term
    PaperCase on = off;
    on.plant.reference.feedforward = true;
    const LeaderState l0 = on.plant.leader.Eval(0.0);
    const Vec3 p_d0 = on.plant.follower.position - l0.p;
    const Vec3 term0 = RingFeedForward(on.plant.ring, l0.R, l0.omega, p_d0);
    ASSERT_GT(term0.norm(), 0.5);  // A (2 pi / P) |c^L| = 0.94 m/s at t = 0, inertial
    const State x_off = InitialState(off.plant, off.gains);
    const State x_on = InitialState(on.plant, on.gains);
    EXPECT_LE((x_on.x1 - (x_off.x1 + term0)).norm(), 1e-14);
    EXPECT_EQ(x_on.p, x_off.p);
    EXPECT_EQ(x_on.v, x_off.v);

    // At a state away from the ring and a time in the weave: v_ref and s shift by the term,
    // the designed control by the changed s and the filter's dx2 only.
    State x = x_off;
    x.p += Vec3(3.0, -2.0, 4.0);
    x.x2 = Vec3(0.1, -0.2, 0.3);
    x.xi = Vec3(0.01, 0.02, -0.03);
    const Exogenous ex = EvalExogenous(on.plant, 7.3);
    State d_off, d_on;
    Outputs o_off, o_on;
    Derivatives(off.plant, off.gains, ex, x, &d_off, &o_off, /*feedforward=*/false);
    Derivatives(on.plant, on.gains, ex, x, &d_on, &o_on, /*feedforward=*/true);
    const Vec3 term = RingFeedForward(on.plant.ring, ex.leader.R, ex.leader.omega, x.p - ex.leader.p);
    EXPECT_GT(term.norm(), 0.1);
    EXPECT_LE((o_on.vref - (o_off.vref + term)).norm(), 1e-12);
    EXPECT_LE(o_off.vref.norm(), 3.0 + 1e-12);
    EXPECT_GT(o_on.vref.norm(), 3.0);  // the term is not capped
    EXPECT_LE((o_on.s - (o_off.s - term)).norm(), 1e-12);
    EXPECT_EQ(o_on.ring.q, o_off.ring.q);
    EXPECT_EQ(d_on.p, d_off.p);
    EXPECT_EQ(d_on.x1, d_off.x1);
    // Derivatives() without the feedforward argument is the paper's loop.
    State d_default;
    Outputs o_default;
    Derivatives(on.plant, on.gains, ex, x, &d_default, &o_default);
    EXPECT_EQ(o_default.vref, o_off.vref);
  }
}

}  // namespace
}  // namespace ringtune
