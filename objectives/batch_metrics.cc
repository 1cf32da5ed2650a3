#include "ringtune/objectives/batch_metrics.h"

#include <cmath>
#include <cstring>

#include "core/lane_setup.h"
#include "objectives/batch_group.h"
#include "ringtune/core/simulate.h"

namespace ringtune {
namespace {

bool CpuHasAvx2() {
#if defined(RINGTUNE_X86_LANES)
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

bool CpuHasAvx512() {
#if defined(RINGTUNE_X86_LANES)
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#else
  return false;
#endif
}

/// The forcing table's size of one group (at the scalar width: of its lanes one after another).
size_t GroupForcingSize(SimdWidth w, const GroupShared& s, const LaneScenario* const* lanes,
                        int count) {
  switch (w) {
#if defined(RINGTUNE_X86_LANES)
    case SimdWidth::kAvx2:
      return internal::ForcingSizeAvx2(s, lanes, count);
    case SimdWidth::kAvx512:
      return internal::ForcingSizeAvx512(s, lanes, count);
#endif
    default: {
      size_t n = 0;
      for (int j = 0; j < count; ++j) n += internal::ForcingSizeScalar(s, lanes + j, 1);
      return n;
    }
  }
}

void RunGroup(SimdWidth w, const GroupShared& s, const LaneScenario* const* lanes,
              const double* tol, int count, const double* forcing, LaneStatus* status,
              MetricTotals* totals) {
  using internal::CheckLane;
  switch (w) {
#if defined(RINGTUNE_X86_LANES)
    case SimdWidth::kAvx2:
      internal::SimulateGroupAvx2(s, lanes, tol, count, &CheckLane, forcing, status, totals);
      return;
    case SimdWidth::kAvx512:
      internal::SimulateGroupAvx512(s, lanes, tol, count, &CheckLane, forcing, status, totals);
      return;
#endif
    default:
      for (int j = 0; j < count; ++j) {
        internal::SimulateGroupScalar(s, lanes + j, tol + j, 1, &CheckLane, forcing, status + j,
                                      totals + j);
        if (forcing != nullptr) forcing += internal::ForcingSizeScalar(s, lanes + j, 1);
      }
      return;
  }
}

/// Whether every plant agrees with plants[0] on the shared part (else lanes run one by one).
bool Uniform(const Plant* const* plants, int count) {
  for (int j = 1; j < count; ++j)
    if (!internal::SameShared(*plants[0], *plants[j])) return false;
  return true;
}

/// The lanes and the shared part the forcing depends on (the gains do not enter it).
void ForcingLanes(const Plant* const* plants, int count, LaneScenario* lanes,
                  const LaneScenario** ptr, GroupShared* shared) {
  internal::FillShared(*plants[0], Gains{}, shared);
  for (int j = 0; j < count; ++j) {
    internal::FillLaneForcing(*plants[j], &lanes[j]);
    ptr[j] = &lanes[j];
  }
}

}  // namespace

const char* SimdWidthName(SimdWidth w) {
  switch (w) {
    case SimdWidth::kAuto:
      return "auto";
    case SimdWidth::kScalar:
      return "scalar";
    case SimdWidth::kAvx2:
      return "avx2";
    case SimdWidth::kAvx512:
      return "avx512";
  }
  return "?";
}

bool ParseSimdWidth(std::string_view name, SimdWidth* out) {
  for (SimdWidth w : {SimdWidth::kAuto, SimdWidth::kScalar, SimdWidth::kAvx2, SimdWidth::kAvx512}) {
    if (name == SimdWidthName(w)) {
      *out = w;
      return true;
    }
  }
  return false;
}

bool SimdWidthSupported(SimdWidth w) {
  switch (w) {
    case SimdWidth::kAuto:
    case SimdWidth::kScalar:
      return true;
    case SimdWidth::kAvx2:
      return CpuHasAvx2();
    case SimdWidth::kAvx512:
      return CpuHasAvx512();
  }
  return false;
}

SimdWidth ResolveSimdWidth(SimdWidth w) {
  if (w != SimdWidth::kAuto) return w;
  if (CpuHasAvx512()) return SimdWidth::kAvx512;
  if (CpuHasAvx2()) return SimdWidth::kAvx2;
  return SimdWidth::kScalar;
}

int SimdLanes(SimdWidth w) {
  switch (ResolveSimdWidth(w)) {
    case SimdWidth::kAvx2:
      return 4;
    case SimdWidth::kAvx512:
      return 8;
    default:
      return 1;
  }
}

std::string SupportedSimdWidths() {
  std::string s = "scalar";
  if (CpuHasAvx2()) s += ", avx2";
  if (CpuHasAvx512()) s += ", avx512";
  return s;
}

size_t ForcingTableSize(SimdWidth width, const Plant* const* plants, int count) {
  if (count < 1 || !Uniform(plants, count)) return 0;
  LaneScenario lanes[8];
  const LaneScenario* ptr[8];
  GroupShared shared;
  ForcingLanes(plants, count, lanes, ptr, &shared);
  return GroupForcingSize(ResolveSimdWidth(width), shared, ptr, count);
}

void BuildForcingTable(SimdWidth width, const Plant* const* plants, int count, double* out) {
  if (count < 1 || !Uniform(plants, count)) return;
  LaneScenario lanes[8];
  const LaneScenario* ptr[8];
  GroupShared shared;
  ForcingLanes(plants, count, lanes, ptr, &shared);
  switch (ResolveSimdWidth(width)) {
#if defined(RINGTUNE_X86_LANES)
    case SimdWidth::kAvx2:
      internal::BuildForcingAvx2(shared, ptr, count, out);
      return;
    case SimdWidth::kAvx512:
      internal::BuildForcingAvx512(shared, ptr, count, out);
      return;
#endif
    default:
      for (int j = 0; j < count; ++j) {
        internal::BuildForcingScalar(shared, ptr + j, 1, out);
        out += internal::ForcingSizeScalar(shared, ptr + j, 1);
      }
      return;
  }
}

void SimulateMetricsLanes(SimdWidth width, const Plant* const* plants,
                          const MetricSettings* const* settings, int count, const Gains& gains,
                          Metrics* out, const double* forcing) {
  const SimdWidth w = ResolveSimdWidth(width);
  LaneScenario lanes[8];
  const LaneScenario* ptr[8];
  double tol[8];
  LaneStatus status[8];
  MetricTotals totals[8];
  GroupShared shared;
  internal::FillShared(*plants[0], gains, &shared);
  bool uniform = true;
  for (int j = 0; j < count; ++j) {
    internal::FillLane(*plants[j], gains, &lanes[j]);
    ptr[j] = &lanes[j];
    tol[j] = settings[j]->tol;
    uniform = uniform && internal::SameShared(*plants[0], *plants[j]);
  }
  if (uniform) {
    RunGroup(w, shared, ptr, tol, count, forcing, status, totals);
  } else {
    // One lane at a time, each with its own shared part (the same per-lane arithmetic).
    for (int j = 0; j < count; ++j) {
      GroupShared sj;
      internal::FillShared(*plants[j], gains, &sj);
      LaneStatus one[8];
      MetricTotals one_totals[8];
      RunGroup(w, sj, ptr + j, tol + j, 1, nullptr, one, one_totals);
      status[j] = one[0];
      totals[j] = one_totals[0];
    }
  }
  for (int j = 0; j < count; ++j) {
    SimStatus st;
    st.termination = static_cast<Termination>(status[j].termination);
    st.steps = status[j].steps;
    st.t_end = status[j].t_end;
    out[j] = MetricsAccumulator::FromTotals(*settings[j], st, totals[j]);
  }
}

}  // namespace ringtune
