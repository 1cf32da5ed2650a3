// model.h's dynamics: the kernel (core/kernel_model.h, core/kernel_exogenous.h) at width 1.
#include "ringtune/core/model.h"

#include "core/kernel_exogenous.h"
#include "core/kernel_model.h"
#include "core/lane_setup.h"

namespace ringtune {

Vec3 Disturbance::Eval(double t) const {
  lane::LaneConst<double> c{};
  for (int i = 0; i < 3; ++i) {
    c.w_const[i] = constant[i];
    c.gust_amp[i] = gust_amplitude[i];
    c.gust_w[i] = (2.0 * M_PI) * gust_frequency[i];
    c.gust_phase[i] = gust_phase[i];
    c.gust[i] = HasGust() && gust_amplitude[i] != 0.0;
    c.all_gust[i] = c.gust[i];
    c.any_gust = c.any_gust || c.gust[i];
  }
  double w[3];
  lane::EvalWind<double>(c, t, w);
  return internal::ToVec3(w);
}

Exogenous EvalExogenous(const Plant& plant, double t) {
  return Exogenous{plant.leader.Eval(t), plant.disturbance.Eval(t)};
}

void Derivatives(const Plant& plant, const Gains& g, const Exogenous& ex, const State& x,
                 State* dx, Outputs* out, bool feedforward) {
  LaneScenario lane;
  internal::FillLaneForcing(plant, &lane);
  lane.feedforward = feedforward;
  const LaneScenario* ptr = &lane;
  lane::LaneConst<double> c{};
  lane::BuildConst<double>(&ptr, 1, &c);
  c.all_straight = false;  // R c^L from ex.leader.R, whatever the leader's kind
  GroupShared s;
  internal::FillShared(plant, g, &s);
  using internal::ToArray;
  using internal::ToVec3;
  lane::LeaderLanes<double> l;
  ToArray(ex.leader.p, l.p);
  ToArray(ex.leader.v, l.v);
  ToArray(ex.leader.a, l.a);
  ToArray(ex.leader.R, l.R);
  l.wz = ex.leader.omega[2];
  l.chi = ex.leader.chi;
  double w[3], xs[15], d[15];
  ToArray(ex.w, w);
  ToArray(x, xs);
  lane::SampleLanes<double> o;
  lane::LaneDerivatives<double, true, true>(s, c, l, w, xs, d, &o);
  *dx = internal::ToState(d);
  out->ring.q = ToVec3(o.q);
  out->ring.f1 = o.f1;
  out->ring.f2 = o.f2;
  out->vref = ToVec3(o.vref);
  out->s = ToVec3(o.s);
  out->ud = ToVec3(o.ud);
  out->u = ToVec3(o.u);
}

Vec3 ReferenceAt(const Plant& plant, const Gains& g, const LeaderState& l, const Vec3& p_f,
                 RingResidual* residual) {
  // v_ref does not depend on v, xi, x1, x2 or the disturbance: the loop's own v_ref at p_f.
  State x;
  x.p = p_f;
  State dx;
  Outputs out;
  Derivatives(plant, g, Exogenous{l, Vec3::Zero()}, x, &dx, &out, UsesFeedForward(plant));
  *residual = out.ring;
  return out.vref;
}

}  // namespace ringtune
