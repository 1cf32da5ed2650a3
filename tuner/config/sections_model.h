// The config's section visitors of the simulated model: leader, follower, ring, reference,
// controller, filter, disturbance, sim, gains and metrics, and the names and rules of the gains.
// Included through sections.h. Private to ringtune::config.
#pragma once

#include <string>

#include "ringtune/config/config.h"
#include "tuner/config/config_io.h"

namespace ringtune {

// Units are in the struct definitions (core/model.h, core/leader.h, core/ring.h, config.h).

template <class A>
void VisitLeader(A* a, LeaderParams* p) {
  a->Enum("kind", &p->kind,
          {{"straight", LeaderKind::kStraight},
           {"sturn", LeaderKind::kSturn},
           {"turn", LeaderKind::kTurn}});
  a->Vector3("position", &p->position);
  a->Number("speed", &p->speed, Rule::NonNegative());
  a->Number("chi0", &p->chi0, Rule::Closed(-2 * M_PI, 2 * M_PI));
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
      a->Number("gamma0", &gamma0, Rule::Closed(-1.5, 1.5));
      if (gamma0 != 0.0) {
        a->Fail("gamma0", "does not apply to leader kind sturn (it flies level, gamma = 0)");
      }
    }
  }
  if (p->kind != LeaderKind::kSturn) a->Number("gamma0", &p->gamma0, Rule::Closed(-1.5, 1.5));
  if (p->kind == LeaderKind::kSturn) {
    a->Number("amplitude", &p->amplitude, Rule::Closed(-M_PI, M_PI));
    a->Number("period", &p->period, Rule::Positive());
  }
  if (p->kind == LeaderKind::kTurn) a->Number("turn_rate", &p->turn_rate, Rule::Closed(-10, 10));
}

template <class A>
void VisitFollower(A* a, FollowerSpec* f) {
  if constexpr (A::kReading) {
    // Exactly one of position / offset; the default is the paper's position.
    const bool pos = a->Has("position"), off = a->Has("offset");
    if (pos && off) a->Fail("offset", "give either position or offset, not both");
    if (off) f->has_position = false, f->has_offset = true;
    if (pos) f->has_position = true, f->has_offset = false;
  }
  if (f->has_position) a->Vector3("position", &f->position);
  if (f->has_offset) a->Vector3("offset", &f->offset);
  a->Number("speed", &f->speed, Rule::NonNegative());
  a->Number("heading_error", &f->heading_error, Rule::Closed(-M_PI, M_PI));
  a->Number("climb_error", &f->climb_error, Rule::Closed(-1.5, 1.5));
}

template <class A>
void VisitRing(A* a, RingParams* r) {
  a->Number("radius", &r->radius, Rule::Positive());
  a->Vector3("center", &r->center);
  a->Enum("frame", &r->frame, {{"inertial", RingFrame::kInertial}, {"leader", RingFrame::kLeader}});
}

template <class A>
void VisitReference(A* a, ReferenceParams* r) {
  a->Bool("feedforward", &r->feedforward);
}

template <class A>
void VisitController(A* a, ControllerParams* c) {
  a->Vector3("ubar", &c->ubar, Rule::Positive());
  a->Enum("switching", &c->switching, {{"tanh", Switching::kTanh}, {"sign", Switching::kSign}});
  a->Number("beta", &c->beta, Rule::Positive());
}

template <class A>
void VisitFilter(A* a, FilterParams* f) {
  a->Number("wn", &f->wn, Rule::Positive());
  a->Number("zeta", &f->zeta, Rule::Positive());
  a->Number("magnitude_limit", &f->magnitude_limit, Rule::PositiveOrNone());
  a->Number("rate_limit", &f->rate_limit, Rule::PositiveOrNone());
}

template <class A>
void VisitDisturbance(A* a, Disturbance* d) {
  a->Vector3("constant", &d->constant);
  a->Vector3("gust_amplitude", &d->gust_amplitude, Rule::NonNegative());
  a->Vector3("gust_frequency", &d->gust_frequency, Rule::NonNegative());
  a->Vector3("gust_phase", &d->gust_phase);
}

template <class A>
void VisitSim(A* a, SimSettings* s) {
  a->Number("dt", &s->dt, Rule::Positive());
  a->Number("T", &s->T, Rule::Positive());
  a->Number("max_distance", &s->max_distance, Rule::Positive());
  a->Number("max_speed", &s->max_speed, Rule::Positive());
  a->Number("max_internal", &s->max_internal, Rule::Positive());
}

template <class A>
void VisitGains(A* a, Gains* g) {
  a->Number("mu1", &g->mu1, Rule::Positive());
  a->Number("mu2", &g->mu2, Rule::NonNegative());
  a->Number("k", &g->k, Rule::Positive());
  a->Number("k2", &g->k2, Rule::Positive());
  a->Number("k3", &g->k3, Rule::NonNegative());
  a->Number("vref_max", &g->vref_max, Rule::PositiveOrNone());
}

template <class A>
void VisitMetrics(A* a, MetricsSpec* m) {
  a->Number("settle_tol", &m->settle_tol, Rule::PositiveOrNone());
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
