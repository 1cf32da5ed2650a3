// The config's section visitors of the simulated model: leader, follower, ring, reference,
// controller, filter, disturbance, sim, gains and metrics, and the names and rules of the gains.
// Included through sections.h. Private to ringtune::config.
#pragma once

#include <string>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"

namespace ringtune {

// Each key's unit and meaning are the KeyDoc next to it (the config reference, docs/config.md,
// is generated from them); the symbols are those of docs/model.md.

/// The unit and meaning of gain i (mu1, mu2, k, k2, k3, vref_max): model.md's (11) and (20).
inline KeyDoc GainDoc(int i) {
  switch (i) {
    case 0:
      return {"", "mu1, the reference's regularisation: v_ref = -(mu1 I + mu2 J^T J)^-1 J^T f"};
    case 1: return {"", "mu2, the reference's damping (0: the gradient reference)"};
    case 2: return {"1/s", "k, the anti-windup decay"};
    case 3: return {"1/s", "k2, the linear sliding gain"};
    case 4: return {"m/s²", "k3, the switching gain"};
    default: return {"m/s", "vref_max, the norm cap on v_ref; null: none"};
  }
}

inline KeyDoc GammaDoc() {
  return {"rad",
          "gamma(0), the flight-path angle; with the paper's Ry a positive gamma points e1 down",
          "kind `straight` or `turn` (kind `sturn` flies level: 0 only)"};
}

template <class A>
void VisitLeader(A* a, LeaderParams* p) {
  a->Enum("kind", &p->kind,
          {{"straight", LeaderKind::kStraight},
           {"sturn", LeaderKind::kSturn},
           {"turn", LeaderKind::kTurn}},
          {"", "the leader's path: straight and level (or climbing at gamma0), an S-turn of "
               "course chi(t) = chi0 + A sin(2πt/P), or a turn chi(t) = chi0 + ω t"});
  a->Vector3("position", &p->position, Rule::Any(), {"m", "p_l(0), inertial frame, z up"});
  a->Number("speed", &p->speed, Rule::NonNegative(), {"m/s", "V, the leader's airspeed"});
  a->Number("chi0", &p->chi0, Rule::Closed(-2 * M_PI, 2 * M_PI),
            {"rad", "chi(0), the initial course"});
  // Kind-specific fields are only accepted for their kind, so a misplaced one is reported.
  if constexpr (A::kReading) {
    const std::string kind = LeaderKindName(p->kind);
    auto only = [&](const char* key, LeaderKind k) {
      if (p->kind != k && a->Has(key)) {
        a->Fail(key, std::string("applies to leader kind ") + LeaderKindName(k) +
                         " only, not to " + kind);
      }
    };
    only("amplitude", LeaderKind::kSturn);
    only("period", LeaderKind::kSturn);
    only("turn_rate", LeaderKind::kTurn);
    if (p->kind == LeaderKind::kSturn && a->Has("gamma0")) {
      // gamma0 = 0 is what an S-turn flies anyway, so `--set leader.kind=sturn` works on a
      // config that writes "gamma0": 0 for its straight leader.
      double gamma0 = 0.0;
      a->Number("gamma0", &gamma0, Rule::Closed(-1.5, 1.5), GammaDoc());
      if (gamma0 != 0.0) {
        a->Fail("gamma0", "does not apply to leader kind sturn (it flies level, gamma = 0)");
      }
    }
  }
  // The schema and the reference describe every kind's keys (their values' defaults); the
  // schema states the rules above where the object gives its own kind.
  if constexpr (A::kSchema) {
    a->OnlyWhen("amplitude", "kind", "sturn");
    a->OnlyWhen("period", "kind", "sturn");
    a->OnlyWhen("turn_rate", "kind", "turn");
    a->ConstWhen("gamma0", "kind", "sturn", 0);
  }
  constexpr bool all = A::kSchema;
  if (all || p->kind != LeaderKind::kSturn) {
    a->Number("gamma0", &p->gamma0, Rule::Closed(-1.5, 1.5), GammaDoc());
  }
  if (all || p->kind == LeaderKind::kSturn) {
    a->Number("amplitude", &p->amplitude, Rule::Closed(-M_PI, M_PI),
              {"rad", "A, the S-turn's course amplitude", "kind `sturn` only"});
    a->Number("period", &p->period, Rule::Positive(),
              {"s", "P, the S-turn's period", "kind `sturn` only"});
  }
  if (all || p->kind == LeaderKind::kTurn) {
    a->Number("turn_rate", &p->turn_rate, Rule::Closed(-10, 10),
              {"rad/s", "ω, the turn's course rate (a helix if gamma0 ≠ 0)", "kind `turn` only"});
  }
}

template <class A>
void VisitFollower(A* a, FollowerSpec* f) {
  if constexpr (A::kReading) {
    // Exactly one of position / offset; the default is the paper's position.
    const bool pos = a->Has("position"), off = a->Has("offset");
    if (off) f->has_position = false, f->has_offset = true;
    if (pos) f->has_position = true, f->has_offset = false;
  }
  a->Exclusive("position", "offset", "give either position or offset, not both");
  if (A::kSchema || f->has_position) {
    a->Vector3("position", &f->position, Rule::Any(),
               {"m", "p_f(0), inertial frame", "give this or `offset`, not both"});
  }
  if (A::kSchema || f->has_offset) {
    a->Vector3("offset", &f->offset, Rule::Any(),
               {"m", "p_f(0) − p_l(0), in the leader frame", "give this or `position`, not both",
                "— (`position` is given)"});
  }
  a->Number("speed", &f->speed, Rule::NonNegative(),
            {"m/s", "|v_f(0)|, along the leader's heading"});
  a->Number("heading_error", &f->heading_error, Rule::Closed(-M_PI, M_PI),
            {"rad", "added to the leader's chi(0)"});
  a->Number("climb_error", &f->climb_error, Rule::Closed(-1.5, 1.5),
            {"rad", "added to the leader's gamma(0)"});
}

template <class A>
void VisitRing(A* a, RingParams* r) {
  a->Number("radius", &r->radius, Rule::Positive(), {"m", "Rr, the ring's radius"});
  a->Vector3("center", &r->center, Rule::Any(),
             {"m", "c^L, the ring's centre in the leader frame"});
  a->Enum("frame", &r->frame, {{"inertial", RingFrame::kInertial}, {"leader", RingFrame::kLeader}},
          {"", "`inertial`: q = p_d − R c^L (the paper); `leader`: q = R^T p_d − c^L"});
}

template <class A>
void VisitReference(A* a, ReferenceParams* r) {
  a->Bool("feedforward", &r->feedforward,
          {"", "true adds the ring's own motion to v_ref (beyond the paper, model.md); false is "
               "the paper's (11)"});
}

template <class A>
void VisitController(A* a, ControllerParams* c) {
  a->Vector3("ubar", &c->ubar, Rule::Positive(),
             {"m/s²", "ubar, the per-axis acceleration limits"});
  a->Enum("switching", &c->switching, {{"tanh", Switching::kTanh}, {"sign", Switching::kSign}},
          {"", "sw(s) of the switching term: tanh(beta s) or sign(s)"});
  a->Number("beta", &c->beta, Rule::Positive(), {"s/m", "beta, the slope of tanh(beta s)"});
}

template <class A>
void VisitFilter(A* a, FilterParams* f) {
  a->Number("wn", &f->wn, Rule::Positive(),
            {"rad/s", "wn, the command filter's natural frequency"});
  a->Number("zeta", &f->zeta, Rule::Positive(), {"", "zeta, the command filter's damping ratio"});
  a->Number("magnitude_limit", &f->magnitude_limit, Rule::PositiveOrNone(),
            {"m/s", "S_M, the magnitude limit of v_ref in the filter; null: off"});
  a->Number("rate_limit", &f->rate_limit, Rule::PositiveOrNone(),
            {"m/s²", "S_R, the filter's rate limit; null: off"});
}

template <class A>
void VisitDisturbance(A* a, Disturbance* d) {
  a->Vector3("constant", &d->constant, Rule::Any(),
             {"m/s²", "a constant disturbance acceleration (steady wind)"});
  a->Vector3("gust_amplitude", &d->gust_amplitude, Rule::NonNegative(),
             {"m/s²", "a_i of the gusts w_i(t) += a_i sin(2π f_i t + φ_i)"});
  a->Vector3("gust_frequency", &d->gust_frequency, Rule::NonNegative(),
             {"Hz", "f_i of the gusts"});
  a->Vector3("gust_phase", &d->gust_phase, Rule::Any(), {"rad", "φ_i of the gusts"});
}

template <class A>
void VisitSim(A* a, SimSettings* s) {
  a->Number("dt", &s->dt, Rule::Positive(), {"s", "the RK4 step", "<= `sim.T`"});
  a->Number("T", &s->T, Rule::Positive(),
            {"s", "the horizon", "a whole multiple of `sim.dt`, at most 1e8 steps"});
  a->Number("max_distance", &s->max_distance, Rule::Positive(),
            {"m", "divergence: |p_f − p_l| beyond this stops the run"});
  a->Number("max_speed", &s->max_speed, Rule::Positive(),
            {"m/s", "divergence: |v_f − v_l| beyond this stops the run"});
  a->Number("max_internal", &s->max_internal, Rule::Positive(),
            {"", "divergence: any |xi_i|, |x1_i|, |x2_i| beyond this stops the run"});
}

template <class A>
void VisitGains(A* a, Gains* g) {
  a->Number("mu1", &g->mu1, Rule::Positive(), GainDoc(0));
  a->Number("mu2", &g->mu2, Rule::NonNegative(), GainDoc(1));
  a->Number("k", &g->k, Rule::Positive(), GainDoc(2));
  a->Number("k2", &g->k2, Rule::Positive(), GainDoc(3));
  a->Number("k3", &g->k3, Rule::NonNegative(), GainDoc(4));
  a->Number("vref_max", &g->vref_max, Rule::PositiveOrNone(), GainDoc(5));
}

template <class A>
void VisitMetrics(A* a, MetricsSpec* m) {
  a->Number("settle_tol", &m->settle_tol, Rule::PositiveOrNone(),
            {"m", "tol, the settling band of the ring error e; null: 0.05 Rr"});
}

inline const char* GainNameImpl(int i) {
  static const char* const kNames[kNumGains] = {"mu1", "mu2", "k", "k2", "k3", "vref_max"};
  return kNames[i];
}

/// The rule of gain i, as in VisitGains (a fixed gain obeys it too).
inline Rule GainRule(int i) {
  switch (i) {
    case 1: case 4: return Rule::NonNegative();  // mu2, k3
    case 5: return Rule::PositiveOrNone();       // vref_max
    default: return Rule::Positive();            // mu1, k, k2
  }
}

}  // namespace ringtune
