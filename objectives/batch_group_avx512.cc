// The batched metrics at width 8, compiled with -mavx512f -mavx512dq: called only where the CPU
// has them. Includes no header with inline functions shared with generic code.
#include "objectives/batch_group.h"
#include "core/lanes_x86.h"
#include "objectives/lane_metrics.h"

namespace ringtune {
namespace internal {

void SimulateGroupAvx512(const GroupShared& s, const LaneScenario* const* lanes, const double* tol,
                         int count, LaneCheckFn check, const double* forcing, LaneStatus* status,
                         MetricTotals* totals) {
  lane::SimulateMetricsGroup<lane::V8d>(s, lanes, tol, count, check, forcing, status, totals);
}

size_t ForcingSizeAvx512(const GroupShared& s, const LaneScenario* const* lanes, int count) {
  return lane::ForcingSize<lane::V8d>(s, lanes, count);
}

void BuildForcingAvx512(const GroupShared& s, const LaneScenario* const* lanes, int count,
                        double* out) {
  lane::BuildForcing<lane::V8d>(s, lanes, count, out);
}

}  // namespace internal
}  // namespace ringtune
