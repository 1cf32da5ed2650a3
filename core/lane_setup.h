// The kernel's plain data (core/lane_data.h) from a Plant and Gains: generic code, shared by the
// width-1 instantiations in core/ and the batched metrics in objectives/.
#pragma once

#include "core/lane_data.h"
#include "ringtune/core/model.h"
#include "ringtune/core/simulate.h"

namespace ringtune {
namespace internal {

// Between core's types and the kernel's plain arrays (copies only, no arithmetic).
inline void ToArray(const Vec3& v, double* a) { a[0] = v[0], a[1] = v[1], a[2] = v[2]; }
inline Vec3 ToVec3(const double* a) { return Vec3(a[0], a[1], a[2]); }
/// p, v, xi, x1, x2 as 15 doubles, and back.
void ToArray(const State& x, double* a);
State ToState(const double* a);
/// R row-major, and back.
void ToArray(const Mat3& R, double* a);
Mat3 ToMat3(const double* a);

/// The leader's constants of a lane.
void FillLaneLeader(const LeaderModel& leader, LaneScenario* lane);

/// The parts of a lane the leader, the wind and the ring depend on; not the gains.
void FillLaneForcing(const Plant& plant, LaneScenario* lane);

/// FillLaneForcing() and the initial state (InitialState(), and whether CheckState() stops it).
void FillLane(const Plant& plant, const Gains& gains, LaneScenario* lane);

/// What every lane of a group shares: the plant's structure, the gains and the sim settings.
void FillShared(const Plant& plant, const Gains& gains, GroupShared* shared);

/// Whether two plants agree on everything a group shares (compared as bits, NaN included).
bool SameShared(const Plant& a, const Plant& b);

/// CheckState() on one lane's plain state (the kernel's LaneCheckFn).
int CheckLane(const GroupShared& shared, const double* x, const double* lp, const double* lv);

}  // namespace internal
}  // namespace ringtune
