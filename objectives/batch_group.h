// The per-target entry points of the batched metrics (objectives/batch_group_*.cc). Private to
// objectives; see objectives/batch_metrics.h.
#pragma once

#include <cstddef>

#include "core/lane_data.h"
#include "ringtune/objectives/totals.h"

namespace ringtune {
namespace internal {

/// lane::SimulateMetricsGroup at width 1, 4 and 8: status and totals have room for the width's
/// lanes, tol[j] is lane j's settling band.
/// forcing: the group's table (BuildForcing* of the same width and lanes) or nullptr.
void SimulateGroupScalar(const GroupShared& s, const LaneScenario* const* lanes, const double* tol,
                         int count, LaneCheckFn check, const double* forcing, LaneStatus* status,
                         MetricTotals* totals);
void SimulateGroupAvx2(const GroupShared& s, const LaneScenario* const* lanes, const double* tol,
                       int count, LaneCheckFn check, const double* forcing, LaneStatus* status,
                       MetricTotals* totals);
void SimulateGroupAvx512(const GroupShared& s, const LaneScenario* const* lanes, const double* tol,
                         int count, LaneCheckFn check, const double* forcing, LaneStatus* status,
                         MetricTotals* totals);

/// lane::BuildForcing at width 1, 4 and 8: the group's table size, and the table into `out`
/// unless it is nullptr.
size_t BuildForcingScalar(const GroupShared& s, const LaneScenario* const* lanes, int count,
                          double* out);
size_t BuildForcingAvx2(const GroupShared& s, const LaneScenario* const* lanes, int count,
                        double* out);
size_t BuildForcingAvx512(const GroupShared& s, const LaneScenario* const* lanes, int count,
                          double* out);

}  // namespace internal
}  // namespace ringtune
