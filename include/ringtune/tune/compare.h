// ringtune compare as a library call: the gradient family (mu2 = 0, with its v_ref cap)
// against the damped family (mu2 searched, no cap) on the same batch, first at their
// configured gains (compare.gradient and compare.damped), then each tuned with the same budget
// and seed. Both fronts are normalised by the same scales (tuner.baseline's objectives on the
// batch), so their hypervolumes are comparable.
#pragma once

#include <string>
#include <vector>

#include "ringtune/tune/tune.h"

namespace ringtune {

/// Which family a comparison favours.
enum class Verdict { kGradient, kDamped, kTie, kNoneFeasible };
/// "gradient", "damped", "tie" or "none feasible".
const char* VerdictName(Verdict v);
/// The lower value wins; equal within 1e-9 relative is a tie.
Verdict Winner(double gradient, double damped);

/// One family's fixed gains evaluated once on the batch.
struct ConfiguredPoint {
  Gains gains;
  std::vector<double> objectives;  ///< tuner.objectives order
  long settled = 0;
  long diverged = 0;
};

struct FamilySummary {
  std::string name;             ///< "gradient" or "damped"
  ConfiguredPoint configured;
  TuneSummary tuned;            ///< the family's own tuning run (tuned.config: its search space)
  /// Per objective, the best feasible front value and the front index it comes from (-1 and
  /// NaN if the front has no feasible point).
  std::vector<double> best;
  std::vector<int> best_index;
};

struct CompareSummary {
  Config config;                          ///< the base config
  int threads = 1;
  long scenarios = 0;                     ///< the batch size
  FamilySummary gradient, damped;
  std::vector<Verdict> configured_verdict;  ///< per objective, at the configured gains
  std::vector<Verdict> tuned_verdict;       ///< per objective, best on the tuned fronts
  Verdict hypervolume_verdict = Verdict::kTie;
};

/// The config of one family: `base` with the family's search space (mu2 fixed at 0 and the
/// cap searched in compare.gradient_vref_max for the gradient family; the cap removed for the
/// damped one).
Config FamilyConfig(const Config& base, bool gradient);

/// Runs the comparison. options.stop and options.on_evaluation apply to both tuning runs;
/// options.journal must be null. `on_family` (optional) is told when a family starts.
CompareSummary Compare(const Config& config, const TuneOptions& options = {},
                       const std::function<void(const Config& family_config, const char* name)>&
                           on_family = {});

}  // namespace ringtune
