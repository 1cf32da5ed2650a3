/// \file
/// Least-squares residuals of one run, for the Ceres driver (streamed like the metrics).
///
/// Per scenario there are K + 2 residuals, all dimensionless, K = floor(T / sample_every) + 1:
///
/// \code{.unparsed}
///   tracking   r_j = w_t * max(0, e(t_j) - e(0) exp(-t_j / tau)) / (Rr sqrt(K)),
///              t_j = j * sample_every (snapped to the step grid), j = 0..K-1: the ring error
///              may decay at least as fast as the desired exponential, never slower.
///   saturation r   = w_s * sqrt( (dt/T) * sum_{k<N} sum_i max(0, |u_d,i|/ubar_i - 1)^2 ):
///              the RMS relative excess of the designed control over its limits.
///   f2         r   = w_f * sqrt(f2_oscillation_energy / T) / Rr^2: the RMS of f2 after its
///              first crossing (spec section 3's energy), relative to Rr^2.
/// \endcode
///
/// A diverged run (or a non-finite value) gets every residual = its weight * kResidualPenalty.
#pragma once

#include "ringtune/core/simulate.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune {

/// Every residual of a diverged or non-finite run is its weight times this.
constexpr double kResidualPenalty = 1e3;

/// The residuals' settings: the config's tuner.ceres fields of the same names.
struct ResidualSettings {
  double decay_time = 10.0;    ///< tau of the desired decay e(0) exp(-t / tau), s, > 0
  double sample_every = 0.5;   ///< spacing of the tracking residuals, s, > 0 (rounded to steps)
  double weight_tracking = 1.0;    ///< w_t, >= 0
  double weight_saturation = 1.0;  ///< w_s, >= 0
  double weight_f2 = 1.0;          ///< w_f, >= 0
};

/// K + 2 for a horizon T: the number of doubles a ResidualAccumulator writes.
int ResidualCount(const ResidualSettings& rs, const SimSettings& sim);

/// Streams samples into the residuals of one scenario, written to out[0 .. count), count =
/// ResidualCount(rs, plant.sim): the K tracking residuals, then saturation, then f2. One
/// accumulator per run; not thread-safe.
class ResidualAccumulator {
 public:
  /// Zeroes out[0 .. count); `out` must hold count doubles and outlive the accumulator.
  ResidualAccumulator(const ResidualSettings& rs, const Plant& plant, double* out);
  /// Simulate() observer: adds one sample (k = 0, 1, ... in order).
  void operator()(const Sample& s);
  /// Completes the residuals given the run's status and its metrics (for the f2 energy).
  void Finish(const SimStatus& status, const Metrics& metrics);

  // What operator() keeps, for a caller that computes it elsewhere (the batched simulator):
  // it writes the ring error of every tracking sample k = j * stride() (j < samples()) to
  // out[j], sums max(0, |u_d,i| / ubar_i - 1)^2 over the samples k < saturation_steps(), and
  // notes whether every ring error is finite; SetSums() hands over the sum and that flag.
  // Finish() then gives operator()'s residuals.

  /// Steps between tracking samples.
  long stride() const { return stride_; }
  /// The tracking samples, K.
  long samples() const { return k_count_; }
  /// The samples k < saturation_steps() enter the saturation residual.
  long saturation_steps() const;
  /// The saturation sum and whether every ring error was finite, as operator() would keep them.
  void SetSums(double saturation_sum, bool finite) {
    sat_sum_ = saturation_sum;
    finite_ = finite;
  }

 private:
  ResidualSettings rs_;
  double dt_, T_, radius_;
  long stride_;   // steps between tracking samples
  int k_count_;   // K
  Vec3 ubar_;
  double* out_;  // the ring errors of the tracking samples until Finish()
  double sat_sum_ = 0.0;
  bool finite_ = true;
};

}  // namespace ringtune
