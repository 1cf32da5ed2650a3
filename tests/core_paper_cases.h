// The three scenarios of the paper's section V, built in C++ exactly as spec section 2 pins them.
//
// Shared: leader at [-300,-500,1000], 30 m/s, gamma0 = chi0 = 0; follower at [-350,-520,1010]
// with 25 m/s along the leader's heading, i.e. (25,0,0); ring radius 10 m, c^L = [-10,0,0],
// inertial ring frame; ubar = [10,5,5]; k = 0.5, k2 = 2, k3 = 1; tanh switching with beta = 5;
// filter wn = 20, zeta = 0.9, no limits; dt = 0.01, T = 60 s.
//
//   PaperCase1Gradient(): mu1 = 10, mu2 = 0, |v_ref| <= 20 m/s.
//   PaperCase2Damped():   mu1 = 10, mu2 = 2, no cap.
//   PaperSturn():         as case 2, follower at [-320,-550,1050], leader sturn A = 0.6 rad,
//                         P = 40 s, T = 120 s.
#pragma once

#include "ringtune/core/leader.h"
#include "ringtune/core/model.h"
#include "ringtune/core/ring.h"
#include "ringtune/core/types.h"

namespace ringtune {
namespace test {

struct PaperCase {
  Plant plant;
  Gains gains;
};

/// The shared part of spec section 2, with a straight leader.
inline Plant PaperBasePlant() {
  Plant plant;
  LeaderParams lp;
  lp.kind = LeaderKind::kStraight;
  lp.position = Vec3(-300.0, -500.0, 1000.0);
  lp.speed = 30.0;
  lp.gamma0 = 0.0;
  lp.chi0 = 0.0;
  plant.leader = LeaderModel(lp);

  plant.ring.center = Vec3(-10.0, 0.0, 0.0);
  plant.ring.radius = 10.0;
  plant.ring.frame = RingFrame::kInertial;

  plant.controller.ubar = Vec3(10.0, 5.0, 5.0);
  plant.controller.switching = Switching::kTanh;
  plant.controller.beta = 5.0;

  plant.filter.wn = 20.0;
  plant.filter.zeta = 0.9;
  plant.filter.magnitude_limit = kInf;
  plant.filter.rate_limit = kInf;

  plant.disturbance = Disturbance{};

  plant.follower.position = Vec3(-350.0, -520.0, 1010.0);
  // 25 m/s along the leader's heading: V_f * R(gamma0, chi0) * e1.
  plant.follower.velocity = 25.0 * LeaderRotation(lp.gamma0, lp.chi0).col(0);

  plant.sim.dt = 0.01;
  plant.sim.T = 60.0;
  return plant;
}

inline Gains PaperBaseGains() {
  Gains g;
  g.mu1 = 10.0;
  g.mu2 = 2.0;
  g.k = 0.5;
  g.k2 = 2.0;
  g.k3 = 1.0;
  g.vref_max = kInf;
  return g;
}

/// configs/paper_case1_gradient.json: mu1 = 10, mu2 = 0, |v_ref| <= 20 m/s.
inline PaperCase PaperCase1Gradient() {
  PaperCase c{PaperBasePlant(), PaperBaseGains()};
  c.gains.mu2 = 0.0;
  c.gains.vref_max = 20.0;
  return c;
}

/// configs/paper_case2_damped.json: mu1 = 10, mu2 = 2, no cap.
inline PaperCase PaperCase2Damped() { return PaperCase{PaperBasePlant(), PaperBaseGains()}; }

/// configs/paper_sturn.json: case 2's gains, follower at [-320,-550,1050], sturn leader
/// (A = 0.6 rad, P = 40 s), T = 120 s.
inline PaperCase PaperSturn() {
  PaperCase c{PaperBasePlant(), PaperBaseGains()};
  LeaderParams lp = c.plant.leader.params();
  lp.kind = LeaderKind::kSturn;
  lp.amplitude = 0.6;
  lp.period = 40.0;
  c.plant.leader = LeaderModel(lp);
  c.plant.follower.position = Vec3(-320.0, -550.0, 1050.0);
  c.plant.follower.velocity = 25.0 * LeaderRotation(lp.gamma0, lp.chi0).col(0);
  c.plant.sim.T = 120.0;
  return c;
}

}  // namespace test
}  // namespace ringtune
