// Metrics of several scenarios at once, in SIMD lanes, chosen at run time: scalar (W = 1, any
// CPU, the only width off x86-64), avx2 (W = 4) and avx512 (W = 8, AVX-512 F and DQ). Every
// width computes, for each scenario, exactly the Metrics of SimulateMetrics(): the model kernel
// runs the same IEEE operations in the same order whatever the width and the other lanes.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

#include "ringtune/core/model.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune {

enum class SimdWidth { kAuto, kScalar, kAvx2, kAvx512 };

/// "auto", "scalar", "avx2", "avx512".
const char* SimdWidthName(SimdWidth w);

/// Parses one of the names above; false (and *out untouched) otherwise.
bool ParseSimdWidth(std::string_view name, SimdWidth* out);

/// Whether this binary has the width compiled in and the CPU supports it (kAuto: true).
bool SimdWidthSupported(SimdWidth w);

/// kAuto -> the widest supported width; any other width unchanged.
SimdWidth ResolveSimdWidth(SimdWidth w);

/// Scenarios per group: 1, 4 or 8 (kAuto: of ResolveSimdWidth(kAuto)).
int SimdLanes(SimdWidth w);

/// The supported widths, e.g. "scalar, avx2, avx512", for messages.
std::string SupportedSimdWidths();

/// The Metrics of plants[j] with gains, for j < count, into out[j]. 1 <= count <=
/// SimdLanes(width); settings[j] as for plants[j] (MakeMetricSettings). Plants whose shared
/// structure (frame, switching, filter, sim settings) differs from plants[0] are run one lane at
/// a time, with the same result. Allocates nothing. @pre SimdWidthSupported(width).
///
/// `forcing`: nullptr, or the group's forcing table, built by BuildForcingTable() for the same
/// width and plants (ForcingTableSize() doubles, unchanged since): then the leader's trajectory
/// and the wind are read from it instead of computed at every stage. The Metrics are the same
/// bits either way.
void SimulateMetricsLanes(SimdWidth width, const Plant* const* plants,
                          const MetricSettings* const* settings, int count, const Gains& gains,
                          Metrics* out, const double* forcing = nullptr);

/// The leader and the wind do not depend on the gains, so a caller that runs the same group
/// many times can tabulate them once: ForcingTableSize() doubles (0 where nothing is tabulated:
/// the leader frame, straight leaders in calm air, or plants whose shared structure differs),
/// filled by BuildForcingTable(). One table holds, for every stage time of the RK4 loop (2 steps
/// + 1), the leader's position, velocity, acceleration, rotated ring centre and yaw rate and the
/// wind, 15 doubles a lane (or the wind, 3, for straight leaders): about 1.4 MB a scenario for
/// T = 60 s at dt = 0.01 s. @pre SimdWidthSupported(width).
size_t ForcingTableSize(SimdWidth width, const Plant* const* plants, int count);
void BuildForcingTable(SimdWidth width, const Plant* const* plants, int count, double* out);

}  // namespace ringtune
