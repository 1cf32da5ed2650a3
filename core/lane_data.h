// Plain-data description of a group of scenarios for the model kernel (core/kernel.h).
//
// The kernel is compiled once per target (scalar, AVX2, AVX-512) in translation units that must
// not include Eigen or any other header with inline functions shared with generic code (see
// lane_math.h). So everything it reads and writes is here, in plain doubles, built from a Plant
// by generic code (core/lane_setup.h).
//
// Lanes are scenarios: lane j of a group holds one scenario, with its own leader kind and
// parameters, ring radius, limits, disturbance and initial state. What a group shares (the
// frame, the switching law, the filter, the gains, the sim settings) is in GroupShared; a Batch
// has these equal for every scenario, and a group that does not is run one lane at a time.
#pragma once

#include <cstdint>

namespace ringtune {

/// The most Bessel terms of an S-turn leader (LeaderModel::kMaxTerms).
constexpr int kLaneMaxTerms = 64;

/// One scenario's constants (one lane).
struct LaneScenario {
  // Leader (see LeaderModel::Eval; kind 0 straight, 1 S-turn, 2 turn).
  int kind = 0;
  double pos[3] = {0, 0, 0};
  double speed = 0.0;
  double chi0 = 0.0;
  double cg0 = 1.0, sg0 = 0.0;  // cos, sin of gamma0
  double cc0 = 1.0, sc0 = 0.0;  // cos, sin of chi0
  double R0[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // straight: the rotation, row-major
  double v0[3] = {0, 0, 0};                     // straight: the velocity
  double turn_rate = 0.0;
  double amplitude = 0.0;          // S-turn A
  double sturn_w = 0.0;            // S-turn 2 pi / P
  int terms = 0;                   // S-turn Bessel terms
  double bessel0 = 0.0;            // J_0(A)
  double series[kLaneMaxTerms];    // LeaderModel::series(): 2 J_n(A) / (n w)
  bool feedforward = false;        // UsesFeedForward(plant)
  // Ring and limits.
  double center[3] = {0, 0, 0};
  double radius = 0.0;
  double ubar[3] = {0, 0, 0};
  // Disturbance: w_i = constant_i (+ amplitude_i sin(2 pi f_i t + phase_i) where gust_i).
  double w_const[3] = {0, 0, 0};
  double gust_amp[3] = {0, 0, 0};
  double gust_freq[3] = {0, 0, 0};
  double gust_phase[3] = {0, 0, 0};
  bool gust[3] = {false, false, false};  // HasGust() && amplitude_i != 0
  // Initial state (InitialState) p, v, xi, x1, x2, and whether CheckState() stops it at t = 0.
  double x0[15];
  int initial_termination = 0;  // Termination as int (0: completed)
};

/// What every lane of a group shares.
struct GroupShared {
  bool leader_frame = false;  // RingFrame::kLeader
  bool sign_switching = false;
  double beta = 5.0;
  double wn = 20.0, zeta = 0.9;
  double magnitude_limit = 0.0, rate_limit = 0.0;
  bool limits = false;  // either filter limit is finite
  // Gains.
  double mu1 = 0, mu2 = 0, k = 0, k2 = 0, k3 = 0, vref_max = 0;
  bool cap = false;  // vref_max < inf
  // Sim.
  double dt = 0.01;
  long steps = 0;
  double max_distance = 0, max_speed = 0, max_internal = 0;
  // StateBoundsFastCheck.
  double fast_distance2 = 0, fast_speed2 = 0;
  bool fast_usable = false;
};

/// Decides a lane's divergence exactly as CheckState() (generic code, called on the rare steps
/// where the cheap vector test fails). x is p, v, xi, x1, x2; lp and lv the leader's p and v.
/// Returns the Termination as int (0: completed).
using LaneCheckFn = int (*)(const GroupShared& shared, const double* x, const double* lp,
                            const double* lv);

/// How one lane's run ended: SimStatus in plain data.
struct LaneStatus {
  int termination = 0;  // Termination as int (0: completed)
  long steps = 0;       // the last observed sample (-1: none)
  double t_end = 0.0;
};

}  // namespace ringtune
