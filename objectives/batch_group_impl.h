// The per-target entry points of the batched metrics (objectives/batch_group.h) for one width:
// included once by each objectives/batch_group_*.cc, after it defines RINGTUNE_LANE_TYPE (the
// lane type) and RINGTUNE_LANE_NAME (the entry points' suffix). Internal linkage for all it
// pulls in (see core/lane_math.h).
#include "objectives/batch_group.h"
#include "objectives/lane_metrics.h"

#define RINGTUNE_CAT2(a, b) a##b
#define RINGTUNE_CAT(a, b) RINGTUNE_CAT2(a, b)

namespace ringtune {
namespace internal {

void RINGTUNE_CAT(SimulateGroup, RINGTUNE_LANE_NAME)(const GroupShared& s,
                                                     const LaneScenario* const* lanes,
                                                     const double* tol, int count,
                                                     LaneCheckFn check, const double* forcing,
                                                     LaneStatus* status, MetricTotals* totals) {
  lane::SimulateMetricsGroup<RINGTUNE_LANE_TYPE>(s, lanes, tol, count, check, forcing, status,
                                                 totals);
}

void RINGTUNE_CAT(SimulateResiduals, RINGTUNE_LANE_NAME)(
    const GroupShared& s, const LaneScenario* const* lanes, const double* tol, int count,
    LaneCheckFn check, const double* forcing, LaneStatus* status, MetricTotals* totals,
    LaneResiduals* r) {
  lane::SimulateResidualsGroup<RINGTUNE_LANE_TYPE>(s, lanes, tol, count, check, forcing, status,
                                                   totals, r);
}

size_t RINGTUNE_CAT(BuildForcing, RINGTUNE_LANE_NAME)(const GroupShared& s,
                                                      const LaneScenario* const* lanes, int count,
                                                      double* out) {
  return lane::BuildForcing<RINGTUNE_LANE_TYPE>(s, lanes, count, out);
}

}  // namespace internal
}  // namespace ringtune
