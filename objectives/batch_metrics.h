// Metrics of several scenarios at once, in SIMD lanes (objectives/batch_group_*.cc): the entry
// points Batch runs. Every width computes, for each scenario, exactly SimulateMetrics().
#pragma once

#include <cstddef>

#include "ringtune/core/model.h"
#include "ringtune/objectives/metrics.h"
#include "ringtune/objectives/residuals.h"
#include "ringtune/objectives/simd.h"

namespace ringtune {

/// The Metrics of plants[j] with gains, for j < count, into out[j]. 1 <= count <=
/// SimdLanes(width); settings[j] as for plants[j] (MakeMetricSettings). Plants whose shared
/// structure (frame, switching, filter, sim settings) differs from plants[0] are run one lane at
/// a time, with the same result. Allocates nothing. @pre SimdWidthSupported(width).
///
/// `forcing`: nullptr, or the group's forcing table, built by BuildForcingTable() for the same
/// width and plants (ForcingTableSize() doubles, unchanged since): then the leader's trajectory
/// and the wind are read from it instead of computed at every stage. The Metrics are the same
/// bits either way.
void SimulateMetricsLanes(SimdWidth width, const Plant* const* plants,
                          const MetricSettings* const* settings, int count, const Gains& gains,
                          Metrics* out, const double* forcing = nullptr);

/// SimulateMetricsLanes() with each lane's residuals too: ResidualAccumulator's (settings rs,
/// plants[j]) into residuals[j] (ResidualCount() doubles), the bits it gets from Simulate().
/// Allocates nothing. @pre SimdWidthSupported(width).
void SimulateResidualsLanes(SimdWidth width, const Plant* const* plants,
                            const MetricSettings* const* settings, int count, const Gains& gains,
                            const ResidualSettings& rs, double* const* residuals, Metrics* out,
                            const double* forcing = nullptr);

/// The leader and the wind do not depend on the gains, so a caller that runs the same group
/// many times can tabulate them once: ForcingTableSize() doubles (0 where nothing is tabulated:
/// the leader frame, straight leaders in calm air, or plants whose shared structure differs),
/// filled by BuildForcingTable(). One table holds, for every stage time of the RK4 loop (2 steps
/// + 1), the leader's position, velocity, acceleration, rotated ring centre and yaw rate and the
/// wind, 15 doubles a lane (or the wind, 3, for straight leaders): about 1.4 MB a scenario for
/// T = 60 s at dt = 0.01 s. @pre SimdWidthSupported(width).
size_t ForcingTableSize(SimdWidth width, const Plant* const* plants, int count);
void BuildForcingTable(SimdWidth width, const Plant* const* plants, int count, double* out);

}  // namespace ringtune
