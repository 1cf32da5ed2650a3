/// \file
/// A point checked on scenarios it was not tuned on: what `ringtune verify` computes.
///
/// The fresh batch. FreshBatchConfig() keeps the config's scenario generators (their ranges
/// and names) and nothing else of its batch: the base scenario and the explicit scenarios are
/// left out (they are what the point was tuned on), so a config without generators has no
/// fresh batch. The N scenarios are shared among the generators in proportion to their counts
/// (largest remainders, ties to the earlier generator; a generator whose share is 0 is left
/// out), and generator g (its index in scenarios.generators, from 0) draws with seed S + g.
/// Draws are counter-based (ringtune/eval/scenarios.h), so with a seed the tuning batch's
/// generator did not use the fresh scenarios differ from the tuning ones.
///
/// The verdict. The point holds when, on the fresh batch,
///   * it settles at least the share of scenarios it settled in its report (all of them when
///     it settled all), compared exactly as integers;
///   * it dominates the baseline (tuner.baseline) on the tuner objectives: no worse on each
///     and better on one (settled_fraction maximised);
///   * it meets every tuner constraint.
#pragma once

#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/eval/batch.h"

namespace ringtune {

/// `config` with its batch replaced by `count` scenarios drawn from its generators with seed
/// `seed` (see the file comment). Throws ConfigError naming scenarios.generators when the
/// config has none, and naming the value and the rule for a count outside [1, 100000] or a
/// seed outside [0, 2^53 - number of generators].
Config FreshBatchConfig(const Config& config, long count, long seed);

/// The worst scenario of the point for one objective.
struct WorstScenario {
  std::string objective;  ///< the objective's name
  long scenario = -1;     ///< its index in the fresh batch; -1 when none (every one settled)
  std::string name;       ///< its name ("" when none)
  double value = 0.0;     ///< its value there (settled_fraction: 0, the scenario did not settle)
};

/// One tuner constraint on the fresh batch.
struct VerifyConstraint {
  std::string rule;  ///< "METRIC <= MAX", "MIN <= METRIC" or "MIN <= METRIC <= MAX"
  double value = 0.0;  ///< the point's aggregated value
  bool holds = true;   ///< the value is within the bounds
};

/// The result of Verify().
struct VerifyResult {
  long scenarios = 0;  ///< the fresh batch's size
  long seed = 0;       ///< its seed
  std::vector<std::string> scenario_names;  ///< in batch order
  std::vector<std::string> objectives;      ///< tuner.objectives
  Gains point;                              ///< the gains verified
  Gains baseline;                           ///< tuner.baseline
  std::vector<double> point_values;         ///< the point's objectives on the fresh batch
  std::vector<double> baseline_values;      ///< the baseline's
  /// Per objective: -1 the point is better, 0 equal, +1 worse (settled_fraction: higher is
  /// better).
  std::vector<int> comparison;
  long point_settled = 0;     ///< fresh scenarios the point settles
  long baseline_settled = 0;  ///< fresh scenarios the baseline settles
  long required_settled = 0;  ///< the fewest the point must settle (its report's share)
  bool settles = false;       ///< point_settled >= required_settled
  bool dominates = false;     ///< the point dominates the baseline
  std::vector<VerifyConstraint> constraints;  ///< tuner.constraints, in order
  bool constraints_hold = true;               ///< every constraint holds
  std::vector<WorstScenario> worst;           ///< the point's worst scenario per objective
  bool holds = false;                         ///< settles, dominates and constraints_hold
};

/// The point `point` and tuner.baseline of `config`, evaluated on `fresh` (a batch of
/// FreshBatchConfig(config, ...)) in one parallel EvaluateEach() (bit-identical at every
/// `threads`), and the verdict of the file comment. `reported_settled` of
/// `reported_scenarios` is the point's settled count in its report (reported_scenarios >= 1).
VerifyResult Verify(const Config& config, const Batch& fresh, long seed, const Gains& point,
                    long reported_settled, long reported_scenarios, int threads);

}  // namespace ringtune
