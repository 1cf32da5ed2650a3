// The batched metrics at width 8, compiled with -mavx512f -mavx512dq: called only where the CPU
// has them. Includes no header with inline functions shared with generic code.
#include "objectives/batch_group.h"
#include "ringtune/core/lanes_x86.h"
#include "ringtune/objectives/lane_metrics.h"

namespace ringtune {
namespace internal {

void SimulateGroupAvx512(const GroupShared& s, const LaneScenario* const* lanes, int count,
                         LaneCheckFn check, LaneResult* result) {
  lane::SimulateMetricsGroup<lane::V8d>(s, lanes, count, check, result);
}

}  // namespace internal
}  // namespace ringtune
