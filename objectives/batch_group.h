// The per-target entry points of the batched metrics (objectives/batch_group_*.cc). Private to
// objectives; see objectives/batch_metrics.h.
#pragma once

#include <cstddef>

#include "core/lane_data.h"
#include "ringtune/objectives/totals.h"

namespace ringtune {
namespace internal {

/// What the lane kernel records of each lane's residuals (objectives/lane_metrics.h,
/// LaneMetricsResiduals), for ResidualAccumulator to complete: the plan (ResidualAccumulator's
/// stride(), samples() and saturation_steps(), the same for every lane of a group), then per
/// lane j: errors[j] (room for `samples` doubles) gets the ring error at each tracking sample,
/// saturation_sum[j] and finite[j] the sums of its operator().
struct LaneResiduals {
  long stride = 1;
  long samples = 0;
  long saturation_steps = 0;
  double* errors[8] = {};
  double saturation_sum[8] = {};
  bool finite[8] = {};
};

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

/// lane::SimulateResidualsGroup at width 1, 4 and 8: SimulateGroup* with the residuals' samples
/// and sums of lane j < count in r (r->errors[j] etc.).
void SimulateResidualsScalar(const GroupShared& s, const LaneScenario* const* lanes,
                             const double* tol, int count, LaneCheckFn check,
                             const double* forcing, LaneStatus* status, MetricTotals* totals,
                             LaneResiduals* r);
void SimulateResidualsAvx2(const GroupShared& s, const LaneScenario* const* lanes,
                           const double* tol, int count, LaneCheckFn check, const double* forcing,
                           LaneStatus* status, MetricTotals* totals, LaneResiduals* r);
void SimulateResidualsAvx512(const GroupShared& s, const LaneScenario* const* lanes,
                             const double* tol, int count, LaneCheckFn check,
                             const double* forcing, LaneStatus* status, MetricTotals* totals,
                             LaneResiduals* r);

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
