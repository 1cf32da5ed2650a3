/// \file
/// ringtune compare as a library call: the reference families of compare.families (2 to 4 of
/// gradient: mu2 = 0 with its v_ref cap; damped: mu2 searched, no cap; damped_ff and
/// gradient_ff: the same with the feed-forward of the ring's motion) on the same batch, first
/// at their configured gains (compare.gradient for the gradient families, compare.damped for
/// the damped ones), then each tuned with the same budget and seed. Every front is normalised
/// by the same scales (tuner.baseline's objectives on the batch with the paper's reference,
/// without feed-forward), so their hypervolumes are comparable.
#pragma once

#include <string>
#include <vector>

#include "ringtune/tune/journal.h"
#include "ringtune/tune/tune.h"

namespace ringtune {

/// Which of two families (gradient, damped) a comparison favours.
enum class Verdict {
  kGradient,     ///< the gradient family's value is lower
  kDamped,       ///< the damped family's value is lower
  kTie,          ///< equal within 1e-9 relative
  kNoneFeasible  ///< neither family has a value
};
/// "gradient", "damped", "tie" or "none feasible" (a static string).
const char* VerdictName(Verdict v);
/// The lower value wins; equal within 1e-9 relative is a tie.
Verdict Winner(double gradient, double damped);

/// A verdict among any number of families: the winner's index, or one of these.
constexpr int kVerdictTie = -1;
/// A verdict among families: no family has a value (no feasible point anywhere).
constexpr int kVerdictNoneFeasible = -2;
/// The index of the lowest value; NaN means "no value" (a front with no feasible point) and
/// never wins. kVerdictTie if another value equals the lowest within 1e-9 relative (Winner's
/// rule), kVerdictNoneFeasible if every value is NaN. For two values this is Winner().
int WinnerOf(const std::vector<double>& values);

/// One family's fixed gains evaluated once on the batch.
struct ConfiguredPoint {
  Gains gains;                     ///< compare.gradient or compare.damped
  std::vector<double> objectives;  ///< tuner.objectives order
  long settled = 0;                ///< scenarios that settled
  long diverged = 0;               ///< scenarios that diverged
};

/// One family of a comparison: its configured gains and its tuning run.
struct FamilySummary {
  CompareFamily family = CompareFamily::kGradient;  ///< which family
  std::string name;             ///< CompareFamilyName(family)
  ConfiguredPoint configured;   ///< the family's configured gains on the batch
  TuneSummary tuned;            ///< the family's own tuning run (tuned.config: its search space)
  /// Per objective, the best feasible front value and the front index it comes from (-1 and
  /// NaN if the front has no feasible point).
  std::vector<double> best;
  std::vector<int> best_index;  ///< per objective, the index into tuned.front of best (or -1)
  /// tuned.warnings (BoundWarnings, InfeasibleWarnings) with the family's own bound names:
  /// the gradient families' vref_max bounds are compare.gradient_vref_max.
  std::vector<std::string> warnings;
};

/// The result of Compare(): everything `ringtune compare` reports, as C++ values
/// (CompareReportJson() and CompareTable() in ringtune/report/report.h).
struct CompareSummary {
  Config config;                          ///< the base config
  int threads = 1;                        ///< OpenMP threads of the batches
  int ranks = 0;                          ///< MPI ranks (0: not a distributed run; not reported)
  long scenarios = 0;                     ///< the batch size
  std::vector<FamilySummary> families;    ///< in compare.families order
  /// Verdicts (WinnerOf: an index into families, kVerdictTie or kVerdictNoneFeasible).
  std::vector<int> configured_verdict;    ///< per objective, at the configured gains
  std::vector<int> tuned_verdict;         ///< per objective, best on the tuned fronts
  /// The family whose tuned front has the largest hypervolume (WinnerOf the negated volumes).
  int hypervolume_verdict = kVerdictTie;
  /// Per objective, the family whose knee (tuned.front[tuned.knee]) has the lowest value; a
  /// family without a knee has no value.
  std::vector<int> knee_verdict;
  /// A StopToken ended the comparison: the family that was running is partial and the ones
  /// after it were not tuned (their `tuned` is empty).
  bool partial = false;

  /// The winner's family name, "tie" or "none feasible".
  std::string VerdictText(int verdict) const;
};

/// The config of one family: `base` with the family's search space (mu2 fixed at 0 and the
/// cap searched in compare.gradient_vref_max for the gradient families; the cap removed for
/// the damped ones) and reference.feedforward set for the _ff families, cleared for the others.
Config FamilyConfig(const Config& base, CompareFamily family);
/// FamilyConfig(base, gradient ? kGradient : kDamped).
Config FamilyConfig(const Config& base, bool gradient);

/// Runs the comparison: every family's configured gains, then every family tuned with the
/// config's tuner section (budget, seed) in its own search space. Throws what Tune() throws.
/// options.stop, options.on_start and options.on_evaluation apply to every tuning run;
/// options.journal must be null. `journals` (optional: empty, or one per family, each may be
/// null) journals family k's evaluations in journals[k] and replays its records (a resumed
/// comparison ends with the same summary). `on_family` (optional) is told when a family
/// starts. A stop ends the comparison after the running family (`partial`). With
/// options.distributor, the families' searches are independent runs (Distributor::
/// RunIndependent): family k is tuned on rank group k mod G, and the other ranks rebuild its
/// summary by replaying its evaluations, so every rank ends with the same summary as a run
/// without a distributor. With a distributor the journals are the writing rank's: their
/// records are replayed on every rank, and each family's new records are appended once all
/// families have run.
CompareSummary Compare(const Config& config, const TuneOptions& options = {},
                       const std::function<void(const Config& family_config, const char* name)>&
                           on_family = {},
                       const std::vector<Journal*>& journals = {});

/// The journal header of family `family` of a comparison of `config`: JournalHeader() of its
/// FamilyConfig().
nlohmann::json FamilyJournalHeader(const Config& config, CompareFamily family);

}  // namespace ringtune
