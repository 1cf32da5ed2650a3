// The batched metrics at width 1 (plain doubles): generic code, any CPU.
#include "objectives/batch_group.h"
#include "objectives/lane_metrics.h"

namespace ringtune {
namespace internal {

void SimulateGroupScalar(const GroupShared& s, const LaneScenario* const* lanes, const double* tol,
                         int count, LaneCheckFn check, const double* forcing, LaneStatus* status,
                         MetricTotals* totals) {
  lane::SimulateMetricsGroup<double>(s, lanes, tol, count, check, forcing, status, totals);
}

size_t ForcingSizeScalar(const GroupShared& s, const LaneScenario* const* lanes, int count) {
  return lane::ForcingSize<double>(s, lanes, count);
}

void BuildForcingScalar(const GroupShared& s, const LaneScenario* const* lanes, int count,
                        double* out) {
  lane::BuildForcing<double>(s, lanes, count, out);
}

}  // namespace internal
}  // namespace ringtune
