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
  return Vec3(w[0], w[1], w[2]);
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
  lane::LeaderLanes<double> l;
  for (int i = 0; i < 3; ++i) {
    l.p[i] = ex.leader.p[i];
    l.v[i] = ex.leader.v[i];
    l.a[i] = ex.leader.a[i];
  }
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) l.R[3 * r + col] = ex.leader.R(r, col);
  l.wz = ex.leader.omega[2];
  l.chi = ex.leader.chi;
  const double w[3] = {ex.w[0], ex.w[1], ex.w[2]};
  double xs[15], d[15];
  for (int i = 0; i < 3; ++i) {
    xs[i] = x.p[i];
    xs[3 + i] = x.v[i];
    xs[6 + i] = x.xi[i];
    xs[9 + i] = x.x1[i];
    xs[12 + i] = x.x2[i];
  }
  lane::SampleLanes<double> o;
  lane::LaneDerivatives<double, true, true>(s, c, l, w, xs, d, &o);
  for (int i = 0; i < 3; ++i) {
    dx->p[i] = d[i];
    dx->v[i] = d[3 + i];
    dx->xi[i] = d[6 + i];
    dx->x1[i] = d[9 + i];
    dx->x2[i] = d[12 + i];
  }
  out->ring.q = Vec3(o.q[0], o.q[1], o.q[2]);
  out->ring.f1 = o.f1;
  out->ring.f2 = o.f2;
  out->vref = Vec3(o.vref[0], o.vref[1], o.vref[2]);
  out->s = Vec3(o.s[0], o.s[1], o.s[2]);
  out->ud = Vec3(o.ud[0], o.ud[1], o.ud[2]);
  out->u = Vec3(o.u[0], o.u[1], o.u[2]);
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
