/// \file
/// The SIMD widths of the scenario batches, chosen at run time: scalar (W = 1, any CPU, the only
/// width off x86-64), avx2 (W = 4) and avx512 (W = 8, AVX-512 F and DQ). Every width computes
/// the same bits (the model kernel runs the same IEEE operations in the same order).
#pragma once

#include <string>
#include <string_view>

namespace ringtune {

/// The SIMD width of a batch's scenario groups (TuneOptions::simd, `--simd`).
enum class SimdWidth {
  kAuto,    ///< "auto": the widest the CPU supports
  kScalar,  ///< "scalar": 1 scenario per group
  kAvx2,    ///< "avx2": 4 scenarios per group
  kAvx512   ///< "avx512": 8 scenarios per group
};

/// "auto", "scalar", "avx2", "avx512" ("?" for a value outside the enum); a static string.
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

}  // namespace ringtune
