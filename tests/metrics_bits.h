// Bitwise comparison of Metrics for the determinism tests (eval_batch_*).
#pragma once

#include <cstring>
#include <vector>

#include "ringtune/objectives/metrics.h"

namespace ringtune_test {

/// Every double and flag of a Metrics, for bitwise comparison.
inline std::vector<double> Fields(const ringtune::Metrics& m) {
  return {m.settling_time,         m.true_settling_time, m.overshoot,
          m.overshoot_axial,       m.overshoot_radial,   m.saturation_duration,
          m.f2_oscillation_energy, m.final_ring_error,   m.control_effort,
          m.peak_xi,               m.t_end,              m.settled ? 1.0 : 0.0,
          m.diverged ? 1.0 : 0.0,  static_cast<double>(static_cast<int>(m.termination))};
}

inline bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

inline bool SameBits(const ringtune::Metrics& a, const ringtune::Metrics& b) {
  return SameBits(Fields(a), Fields(b));
}

}  // namespace ringtune_test
