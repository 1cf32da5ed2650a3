/// \file
/// The local sensitivity of a point's objectives to its gains, and each gain's margin: what
/// `ringtune sensitivity` computes and prints.
///
/// Elasticities. For each searched gain x_i (SearchSpace: bounded, not fixed) and each relative
/// step s, the point is evaluated with x_i multiplied by (1 - s) and by (1 + s), the other gains
/// unchanged, on the config's batch. For each objective f (and the settled count) the relative
/// change per relative step on each side is
/// \code{.unparsed}
///   e_down = (f(x_i (1 - s)) - f(x)) / f(x) / (-s),   e_up = (f(x_i (1 + s)) - f(x)) / f(x) / s
/// \endcode
/// (NaN where f(x) = 0: no relative change is defined). The perturbed values are evaluated
/// even when they leave the bounds (they are marked so); a gain that is 0 (or a vref_max with no
/// cap) at the point has no relative step and is listed with no samples and no margins.
///
/// Margins. A perturbation breaks the point when the settled count drops below the point's
/// (some scenario the point settles no longer settles) or a tuner constraint the point meets is
/// crossed. On each side, the relative changes 1 %, 2 %, 5 %, 10 %, 20 %, 50 %, 100 %, 200 %,
/// 500 %, ... are scanned up to the gain's bound (the bound itself is the last one tried), then
/// the interval between the last change that did not break and the first that did is bisected
/// until its width is at most `margin_tolerance` of its upper end. The margin is that upper
/// end: the smallest change found to break. A side whose scan reaches the bound unbroken has no
/// margin ("none within bounds").
///
/// Every evaluation goes through EvaluateEach() in batches (the elasticity points and the scan
/// in one, then one per bisection round), each result at its index: the result is bit-identical
/// at every thread count. Gains evaluated twice (the same bits) are evaluated once.
#pragma once

#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/eval/batch.h"

namespace ringtune {

/// How Sensitivity() perturbs the point.
struct SensitivityOptions {
  /// The relative steps of the elasticities, each in (0, 1); at least one.
  std::vector<double> steps{0.1};
  /// The margin's bisection ends when hi - lo <= margin_tolerance * hi; in (0, 1).
  double margin_tolerance = 0.01;
  int threads = 1;  ///< OpenMP threads of each batch of evaluations (>= 1)
};

/// The point evaluated with one gain perturbed.
struct SensitivitySample {
  double step = 0.0;   ///< the signed relative step (-s down, +s up)
  double gain = 0.0;   ///< the perturbed gain's value
  bool outside_bounds = false;  ///< the value lies outside the gain's tuner.bounds
  std::vector<double> objectives;  ///< the objectives' values there, in the objectives' order
  std::vector<double> elasticity;  ///< per objective (see the file comment); NaN where f(x) = 0
  long settled = 0;                ///< scenarios settled there
  double settled_elasticity = 0.0;  ///< of the settled count; NaN when the point settles none
};

/// How far one gain may move on one side before the point breaks.
struct SensitivityMargin {
  bool broken = false;   ///< a break was found within the bounds
  double change = 0.0;   ///< the smallest relative change found to break (> 0), when broken
  double gain = 0.0;     ///< the gain's value at that change
  /// The largest relative change tried below `change` that does not break (0: none tried).
  double safe = 0.0;
  /// How far the scan may go: the relative distance to the bound on this side (0 at the bound).
  double limit = 0.0;
  /// What broke: "scenario NAME no longer settles" or "constraint METRIC <= MAX crossed
  /// (VALUE)"; "" when not broken.
  std::string what;
};

/// The sensitivity of the point to one searched gain.
struct GainSensitivity {
  int gain = 0;          ///< the gain's index (GainName() order)
  double value = 0.0;    ///< its value at the point
  double min = 0.0;      ///< its tuner.bounds
  double max = 0.0;      ///< its tuner.bounds
  bool log = false;      ///< its bounds are log-scaled
  std::vector<SensitivitySample> down;  ///< one per step, in the steps' order
  std::vector<SensitivitySample> up;    ///< one per step, in the steps' order
  SensitivityMargin margin_down;        ///< toward the lower bound
  SensitivityMargin margin_up;          ///< toward the upper bound
  /// The largest |elasticity| over objectives, sides and steps (0 when none is defined).
  double sharpness = 0.0;
  std::string sharpest_objective;  ///< the objective it is reached on ("" when none)
};

/// The result of Sensitivity().
struct SensitivityResult {
  Gains point;                          ///< the gains analysed
  std::vector<std::string> objectives;  ///< tuner.objectives
  std::vector<double> values;           ///< the point's objectives on the batch
  long settled = 0;                     ///< scenarios the point settles
  long scenarios = 0;                   ///< scenarios in the batch
  bool feasible = true;                 ///< the point meets every tuner constraint
  std::vector<double> steps;            ///< SensitivityOptions::steps
  double margin_tolerance = 0.0;        ///< SensitivityOptions::margin_tolerance
  /// The searched gains in GainName() order (a gain at 0 has no samples and no margins).
  std::vector<GainSensitivity> gains;
  long sharpest = -1;     ///< index into gains of the largest sharpness, -1 if none
  long evaluations = 0;   ///< distinct gain vectors evaluated (the point included)
};

/// The sensitivity of `point` under `config`'s tuner section (objectives, constraints, bounds)
/// on `batch` (config's batch), as the file comment describes. Throws ConfigError ("steps: ...")
/// for a step outside (0, 1) or no step, and for a tolerance outside (0, 1).
SensitivityResult Sensitivity(const Config& config, const Batch& batch, const Gains& point,
                              const SensitivityOptions& options);

}  // namespace ringtune
