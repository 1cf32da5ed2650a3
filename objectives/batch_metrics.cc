#include "objectives/batch_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>

#include "core/lane_setup.h"
#include "objectives/batch_group.h"
#include "ringtune/core/simulate.h"

namespace ringtune {
namespace {

/// Whether the CPU runs the width's kernels (scalar and auto: always).
bool CpuHas(SimdWidth w) {
#if defined(RINGTUNE_X86_LANES)
  if (w == SimdWidth::kAvx2) return __builtin_cpu_supports("avx2");
  if (w == SimdWidth::kAvx512)
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  return true;
#else
  return w == SimdWidth::kAuto || w == SimdWidth::kScalar;
#endif
}

/// The per-target entry points of one width (objectives/batch_group_*.cc).
struct WidthKernels {
  int lanes;
  decltype(&internal::SimulateGroupScalar) simulate;
  decltype(&internal::BuildForcingScalar) forcing;  ///< the table's size; filled given `out`
  decltype(&internal::SimulateResidualsScalar) residuals;
};

/// A resolved width's kernels.
const WidthKernels& KernelsOf(SimdWidth w) {
  static const WidthKernels scalar{1, &internal::SimulateGroupScalar,
                                   &internal::BuildForcingScalar,
                                   &internal::SimulateResidualsScalar};
#if defined(RINGTUNE_X86_LANES)
  static const WidthKernels avx2{4, &internal::SimulateGroupAvx2, &internal::BuildForcingAvx2,
                                 &internal::SimulateResidualsAvx2};
  static const WidthKernels avx512{8, &internal::SimulateGroupAvx512,
                                   &internal::BuildForcingAvx512,
                                   &internal::SimulateResidualsAvx512};
  if (w == SimdWidth::kAvx2) return avx2;
  if (w == SimdWidth::kAvx512) return avx512;
#endif
  (void)w;
  return scalar;
}

/// Runs `count` lanes in groups of the width's lanes (at the scalar width one at a time), each
/// group reading its part of the forcing table (the groups' tables one after another).
/// With `r`, the residuals' samples and sums of lane j in r's lane j.
void RunGroup(SimdWidth w, const GroupShared& s, const LaneScenario* const* lanes,
              const double* tol, int count, const double* forcing, LaneStatus* status,
              MetricTotals* totals, internal::LaneResiduals* r = nullptr) {
  const WidthKernels& k = KernelsOf(w);
  for (int j = 0; j < count; j += k.lanes) {
    const int n = std::min(k.lanes, count - j);
    if (r == nullptr) {
      k.simulate(s, lanes + j, tol + j, n, &internal::CheckLane, forcing, status + j, totals + j);
    } else {
      internal::LaneResiduals part;  // lanes j .. j + n of r
      part.stride = r->stride;
      part.samples = r->samples;
      part.saturation_steps = r->saturation_steps;
      for (int l = 0; l < n; ++l) part.errors[l] = r->errors[j + l];
      k.residuals(s, lanes + j, tol + j, n, &internal::CheckLane, forcing, status + j,
                  totals + j, &part);
      for (int l = 0; l < n; ++l) {
        r->saturation_sum[j + l] = part.saturation_sum[l];
        r->finite[j + l] = part.finite[l];
      }
    }
    if (forcing != nullptr) forcing += k.forcing(s, lanes + j, n, nullptr);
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

namespace {
constexpr SimdWidth kWidths[] = {SimdWidth::kAuto, SimdWidth::kScalar, SimdWidth::kAvx2,
                                 SimdWidth::kAvx512};
constexpr const char* kWidthNames[] = {"auto", "scalar", "avx2", "avx512"};
}  // namespace

const char* SimdWidthName(SimdWidth w) {
  const int i = static_cast<int>(w);
  return i >= 0 && i < 4 ? kWidthNames[i] : "?";
}

bool ParseSimdWidth(std::string_view name, SimdWidth* out) {
  for (SimdWidth w : kWidths) {
    if (name == SimdWidthName(w)) {
      *out = w;
      return true;
    }
  }
  return false;
}

bool SimdWidthSupported(SimdWidth w) { return CpuHas(w); }

SimdWidth ResolveSimdWidth(SimdWidth w) {
  if (w != SimdWidth::kAuto) return w;
  if (CpuHas(SimdWidth::kAvx512)) return SimdWidth::kAvx512;
  return CpuHas(SimdWidth::kAvx2) ? SimdWidth::kAvx2 : SimdWidth::kScalar;
}

int SimdLanes(SimdWidth w) { return KernelsOf(ResolveSimdWidth(w)).lanes; }

std::string SupportedSimdWidths() {
  std::string s = "scalar";
  if (CpuHas(SimdWidth::kAvx2)) s += ", avx2";
  if (CpuHas(SimdWidth::kAvx512)) s += ", avx512";
  return s;
}

size_t ForcingTableSize(SimdWidth width, const Plant* const* plants, int count) {
  if (count < 1 || !Uniform(plants, count)) return 0;
  LaneScenario lanes[8];
  const LaneScenario* ptr[8];
  GroupShared shared;
  ForcingLanes(plants, count, lanes, ptr, &shared);
  const WidthKernels& k = KernelsOf(ResolveSimdWidth(width));
  size_t n = 0;
  for (int j = 0; j < count; j += k.lanes)
    n += k.forcing(shared, ptr + j, std::min(k.lanes, count - j), nullptr);
  return n;
}

void BuildForcingTable(SimdWidth width, const Plant* const* plants, int count, double* out) {
  if (count < 1 || !Uniform(plants, count)) return;
  LaneScenario lanes[8];
  const LaneScenario* ptr[8];
  GroupShared shared;
  ForcingLanes(plants, count, lanes, ptr, &shared);
  const WidthKernels& k = KernelsOf(ResolveSimdWidth(width));
  for (int j = 0; j < count; j += k.lanes) {
    const int n = std::min(k.lanes, count - j);
    out += k.forcing(shared, ptr + j, n, out);
  }
}

namespace {

/// SimulateMetricsLanes() and SimulateResidualsLanes(): with `rs`, the residuals too.
void SimulateLanesOf(SimdWidth width, const Plant* const* plants,
                     const MetricSettings* const* settings, int count, const Gains& gains,
                     const ResidualSettings* rs, double* const* residuals, Metrics* out,
                     const double* forcing) {
  const SimdWidth w = ResolveSimdWidth(width);
  LaneScenario lanes[8];
  const LaneScenario* ptr[8];
  double tol[8];
  LaneStatus status[8];
  MetricTotals totals[8];
  GroupShared shared;
  internal::FillShared(*plants[0], gains, &shared);
  // The residuals' accumulators (each zeroes its output) and what the kernel records for them.
  std::optional<ResidualAccumulator> acc[8];
  internal::LaneResiduals rec;
  bool uniform = true;
  for (int j = 0; j < count; ++j) {
    internal::FillLane(*plants[j], gains, &lanes[j]);
    ptr[j] = &lanes[j];
    tol[j] = settings[j]->tol;
    uniform = uniform && internal::SameShared(*plants[0], *plants[j]);
    if (rs != nullptr) {
      acc[j].emplace(*rs, *plants[j], residuals[j]);
      rec.errors[j] = residuals[j];
    }
  }
  auto plan = [&](int j, internal::LaneResiduals* r) {
    r->stride = acc[j]->stride();
    r->samples = acc[j]->samples();
    r->saturation_steps = acc[j]->saturation_steps();
  };
  if (rs != nullptr) plan(0, &rec);  // the sim settings decide it, and a uniform group shares them
  if (uniform) {
    RunGroup(w, shared, ptr, tol, count, forcing, status, totals, rs != nullptr ? &rec : nullptr);
  } else {
    // One lane at a time, each with its own shared part (the same per-lane arithmetic).
    for (int j = 0; j < count; ++j) {
      GroupShared sj;
      internal::FillShared(*plants[j], gains, &sj);
      LaneStatus one[8];
      MetricTotals one_totals[8];
      internal::LaneResiduals r1;
      if (rs != nullptr) {
        plan(j, &r1);
        r1.errors[0] = residuals[j];
      }
      RunGroup(w, sj, ptr + j, tol + j, 1, nullptr, one, one_totals,
               rs != nullptr ? &r1 : nullptr);
      status[j] = one[0];
      totals[j] = one_totals[0];
      rec.saturation_sum[j] = r1.saturation_sum[0];
      rec.finite[j] = r1.finite[0];
    }
  }
  for (int j = 0; j < count; ++j) {
    SimStatus st;
    st.termination = static_cast<Termination>(status[j].termination);
    st.steps = status[j].steps;
    st.t_end = status[j].t_end;
    out[j] = MetricsAccumulator::FromTotals(*settings[j], st, totals[j]);
    if (rs != nullptr) {
      acc[j]->SetSums(rec.saturation_sum[j], rec.finite[j]);
      acc[j]->Finish(st, out[j]);
    }
  }
}

}  // namespace

void SimulateMetricsLanes(SimdWidth width, const Plant* const* plants,
                          const MetricSettings* const* settings, int count, const Gains& gains,
                          Metrics* out, const double* forcing) {
  SimulateLanesOf(width, plants, settings, count, gains, nullptr, nullptr, out, forcing);
}

void SimulateResidualsLanes(SimdWidth width, const Plant* const* plants,
                            const MetricSettings* const* settings, int count, const Gains& gains,
                            const ResidualSettings& rs, double* const* residuals, Metrics* out,
                            const double* forcing) {
  SimulateLanesOf(width, plants, settings, count, gains, &rs, residuals, out, forcing);
}

}  // namespace ringtune
