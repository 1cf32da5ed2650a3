/// \file
/// Scenario batches: explicit scenarios and Monte Carlo generators, resolved deterministically.
///
/// Random streams. A generator's draws are counter-based: draw j of scenario i under seed s is
/// \code{.unparsed}
///   u(s, i, j) = (SplitMix64(SplitMix64(SplitMix64(s) ^ i) ^ j) >> 11) * 2^-53   in [0, 1)
/// \endcode
/// where SplitMix64 is Vigna's finaliser (x += 0x9E3779B97F4A7C15, then two xor-shift-multiply
/// rounds). Every field owns a fixed j (kDraw* below), so scenario i is the same whatever the
/// count, the thread count, the order in which scenarios are generated, and whether optional
/// fields are present. No std:: distribution is used (their output is implementation-defined).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/eval/plant.h"

namespace ringtune {

/// The counter-based uniform draw in [0, 1) described above.
double UniformDraw(std::uint64_t seed, std::uint64_t index, std::uint64_t draw);

/// All scenarios of a config, in batch order: the base scenario (if included), then the
/// explicit ones, then each generator's in order.
std::vector<ScenarioSpec> ResolveScenarios(const Config& config);

/// Scenario `index` of a generator (exposed for tests: independent of the generator's count).
ScenarioSpec GenerateScenario(const Config& config, const GeneratorSpec& gen, long index);

/// A short human-readable table of a batch.
std::string ScenarioTable(const std::vector<ScenarioSpec>& scenarios);

/// One scenario as JSON (resolved values).
nlohmann::json ScenarioJson(const ScenarioSpec& s);

}  // namespace ringtune
