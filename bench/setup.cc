// The benchmark harness's setup (setup.h): the configs and batches it loads, the floors'
// parameters read from ringtune's plants, and the check that the floors compute ringtune's
// trajectories.
#include "bench/setup.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench/floor.h"
#include "ringtune/config/config.h"
#include "ringtune/core/simulate.h"
#include "ringtune/eval/batch.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune_bench {

Setup* g_setup = nullptr;

namespace {

// The Monte Carlo batch: 64 scenarios of the three leader kinds, wind and gusts, T = 60 s.
const char* const kBatchGenerator =
    R"([{"name": "bench", "count": 64, "seed": 2024,
         "follower": {"offset": {"min": [-60, -30, -20], "max": [-20, 30, 20]},
                      "speed": [22, 28], "heading_error": [-0.2, 0.2]},
         "leader": {"kinds": ["straight", "sturn", "turn"], "speed": [25, 35],
                    "chi0": [-3.14, 3.14], "amplitude": [0.3, 0.6], "period": [30, 50],
                    "turn_rate": [-0.06, 0.06]},
         "wind": {"constant": {"min": [-0.5, -0.5, -0.2], "max": [0.5, 0.5, 0.2]},
                  "gust_amplitude": {"min": [0, 0, 0], "max": [0.5, 0.5, 0.2]},
                  "gust_frequency": [0.05, 0.3]}}])";

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "ringtune_bench: setup failed: %s\n", what.c_str());
  std::exit(2);
}

/// The floor's parameters from the case 2 plant; fails unless the plant is exactly the model the
/// floor implements.
FloorParams FloorFromPlant(const ringtune::Plant& p, const ringtune::Gains& g) {
  const ringtune::LeaderParams& l = p.leader.params();
  if (l.kind != ringtune::LeaderKind::kStraight || l.gamma0 != 0.0 || l.chi0 != 0.0)
    Fail("the floor needs a straight leader along e1 (gamma0 = chi0 = 0)");
  if (p.ring.frame != ringtune::RingFrame::kInertial) Fail("the floor needs frame: inertial");
  if (p.controller.switching != ringtune::Switching::kTanh) Fail("the floor needs tanh switching");
  if (std::isfinite(p.filter.magnitude_limit) || std::isfinite(p.filter.rate_limit))
    Fail("the floor has no command-filter limits");
  if (std::isfinite(g.vref_max)) Fail("the floor has no v_ref cap");
  if (p.disturbance.constant.norm() != 0.0 || p.disturbance.HasGust())
    Fail("the floor has no disturbance");
  FloorParams f{};
  for (int i = 0; i < 3; ++i) {
    f.leader_p0[i] = l.position[i];
    f.p0[i] = p.follower.position[i];
    f.v0[i] = p.follower.velocity[i];
    f.center[i] = p.ring.center[i];
    f.ubar[i] = p.controller.ubar[i];
  }
  f.leader_speed = l.speed;
  f.radius = p.ring.radius;
  f.mu1 = g.mu1, f.mu2 = g.mu2, f.k = g.k, f.k2 = g.k2, f.k3 = g.k3;
  f.beta = p.controller.beta;
  f.wn = p.filter.wn, f.zeta = p.filter.zeta;
  f.dt = p.sim.dt;
  f.steps = p.sim.Steps();
  return f;
}

/// The mixed floor's parameters of one plant of paper_tune's batch; fails unless the plant is
/// within the model the mixed floor implements.
FloorMixedParams MixedFloorFromPlant(const ringtune::Plant& p, const ringtune::Gains& g) {
  const ringtune::LeaderModel& lm = p.leader;
  const ringtune::LeaderParams& l = lm.params();
  if (p.ring.frame != ringtune::RingFrame::kInertial) Fail("the mixed floor needs frame: inertial");
  if (p.controller.switching != ringtune::Switching::kTanh) Fail("the mixed floor needs tanh");
  if (std::isfinite(p.filter.magnitude_limit) || std::isfinite(p.filter.rate_limit))
    Fail("the mixed floor has no command-filter limits");
  if (std::isfinite(g.vref_max)) Fail("the mixed floor has no v_ref cap");
  if (ringtune::UsesFeedForward(p)) Fail("the mixed floor has no feed-forward");
  if (lm.terms() > FloorMixedParams::kMaxTerms) Fail("too many Bessel terms");
  FloorMixedParams f{};
  f.kind = l.kind == ringtune::LeaderKind::kStraight ? 0 : (l.kind == ringtune::LeaderKind::kSturn ? 1 : 2);
  for (int i = 0; i < 3; ++i) {
    f.leader_p0[i] = l.position[i];
    f.lv0[i] = lm.velocity0()[i];
    f.center[i] = p.ring.center[i];
    f.ubar[i] = p.controller.ubar[i];
    f.w_const[i] = p.disturbance.constant[i];
    f.gust_amp[i] = p.disturbance.gust_amplitude[i];
    f.gust_freq[i] = p.disturbance.gust_frequency[i];
    f.gust_phase[i] = p.disturbance.gust_phase[i];
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) f.R0[3 * r + c] = lm.rotation0()(r, c);
  f.speed = l.speed;
  f.chi0 = l.chi0;
  f.cg0 = lm.cos_gamma0(), f.sg0 = lm.sin_gamma0();
  f.cc0 = lm.cos_chi0(), f.sc0 = lm.sin_chi0();
  f.turn_rate = l.turn_rate;
  f.amplitude = l.amplitude;
  f.sturn_w = 2.0 * M_PI / l.period;
  f.terms = lm.terms();
  f.bessel0 = lm.bessel()[0];
  for (int n = 0; n < lm.terms(); ++n) f.series[n] = lm.series()[n];
  f.radius = p.ring.radius;
  const ringtune::State x0 = ringtune::InitialState(p, g);
  for (int i = 0; i < 3; ++i) {
    f.x0[i] = x0.p[i], f.x0[3 + i] = x0.v[i], f.x0[6 + i] = x0.xi[i];
    f.x0[9 + i] = x0.x1[i], f.x0[12 + i] = x0.x2[i];
  }
  f.mu1 = g.mu1, f.mu2 = g.mu2, f.k = g.k, f.k2 = g.k2, f.k3 = g.k3;
  f.beta = p.controller.beta;
  f.wn = p.filter.wn, f.zeta = p.filter.zeta;
  f.dt = p.sim.dt;
  f.steps = p.sim.Steps();
  return f;
}

}  // namespace

void BuildSetup(Setup* s) {
  const ringtune::Config config = ringtune::LoadConfig("builtin:paper_case2_damped");
  s->plant = ringtune::MakePlant(config, ringtune::BaseScenario(config));
  s->gains = config.gains;
  s->settle_tol = ringtune::SettleTolerance(config, config.ring.radius);
  s->steps = s->plant.sim.Steps();
  s->floor = FloorFromPlant(s->plant, s->gains);

  // The floor must compute ringtune's trajectory.
  ringtune::Vec3 p_end = ringtune::Vec3::Zero();
  double f1_5 = 0, f2_5 = 0, f1_10 = 0, f2_10 = 0;
  const ringtune::SimStatus st =
      ringtune::Simulate(s->plant, s->gains, [&](const ringtune::Sample& x) {
        p_end = x.x.p;
        if (x.k == 500) f1_5 = x.out.ring.f1, f2_5 = x.out.ring.f2;
        if (x.k == 1000) f1_10 = x.out.ring.f1, f2_10 = x.out.ring.f2;
      });
  if (st.diverged() || st.steps != s->steps) Fail("paper_case2_damped did not complete");
  double p_floor[3];
  FloorSimulate(s->floor, p_floor);
  const ringtune::Vec3 pf(p_floor[0], p_floor[1], p_floor[2]);
  const double rel = (pf - p_end).norm() / p_end.norm();
  std::printf("setup: paper_case2_damped, %ld RK4 steps (dt = %g s, T = %g s)\n", s->steps,
              s->plant.sim.dt, s->plant.sim.T);
  std::printf("setup: ringtune f1, f2 at t = 5 s: %.5g, %.5g; at t = 10 s: %.5g, %.5g "
              "(spec: 153.13, 17.983; 6.5433, 1.0348)\n",
              f1_5, f2_5, f1_10, f2_10);
  std::printf("setup: p_f(T) ringtune = (%.12g, %.12g, %.12g), floor = (%.12g, %.12g, %.12g), "
              "relative difference %.3g (limit 1e-9)\n",
              p_end.x(), p_end.y(), p_end.z(), pf.x(), pf.y(), pf.z(), rel);
  if (!(rel <= 1e-9)) {
    std::fprintf(stderr,
                 "ringtune_bench: the floor's p_f(T) differs from ringtune's by %.3g relative "
                 "(> 1e-9): the floor does not compute the same model; aborting\n",
                 rel);
    std::abort();
  }

  // The Monte Carlo batch.
  const ringtune::Config mc = ringtune::LoadConfig(
      "builtin:paper_case2_damped",
      {"scenarios.include_base=false", std::string("scenarios.generators=") + kBatchGenerator});
  s->batch = std::make_unique<ringtune::Batch>(mc);
  s->batch_gains = mc.gains;
  if (s->batch->size() != kBatchSize) Fail("the batch does not have 64 scenarios");
  int kinds[3] = {0, 0, 0};
  for (size_t i = 0; i < s->batch->size(); ++i)
    ++kinds[static_cast<int>(s->batch->plant(i).leader.params().kind)];
  std::vector<ringtune::Metrics> m(s->batch->size());
  s->batch->Run(s->batch_gains, 1, &m);
  long diverged = 0, settled = 0;
  for (const ringtune::Metrics& x : m) diverged += x.diverged, settled += x.settled;
  std::printf("setup: batch of %zu scenarios (straight %d, sturn %d, turn %d; wind and gusts; "
              "T = %g s): %ld settled, %ld diverged\n",
              s->batch->size(), kinds[0], kinds[1], kinds[2], mc.sim.T, settled, diverged);

  // paper_tune's mixed batch at 64 and 256 scenarios (base + S-turn + Monte Carlo).
  for (int size : {64, 256}) {
    const ringtune::Config pt = ringtune::LoadConfig(
        "builtin:paper_tune", {"scenarios.generators.0.count=" + std::to_string(size - 2)});
    auto b = std::make_unique<ringtune::Batch>(pt);
    if (static_cast<int>(b->size()) != size) Fail("the paper_tune batch has the wrong size");
    s->mixed_gains = pt.gains;
    s->mixed_steps = pt.sim.Steps();
    (size == 64 ? s->mixed64 : s->mixed256) = std::move(b);
  }
  // The mixed floor must compute ringtune's trajectories: p_f(T) of every completed scenario of
  // the 256 against Simulate() (libm's sin, cos and tanh against ringtune's own: the last bits
  // differ, and the closed loop carries the difference to T).
  double worst = 0.0;
  int compared = 0, kinds_m[3] = {0, 0, 0};
  for (size_t i = 0; i < s->mixed256->size(); ++i) {
    const ringtune::Plant& plant = s->mixed256->plant(i);
    s->floor_mixed.push_back(MixedFloorFromPlant(plant, s->mixed_gains));
    ++kinds_m[s->floor_mixed.back().kind];
    ringtune::Vec3 end = ringtune::Vec3::Zero();
    const ringtune::SimStatus st =
        ringtune::Simulate(plant, s->mixed_gains, [&](const ringtune::Sample& x) { end = x.x.p; });
    if (st.diverged()) continue;
    double pf[3];
    FloorMixedSimulate(s->floor_mixed.back(), pf);
    const double rel = (ringtune::Vec3(pf[0], pf[1], pf[2]) - end).norm() / end.norm();
    worst = std::max(worst, rel);
    ++compared;
  }
  std::printf("setup: mixed floor on the 256 (straight %d, sturn %d, turn %d): p_f(T) against "
              "ringtune's on %d completed scenarios, largest relative difference %.3g (limit 1e-6)\n",
              kinds_m[0], kinds_m[1], kinds_m[2], compared, worst);
  if (!(worst <= 1e-6) || compared == 0) {
    std::fprintf(stderr, "ringtune_bench: the mixed floor does not compute ringtune's model "
                         "(relative difference %.3g); aborting\n", worst);
    std::abort();
  }
  std::printf("setup: paper_tune mixed batches of 64 and 256 scenarios, %ld steps each; SIMD "
              "widths on this CPU: %s\n",
              s->mixed_steps, ringtune::SupportedSimdWidths().c_str());
  std::fflush(stdout);
}

}  // namespace ringtune_bench
