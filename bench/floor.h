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

}  // namespace ringtune_bench
