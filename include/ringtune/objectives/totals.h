/// \file
/// The running totals of one run's streaming metrics (MetricsAccumulator's state), plain data.
#pragma once

namespace ringtune {

/// What a MetricsAccumulator has summed so far. Counts are exact doubles.
struct MetricTotals {
  double finite = 0.0;            ///< 0 while every sample field was finite (else NaN)
  double last_outside = -1.0;     ///< last k with e > tol (-1: none)
  double final_error = 0.0;       ///< e of the last sample, m
  double axial0 = 0.0;            ///< the axial channel at k = 0, m
  double radial0 = 0.0;           ///< the radial channel at k = 0, m
  double axial_excursion = 0.0;   ///< max(0, max_k -sign(axial0) axial), m
  double radial_excursion = 0.0;  ///< the same for the radial channel, m
  double saturated = 0.0;         ///< samples k < N with some |ud_i| > ubar_i
  double prev_f2 = 0.0;           ///< f2 of the last sample, m^2
  double f2_sum = 0.0;            ///< sum of f2^2 from the first sign change or zero, m^4
  double effort_sum = 0.0;        ///< sum_{k<N} |u|^2, m^2/s^4
  double peak_xi = 0.0;           ///< max_k max_i |xi_i|, m/s
  bool axial_pos = false, axial_neg = false;
  bool radial_pos = false, radial_neg = false;
  bool oscillating = false;       ///< the f2 energy's first index has been found
};

/// \var MetricTotals::axial_pos
/// axial0 > 0.
/// \var MetricTotals::axial_neg
/// axial0 < 0.
/// \var MetricTotals::radial_pos
/// radial0 > 0.
/// \var MetricTotals::radial_neg
/// radial0 < 0.

}  // namespace ringtune
