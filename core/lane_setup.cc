#include "core/lane_setup.h"

#include <cmath>
#include <cstring>
#include <limits>

namespace ringtune {
namespace internal {

void ToArray(const State& x, double* a) {
  ToArray(x.p, a);
  ToArray(x.v, a + 3);
  ToArray(x.xi, a + 6);
  ToArray(x.x1, a + 9);
  ToArray(x.x2, a + 12);
}

State ToState(const double* a) {
  State x;
  x.p = ToVec3(a), x.v = ToVec3(a + 3), x.xi = ToVec3(a + 6), x.x1 = ToVec3(a + 9);
  x.x2 = ToVec3(a + 12);
  return x;
}

void ToArray(const Mat3& R, double* a) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a[3 * r + c] = R(r, c);
}

Mat3 ToMat3(const double* a) {
  Mat3 R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = a[3 * r + c];
  return R;
}

void FillLaneLeader(const LeaderModel& lm, LaneScenario* l) {
  const LeaderParams& lp = lm.params();
  l->kind = lp.kind == LeaderKind::kStraight ? 0 : (lp.kind == LeaderKind::kSturn ? 1 : 2);
  ToArray(lp.position, l->pos);
  ToArray(lm.velocity0(), l->v0);
  ToArray(lm.rotation0(), l->R0);
  l->speed = lp.speed;
  l->chi0 = lp.chi0;
  l->cg0 = lm.cos_gamma0();
  l->sg0 = lm.sin_gamma0();
  l->cc0 = lm.cos_chi0();
  l->sc0 = lm.sin_chi0();
  l->turn_rate = lp.turn_rate;
  l->amplitude = lp.amplitude;
  l->sturn_w = 2.0 * M_PI / lp.period;
  l->terms = lp.kind == LeaderKind::kSturn ? lm.terms() : 0;
  l->bessel0 = lm.bessel()[0];
  for (int n = 0; n < kLaneMaxTerms; ++n) l->series[n] = lm.series()[n];
}

void FillLaneForcing(const Plant& p, LaneScenario* l) {
  FillLaneLeader(p.leader, l);
  for (int i = 0; i < 3; ++i) {
    l->center[i] = p.ring.center[i];
    l->ubar[i] = p.controller.ubar[i];
    l->w_const[i] = p.disturbance.constant[i];
    l->gust_amp[i] = p.disturbance.gust_amplitude[i];
    l->gust_freq[i] = p.disturbance.gust_frequency[i];
    l->gust_phase[i] = p.disturbance.gust_phase[i];
    l->gust[i] = p.disturbance.HasGust() && p.disturbance.gust_amplitude[i] != 0.0;
  }
  l->feedforward = UsesFeedForward(p);
  l->radius = p.ring.radius;
}

void FillLane(const Plant& p, const Gains& gains, LaneScenario* l) {
  FillLaneForcing(p, l);
  const State x0 = InitialState(p, gains);
  ToArray(x0, l->x0);
  l->initial_termination = static_cast<int>(CheckState(p.sim, p.leader.Eval(0.0), x0));
}

void FillShared(const Plant& p, const Gains& g, GroupShared* s) {
  s->leader_frame = p.ring.frame == RingFrame::kLeader;
  s->sign_switching = p.controller.switching == Switching::kSign;
  s->beta = p.controller.beta;
  s->wn = p.filter.wn;
  s->zeta = p.filter.zeta;
  s->magnitude_limit = p.filter.magnitude_limit;
  s->rate_limit = p.filter.rate_limit;
  s->limits = !(p.filter.magnitude_limit == kInf && p.filter.rate_limit == kInf);
  s->mu1 = g.mu1;
  s->mu2 = g.mu2;
  s->k = g.k;
  s->k2 = g.k2;
  s->k3 = g.k3;
  s->vref_max = g.vref_max;
  s->cap = g.vref_max < kInf;
  s->dt = p.sim.dt;
  s->steps = p.sim.Steps();
  s->max_distance = p.sim.max_distance;
  s->max_speed = p.sim.max_speed;
  s->max_internal = p.sim.max_internal;
  // The cheap divergence test of every step: every |xi_i|, |x1_i|, |x2_i| <= max_internal
  // (false for NaN and inf), and the squared distance and speed at most (1 - 16 eps) times the
  // squared bounds. Finite squares imply finite p and v, and the margin covers the rounding of
  // the bound's square and of the sum of squares in any order, so norm() <= bound follows (sqrt
  // rounds monotonically, and the bound is a double). Only used with finite bounds whose squares
  // are normal numbers; where it fails, CheckState() decides, so the outcome is always exactly
  // CheckState()'s.
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  constexpr double kMinNormal = std::numeric_limits<double>::min();
  s->fast_distance2 = p.sim.max_distance * p.sim.max_distance * (1.0 - 16.0 * kEps);
  s->fast_speed2 = p.sim.max_speed * p.sim.max_speed * (1.0 - 16.0 * kEps);
  s->fast_usable = std::isfinite(p.sim.max_internal) && std::isfinite(s->fast_distance2) &&
                   std::isfinite(s->fast_speed2) && s->fast_distance2 >= kMinNormal &&
                   s->fast_speed2 >= kMinNormal;
}

bool SameShared(const Plant& a, const Plant& b) {
  auto same = [](double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; };
  return a.ring.frame == b.ring.frame && a.controller.switching == b.controller.switching &&
         same(a.controller.beta, b.controller.beta) && same(a.filter.wn, b.filter.wn) &&
         same(a.filter.zeta, b.filter.zeta) &&
         same(a.filter.magnitude_limit, b.filter.magnitude_limit) &&
         same(a.filter.rate_limit, b.filter.rate_limit) && same(a.sim.dt, b.sim.dt) &&
         same(a.sim.T, b.sim.T) && same(a.sim.max_distance, b.sim.max_distance) &&
         same(a.sim.max_speed, b.sim.max_speed) && same(a.sim.max_internal, b.sim.max_internal);
}

int CheckLane(const GroupShared& s, const double* x, const double* lp, const double* lv) {
  SimSettings sim;
  sim.max_distance = s.max_distance;
  sim.max_speed = s.max_speed;
  sim.max_internal = s.max_internal;
  LeaderState l;
  l.p = ToVec3(lp);
  l.v = ToVec3(lv);
  return static_cast<int>(CheckState(sim, l, ToState(x)));
}

}  // namespace internal
}  // namespace ringtune
