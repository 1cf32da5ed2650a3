// The floor of the benchmark: a minimal hand-written scalar RK4 of the paper's case 2.
#pragma once

namespace ringtune_bench {

/// Every number the floor needs, as plain doubles (read at run time, so that the compiler
/// cannot fold the model's constants, just as it cannot in ringtune).
struct FloorParams {
  double leader_p0[3];  ///< p_l(0), m
  double leader_speed;  ///< V, m/s (the leader flies along e1)
  double p0[3];         ///< p_f(0), m
  double v0[3];         ///< v_f(0), m/s
  double center[3];     ///< c^L (= the inertial offset, R = I), m
  double radius;        ///< Rr, m
  double ubar[3];       ///< m/s^2
  double mu1, mu2, k, k2, k3, beta;
  double wn, zeta;
  double dt;
  long steps;
};

/// Integrates the closed loop over `steps` RK4 steps and writes p_f(T) to p_out.
void FloorSimulate(const FloorParams& P, double p_out[3]);

/// One scenario of the mixed floor (bench/floor.cc, FloorMixedSimulate): any leader kind, wind
/// and gusts, the inertial ring frame, tanh switching, no filter limits, no v_ref cap, no
/// feed-forward. Plain doubles; the S-turn's Bessel coefficients are precomputed, as ringtune's
/// LeaderModel precomputes them at construction.
struct FloorMixedParams {
  static constexpr int kMaxTerms = 64;
  int kind;              ///< 0 straight, 1 S-turn, 2 turn
  double leader_p0[3];   ///< p_l(0), m
  double speed;          ///< V, m/s
  double chi0;           ///< rad
  double cg0, sg0;       ///< cos, sin of gamma0
  double cc0, sc0;       ///< cos, sin of chi0
  double R0[9];          ///< straight: the constant rotation, row-major
  double lv0[3];         ///< straight: the constant velocity
  double turn_rate;      ///< turn: omega, rad/s
  double amplitude;      ///< S-turn: A, rad
  double sturn_w;        ///< S-turn: 2 pi / P, rad/s
  int terms;             ///< S-turn: Bessel terms
  double bessel0;        ///< S-turn: J_0(A)
  double series[kMaxTerms];  ///< S-turn: 2 J_n(A) / (n w), n >= 1
  double center[3];      ///< c^L, m
  double radius;         ///< Rr, m
  double ubar[3];        ///< m/s^2
  double w_const[3];     ///< m/s^2
  double gust_amp[3];    ///< m/s^2 (0: no gust on the axis)
  double gust_freq[3];   ///< Hz
  double gust_phase[3];  ///< rad
  double x0[15];         ///< p, v, xi, x1, x2 at t = 0
  double mu1, mu2, k, k2, k3, beta;
  double wn, zeta;
  double dt;
  long steps;
};

/// Integrates one mixed scenario over `steps` RK4 steps and writes p_f(T) to p_out.
void FloorMixedSimulate(const FloorMixedParams& P, double p_out[3]);

}  // namespace ringtune_bench
