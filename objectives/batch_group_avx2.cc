// The batched metrics at width 4, compiled with -mavx2 (never -mfma; contraction is off): called
// only where the CPU has AVX2. Includes no header with inline functions shared with generic code.
#include "objectives/batch_group.h"
#include "core/lanes_x86.h"
#include "objectives/lane_metrics.h"

namespace ringtune {
namespace internal {

void SimulateGroupAvx2(const GroupShared& s, const LaneScenario* const* lanes, const double* tol,
                       int count, LaneCheckFn check, const double* forcing, LaneStatus* status,
                       MetricTotals* totals) {
  lane::SimulateMetricsGroup<lane::V4d>(s, lanes, tol, count, check, forcing, status, totals);
}

size_t ForcingSizeAvx2(const GroupShared& s, const LaneScenario* const* lanes, int count) {
  return lane::ForcingSize<lane::V4d>(s, lanes, count);
}

void BuildForcingAvx2(const GroupShared& s, const LaneScenario* const* lanes, int count,
                      double* out) {
  lane::BuildForcing<lane::V4d>(s, lanes, count, out);
}

}  // namespace internal
}  // namespace ringtune
