// The per-sample series of a simulated closed loop, and the series of the three paper cases
// (core_paper_cases.h), each simulated once and shared by the closed-loop tests, which use
// these names and the paper cases' unqualified.
#pragma once

#include <cmath>
#include <vector>

#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"
#include "tests/core_paper_cases.h"

namespace ringtune {
namespace test {

/// The per-sample series a test needs, recorded through a lambda observer.
struct Series {
  SimStatus status;
  double dt = 0.0;
  std::vector<long> k;
  std::vector<double> t, f1, f2, qx, radial, err, xi_norm;
  std::vector<char> saturated;  ///< any |u_d,i| > ubar_i
  std::vector<Vec3> u, ud;
  std::vector<double> raw;  ///< every double of every sample, in order (for bitwise comparison)
  bool all_finite = true;

  size_t size() const { return t.size(); }
  /// dt * number of samples k < N with any |u_d,i| > ubar_i (spec section 3).
  double SaturationDuration() const {
    double n = 0;
    for (size_t i = 0; i + 1 < size(); ++i) n += saturated[i] ? 1.0 : 0.0;
    return n * dt;
  }
};

inline void Append(std::vector<double>* raw, const Vec3& v) { raw->insert(raw->end(), v.data(), v.data() + 3); }

inline Series Record(const Plant& plant, const Gains& gains) {
  Series s;
  s.dt = plant.sim.dt;
  const long n = plant.sim.Steps();
  s.t.reserve(n + 1);
  s.status = Simulate(plant, gains, [&](const Sample& smp) {
    const Outputs& o = smp.out;
    s.k.push_back(smp.k);
    s.t.push_back(smp.t);
    s.f1.push_back(o.ring.f1);
    s.f2.push_back(o.ring.f2);
    s.qx.push_back(o.ring.q.x());
    s.radial.push_back(std::hypot(o.ring.q.y(), o.ring.q.z()) - plant.ring.radius);
    s.err.push_back(smp.ring_error);
    s.xi_norm.push_back(smp.x.xi.norm());
    bool sat = false;
    for (int i = 0; i < 3; ++i) sat = sat || std::fabs(o.ud[i]) > plant.controller.ubar[i];
    s.saturated.push_back(sat ? 1 : 0);
    s.u.push_back(o.u);
    s.ud.push_back(o.ud);

    const size_t before = s.raw.size();
    s.raw.push_back(smp.t);
    s.raw.push_back(smp.ring_error);
    Append(&s.raw, smp.leader.p);
    Append(&s.raw, smp.leader.v);
    Append(&s.raw, smp.leader.a);
    s.raw.insert(s.raw.end(), smp.leader.R.data(), smp.leader.R.data() + 9);
    s.raw.push_back(smp.leader.gamma);
    s.raw.push_back(smp.leader.chi);
    for (const Vec3* v : {&smp.x.p, &smp.x.v, &smp.x.xi, &smp.x.x1, &smp.x.x2, &o.ring.q, &o.vref,
                          &o.s, &o.ud, &o.u})
      Append(&s.raw, *v);
    s.raw.push_back(o.ring.f1);
    s.raw.push_back(o.ring.f2);
    for (size_t i = before; i < s.raw.size(); ++i) s.all_finite = s.all_finite && std::isfinite(s.raw[i]);
  });
  return s;
}

// The paper cases are simulated once and shared by the tests.
inline const Series& Case1() {
  static const Series s = [] { const PaperCase c = PaperCase1Gradient(); return Record(c.plant, c.gains); }();
  return s;
}
inline const Series& Case2() {
  static const Series s = [] { const PaperCase c = PaperCase2Damped(); return Record(c.plant, c.gains); }();
  return s;
}
inline const Series& Sturn() {
  static const Series s = [] { const PaperCase c = PaperSturn(); return Record(c.plant, c.gains); }();
  return s;
}

}  // namespace test

namespace {

using test::Case1;
using test::Case2;
using test::PaperCase;
using test::PaperCase1Gradient;
using test::PaperCase2Damped;
using test::PaperSturn;
using test::Record;
using test::Series;
using test::Sturn;

}  // namespace
}  // namespace ringtune
