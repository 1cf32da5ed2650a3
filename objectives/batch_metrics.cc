#include "ringtune/objectives/batch_metrics.h"

#include <cmath>
#include <cstring>

#include "objectives/batch_group.h"
#include "ringtune/core/simulate.h"

namespace ringtune {
namespace {

bool CpuHasAvx2() {
#if defined(RINGTUNE_X86_LANES)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

bool CpuHasAvx512() {
#if defined(RINGTUNE_X86_LANES)
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#else
  return false;
#endif
}

/// CheckState() on one lane's plain state.
int CheckLane(const GroupShared& s, const double* x, const double* lp, const double* lv) {
  SimSettings sim;
  sim.max_distance = s.max_distance;
  sim.max_speed = s.max_speed;
  sim.max_internal = s.max_internal;
  State st;
  for (int i = 0; i < 3; ++i) {
    st.p[i] = x[i];
    st.v[i] = x[3 + i];
    st.xi[i] = x[6 + i];
    st.x1[i] = x[9 + i];
    st.x2[i] = x[12 + i];
  }
  LeaderState l;
  l.p = Vec3(lp[0], lp[1], lp[2]);
  l.v = Vec3(lv[0], lv[1], lv[2]);
  return static_cast<int>(CheckState(sim, l, st));
}

/// The parts of a lane the forcing (leader, wind) and the ring depend on; not the gains.
void FillLaneForcing(const Plant& p, LaneScenario* l) {
  const LeaderModel& lm = p.leader;
  const LeaderParams& lp = lm.params();
  l->kind = lp.kind == LeaderKind::kStraight ? 0 : (lp.kind == LeaderKind::kSturn ? 1 : 2);
  for (int i = 0; i < 3; ++i) {
    l->pos[i] = lp.position[i];
    l->v0[i] = lm.velocity0()[i];
    l->center[i] = p.ring.center[i];
    l->ubar[i] = p.controller.ubar[i];
    l->w_const[i] = p.disturbance.constant[i];
    l->gust_amp[i] = p.disturbance.gust_amplitude[i];
    l->gust_freq[i] = p.disturbance.gust_frequency[i];
    l->gust_phase[i] = p.disturbance.gust_phase[i];
    l->gust[i] = p.disturbance.HasGust() && p.disturbance.gust_amplitude[i] != 0.0;
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) l->R0[3 * r + c] = lm.rotation0()(r, c);
  l->speed = lp.speed;
  l->chi0 = lp.chi0;
  l->cg0 = lm.cos_gamma0();
  l->sg0 = lm.sin_gamma0();
  l->cc0 = lm.cos_chi0();
  l->sc0 = lm.sin_chi0();
  l->turn_rate = lp.turn_rate;
  l->amplitude = lp.amplitude;
  l->sturn_w = 2.0 * M_PI / lp.period;  // LeaderModel::Eval()'s w
  l->terms = lp.kind == LeaderKind::kSturn ? lm.terms() : 0;
  l->bessel0 = lm.bessel()[0];
  for (int n = 0; n < kLaneMaxTerms; ++n) l->series[n] = lm.series()[n];
  l->feedforward = UsesFeedForward(p);
  l->radius = p.ring.radius;
}

void FillLane(const Plant& p, const MetricSettings& ms, const Gains& gains, LaneScenario* l) {
  FillLaneForcing(p, l);
  const State x0 = InitialState(p, gains);
  for (int i = 0; i < 3; ++i) {
    l->x0[i] = x0.p[i];
    l->x0[3 + i] = x0.v[i];
    l->x0[6 + i] = x0.xi[i];
    l->x0[9 + i] = x0.x1[i];
    l->x0[12 + i] = x0.x2[i];
  }
  l->initial_termination = static_cast<int>(CheckState(p.sim, p.leader.Eval(0.0), x0));
  l->tol = ms.tol;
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
  const StateBoundsFastCheck fc(p.sim);
  s->fast_distance2 = fc.distance2;
  s->fast_speed2 = fc.speed2;
  s->fast_usable = fc.usable;
}

/// Whether two plants agree on everything a group shares (compared as bits, NaN included).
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

/// The forcing table's size of one group (at the scalar width: of its lanes one after another).
size_t GroupForcingSize(SimdWidth w, const GroupShared& s, const LaneScenario* const* lanes,
                        int count) {
  switch (w) {
#if defined(RINGTUNE_X86_LANES)
    case SimdWidth::kAvx2:
      return internal::ForcingSizeAvx2(s, lanes, count);
    case SimdWidth::kAvx512:
      return internal::ForcingSizeAvx512(s, lanes, count);
#endif
    default: {
      size_t n = 0;
      for (int j = 0; j < count; ++j) n += internal::ForcingSizeScalar(s, lanes + j, 1);
      return n;
    }
  }
}

void RunGroup(SimdWidth w, const GroupShared& s, const LaneScenario* const* lanes, int count,
              const double* forcing, LaneResult* result) {
  switch (w) {
#if defined(RINGTUNE_X86_LANES)
    case SimdWidth::kAvx2:
      internal::SimulateGroupAvx2(s, lanes, count, &CheckLane, forcing, result);
      return;
    case SimdWidth::kAvx512:
      internal::SimulateGroupAvx512(s, lanes, count, &CheckLane, forcing, result);
      return;
#endif
    default:
      for (int j = 0; j < count; ++j) {
        internal::SimulateGroupScalar(s, lanes + j, 1, &CheckLane, forcing, result + j);
        if (forcing != nullptr) forcing += internal::ForcingSizeScalar(s, lanes + j, 1);
      }
      return;
  }
}

/// Whether every plant agrees with plants[0] on the shared part (else lanes run one by one).
bool Uniform(const Plant* const* plants, int count) {
  for (int j = 1; j < count; ++j)
    if (!SameShared(*plants[0], *plants[j])) return false;
  return true;
}

/// The lanes and the shared part the forcing depends on (the gains do not enter it).
void ForcingLanes(const Plant* const* plants, int count, LaneScenario* lanes,
                  const LaneScenario** ptr, GroupShared* shared) {
  FillShared(*plants[0], Gains{}, shared);
  for (int j = 0; j < count; ++j) {
    FillLaneForcing(*plants[j], &lanes[j]);
    ptr[j] = &lanes[j];
  }
}

}  // namespace

const char* SimdWidthName(SimdWidth w) {
  switch (w) {
    case SimdWidth::kAuto:
      return "auto";
    case SimdWidth::kScalar:
      return "scalar";
    case SimdWidth::kAvx2:
      return "avx2";
    case SimdWidth::kAvx512:
      return "avx512";
  }
  return "?";
}

bool ParseSimdWidth(std::string_view name, SimdWidth* out) {
  for (SimdWidth w : {SimdWidth::kAuto, SimdWidth::kScalar, SimdWidth::kAvx2, SimdWidth::kAvx512}) {
    if (name == SimdWidthName(w)) {
      *out = w;
      return true;
    }
  }
  return false;
}

bool SimdWidthSupported(SimdWidth w) {
  switch (w) {
    case SimdWidth::kAuto:
    case SimdWidth::kScalar:
      return true;
    case SimdWidth::kAvx2:
      return CpuHasAvx2();
    case SimdWidth::kAvx512:
      return CpuHasAvx512();
  }
  return false;
}

SimdWidth ResolveSimdWidth(SimdWidth w) {
  if (w != SimdWidth::kAuto) return w;
  if (CpuHasAvx512()) return SimdWidth::kAvx512;
  if (CpuHasAvx2()) return SimdWidth::kAvx2;
  return SimdWidth::kScalar;
}

int SimdLanes(SimdWidth w) {
  switch (ResolveSimdWidth(w)) {
    case SimdWidth::kAvx2:
      return 4;
    case SimdWidth::kAvx512:
      return 8;
    default:
      return 1;
  }
}

std::string SupportedSimdWidths() {
  std::string s = "scalar";
  if (CpuHasAvx2()) s += ", avx2";
  if (CpuHasAvx512()) s += ", avx512";
  return s;
}

size_t ForcingTableSize(SimdWidth width, const Plant* const* plants, int count) {
  if (count < 1 || !Uniform(plants, count)) return 0;
  LaneScenario lanes[8];
  const LaneScenario* ptr[8];
  GroupShared shared;
  ForcingLanes(plants, count, lanes, ptr, &shared);
  return GroupForcingSize(ResolveSimdWidth(width), shared, ptr, count);
}

void BuildForcingTable(SimdWidth width, const Plant* const* plants, int count, double* out) {
  if (count < 1 || !Uniform(plants, count)) return;
  LaneScenario lanes[8];
  const LaneScenario* ptr[8];
  GroupShared shared;
  ForcingLanes(plants, count, lanes, ptr, &shared);
  switch (ResolveSimdWidth(width)) {
#if defined(RINGTUNE_X86_LANES)
    case SimdWidth::kAvx2:
      internal::BuildForcingAvx2(shared, ptr, count, out);
      return;
    case SimdWidth::kAvx512:
      internal::BuildForcingAvx512(shared, ptr, count, out);
      return;
#endif
    default:
      for (int j = 0; j < count; ++j) {
        internal::BuildForcingScalar(shared, ptr + j, 1, out);
        out += internal::ForcingSizeScalar(shared, ptr + j, 1);
      }
      return;
  }
}

void SimulateMetricsLanes(SimdWidth width, const Plant* const* plants,
                          const MetricSettings* const* settings, int count, const Gains& gains,
                          Metrics* out, const double* forcing) {
  const SimdWidth w = ResolveSimdWidth(width);
  LaneScenario lanes[8];
  const LaneScenario* ptr[8];
  LaneResult result[8];
  GroupShared shared;
  FillShared(*plants[0], gains, &shared);
  bool uniform = true;
  for (int j = 0; j < count; ++j) {
    FillLane(*plants[j], *settings[j], gains, &lanes[j]);
    ptr[j] = &lanes[j];
    uniform = uniform && SameShared(*plants[0], *plants[j]);
  }
  if (uniform) {
    RunGroup(w, shared, ptr, count, forcing, result);
  } else {
    // One lane at a time, each with its own shared part (the same per-lane arithmetic).
    for (int j = 0; j < count; ++j) {
      GroupShared sj;
      FillShared(*plants[j], gains, &sj);
      LaneResult one[8];
      RunGroup(w, sj, ptr + j, 1, nullptr, one);
      result[j] = one[0];
    }
  }
  for (int j = 0; j < count; ++j) out[j] = MetricsAccumulator::FinishLane(*settings[j], result[j]);
}

}  // namespace ringtune
