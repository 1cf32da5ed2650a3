// The per-target entry points of the batched metrics (objectives/batch_group_*.cc). Private to
// objectives; see ringtune/objectives/batch_metrics.h.
#pragma once

#include "ringtune/core/batch_sim.h"

namespace ringtune {
namespace internal {

/// lane::SimulateMetricsGroup at width 1, 4 and 8. result has room for the width's lanes.
void SimulateGroupScalar(const GroupShared& s, const LaneScenario* const* lanes, int count,
                         LaneCheckFn check, LaneResult* result);
void SimulateGroupAvx2(const GroupShared& s, const LaneScenario* const* lanes, int count,
                       LaneCheckFn check, LaneResult* result);
void SimulateGroupAvx512(const GroupShared& s, const LaneScenario* const* lanes, int count,
                         LaneCheckFn check, LaneResult* result);

}  // namespace internal
}  // namespace ringtune
