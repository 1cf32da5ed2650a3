// The batched metrics at width 1 (plain doubles): generic code, any CPU.
#include "objectives/batch_group.h"
#include "ringtune/objectives/lane_metrics.h"

namespace ringtune {
namespace internal {

void SimulateGroupScalar(const GroupShared& s, const LaneScenario* const* lanes, int count,
                         LaneCheckFn check, LaneResult* result) {
  lane::SimulateMetricsGroup<double>(s, lanes, count, check, result);
}

}  // namespace internal
}  // namespace ringtune
