/// \file
/// The tuning problem every driver sees: a search space over the gains and one checking,
/// counting, journaling evaluation wrapper around the scenario batch (after pagmo's problem).
///
/// Normalisation. Objective i is normalised as f_i / s_i with s_i = the baseline gains' value
/// of that objective on the same batch, or 1 (in the metric's unit) where the baseline's value
/// is 0. So 1 means "as bad as the baseline" and the ideal point is 0 (every metric is >= 0).
/// The scalarised objective of weight vector w is the augmented Chebyshev
/// \code{.unparsed}
///   g(x) = max_i w_i f_i(x)/s_i + rho * sum_i w_i f_i(x)/s_i,
/// \endcode
/// plus, for an algorithm without native constraints, the penalty
/// \code{.unparsed}
///   100 * sum_j max(0, (c_j(x) - max_j) / max(max_j, 1e-9)).
/// \endcode
/// A maximised objective (settled_fraction, the only one) is minimised as 1 - value: its
/// objective value, normalisation and hypervolume are those of the unsettled share, and the
/// reports show the value itself (ReportedObjective).
/// The hypervolume is computed in the same normalised space with the reference point 1.1 in
/// every coordinate (10 % worse than the baseline).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/config/errors.h"
#include "ringtune/eval/batch.h"
#include "ringtune/eval/distributor.h"
#include "ringtune/tune/journal.h"
#include "ringtune/tune/pareto.h"
#include "ringtune/tune/space.h"
#include "ringtune/tune/stop.h"

namespace ringtune {

/// Thrown out of TuningProblem::Evaluate() when the budget is spent or a stop was requested.
/// Drivers catch it and end their run with that reason; a caller that evaluates through the
/// problem itself sees an Error whose message says why.
class StopRequest : public Error {
 public:
  /// A request to stop for `why` (kBudget or kInterrupted).
  explicit StopRequest(StopReason why)
      : Error(std::string("the search stops: ") + StopReasonName(why)), reason(why) {}
  StopReason reason;  ///< why the search stops
};

/// An evaluation scored against a tuner section (Scoring::Score): what a tuning run archives
/// and reports (its journal keeps the unscored Evaluation, scored again on resume).
struct ScoredEvaluation : Evaluation {
  ScoredEvaluation() = default;
  /// The evaluation, not scored yet.
  explicit ScoredEvaluation(Evaluation e) : Evaluation(std::move(e)) {}

  std::vector<double> objectives;   ///< tuner.objectives order
  std::vector<double> constraints;  ///< tuner.constraints order: the constrained metric
  double violation = 0.0;           ///< sum of relative constraint excesses
  bool feasible = true;             ///< every constraint holds (violation == 0)
};

/// What the problem evaluates: gains -> an ScoredEvaluation (aggregate, counts and, when asked,
/// residuals). The default is the scenario batch; tests substitute analytic functions.
using Evaluator = std::function<Evaluation(const Gains& gains, bool want_residuals)>;

/// Objective, constraint and normalisation view of evaluations under one tuner section.
class Scoring {
 public:
  /// The objectives and constraints of `tuner` (validated), with unit scales until SetScales().
  explicit Scoring(const TunerSpec& tuner);

  /// Fills e->objectives, constraints, violation and feasible from e->aggregate (and the
  /// settled count, for settled_fraction).
  void Score(ScoredEvaluation* e) const;
  /// Constraint j's relative excess at value v: > 0 outside its bounds (by the largest of
  /// (v - max)/max(max, 1e-9) and (min - v)/max(min, 1e-9)), <= 0 inside.
  double Excess(size_t j, double v) const;
  /// Sets the scales from the baseline's (scored) objectives.
  void SetScales(const ScoredEvaluation& baseline);
  /// Sets the scales directly (one per objective, each > 0).
  void SetScales(const std::vector<double>& scales) { scales_ = scales; }
  /// The normalisation: objective i is divided by scales()[i].
  const std::vector<double>& scales() const { return scales_; }
  /// Objectives divided by the scales (see the header comment).
  std::vector<double> Normalized(const std::vector<double>& objectives) const;

 private:
  std::vector<int> objective_index_, constraint_index_;
  std::vector<ConstraintSpec> constraints_;
  std::vector<double> scales_;
};

/// The problem every driver searches (see the file comment): a SearchSpace, and Evaluate(),
/// which counts, caches, archives and journals each evaluation. Constructing one evaluates
/// the baseline (tuner.baseline) to set the scales; it is not counted. Tune() builds one; a
/// caller may build one to run drivers itself. Not thread-safe: one thread drives it (the
/// batch parallelises each evaluation).
class TuningProblem {
 public:
  /// Evaluates over `batch` on `threads` threads; with a `distributor`, over its ranks (every
  /// rank then runs this problem in lockstep, see ringtune/eval/distributor.h). The problem
  /// keeps a copy of `config`; `batch`, `journal` and `distributor` must outlive it.
  TuningProblem(const Config& config, const Batch& batch, int threads, Journal* journal,
                Distributor* distributor = nullptr);
  /// Evaluates with `evaluator`, whose residual vectors have `residual_count` entries.
  TuningProblem(const Config& config, Evaluator evaluator, long residual_count, int threads,
                Journal* journal);

  const Config& config() const { return config_; }  ///< the problem's copy of the config
  const SearchSpace& space() const { return space_; }  ///< what is searched
  /// The Pareto archive of every evaluation so far (its entries' ids are evaluation ids).
  const ParetoArchive& archive() const { return archive_; }
  /// The full evaluation behind an archive entry (by its id).
  const ScoredEvaluation& front_record(long id) const { return front_.at(id); }
  /// The normalisation: objective i is divided by scales()[i] (see the file comment).
  const std::vector<double>& scales() const { return scoring_.scales(); }
  /// tuner.baseline scored on the batch (not counted, not archived).
  const ScoredEvaluation& baseline() const { return baseline_; }
  /// Evaluations counted so far (the next evaluation's id), replayed ones included.
  long evaluations() const { return next_id_; }
  long budget() const { return config_.tuner.budget; }  ///< tuner.budget
  long remaining() const { return budget() - next_id_; }  ///< budget() - evaluations()
  long replayed() const { return replayed_; }  ///< evaluations replayed from the journal
  int threads() const { return threads_; }  ///< OpenMP threads of each evaluation
  /// The Ceres residuals' settings (from tuner.ceres).
  const ResidualSettings& residual_settings() const { return residual_settings_; }
  /// Residuals of one evaluation with want_residuals: every scenario's, stacked.
  long residual_count() const { return residual_count_; }

  /// Normalises by `scales` (one per objective, > 0) instead of the baseline's objectives;
  /// only before the first evaluation (compare: one normalisation for every family).
  void SetScales(const std::vector<double>& scales) { scoring_.SetScales(scales); }

  /// Asks for a stop before the next evaluation once the token is set (on any rank, with a
  /// distributor: the ranks agree before each evaluation, so all stop at the same one).
  void set_stop_token(StopToken token) { stop_ = token; }

  /// Scores gains over the batch. Each new gains vector is one evaluation: counted, archived,
  /// journaled. Gains evaluated before (the same bits) are answered from the exact cache and
  /// cost no evaluation; a request for residuals of gains first evaluated without them
  /// simulates them again for the residuals alone (same bits, not counted, not journaled).
  /// So `budget` evaluations are `budget` distinct gain vectors. The baseline's gains are
  /// answered from the simulation the constructor made. Throws StopRequest when the budget is
  /// spent or a stop was requested; ResumeError when a replayed journal does not match this
  /// run.
  ScoredEvaluation Evaluate(const Gains& gains, bool want_residuals = false);

  /// Evaluate() of each gains vector in order, with the same results, counts and journal, but
  /// the new ones simulated in parallel by EvaluateEach (one candidate per thread, each on one
  /// thread; the batch's own loop is used instead when there is one candidate). So a driver that proposes
  /// several candidates at once keeps every core busy whatever the batch size. Throws
  /// StopRequest, as Evaluate() does, at the first candidate past the budget or a stop.
  std::vector<ScoredEvaluation> EvaluateMany(const std::vector<Gains>& gains);

  /// The gains of search coordinates y: the exact gains of an evaluated point (or of the
  /// baseline) whose SearchSpace::Encode() y is, bit for bit, else SearchSpace::Decode(y). So a
  /// driver that starts from an evaluated point's coordinates asks for that point again (a
  /// cache hit), not for a neighbour one rounding error away.
  Gains Decode(const double* y) const;
  /// The id of the evaluation of these gains (bit for bit), or -1 if they were not evaluated.
  long IdOf(const Gains& gains) const {
    const auto hit = index_.find(KeyOf(gains));
    return hit == index_.end() ? -1 : hit->second;
  }
  /// True if the baseline's gains are a point of the search space (SearchSpace::Contains):
  /// then the search evaluates them first, as evaluation 0.
  bool baseline_in_space() const { return baseline_in_space_; }

  /// Calls of Evaluate() answered from the cache.
  long cache_hits() const { return cache_hits_; }
  /// Every evaluation so far, by id (without per-scenario metrics and residuals).
  const std::vector<ScoredEvaluation>& history() const { return history_; }

  /// Objectives divided by the scales (see the header comment).
  std::vector<double> Normalized(const std::vector<double>& objectives) const {
    return scoring_.Normalized(objectives);
  }
  /// g(x) for weights w; with `penalize`, plus the constraint penalty.
  double Scalarize(const ScoredEvaluation& r, const std::vector<double>& w, double rho,
                   bool penalize) const;
  /// Constraint j's relative excess (Scoring::Excess).
  double ConstraintExcess(size_t j, double v) const { return scoring_.Excess(j, v); }
  /// Hypervolume of the archive's feasible front in the normalised space.
  double Hypervolume() const;

  /// Called after each evaluation (progress display).
  std::function<void(const TuningProblem&, const ScoredEvaluation&)> on_evaluation;

 private:
  using GainsKey = std::array<std::uint64_t, 6>;
  static GainsKey KeyOf(const Gains& gains);
  std::vector<std::uint64_t> EncodedKey(const double* y) const;
  /// Evaluate(), with the simulation already done when `computed` is not null.
  ScoredEvaluation EvaluateWith(const Gains& gains, bool want_residuals, Evaluation* computed);
  /// The stop token, agreed over the distributor's ranks when there is one.
  bool StopRequested();
  /// Journal::Sync() of the journal, if there is one.
  void SyncJournal();

  const Config config_;  ///< a copy: the problem never refers to its caller's config
  Evaluator evaluator_;
  const Batch* batch_ = nullptr;  ///< the batch, for EvaluateMany's parallel candidates
  Distributor* distributor_ = nullptr;  ///< null: this process alone
  long residual_count_;
  int threads_;
  Journal* journal_;
  SearchSpace space_;
  Scoring scoring_;
  StopToken stop_;
  long next_id_ = 0;
  long replayed_ = 0;
  ScoredEvaluation baseline_;
  ParetoArchive archive_;
  std::map<long, ScoredEvaluation> front_;  ///< the evaluations in the archive, by id
  std::map<GainsKey, long> index_;             ///< gains bits -> id, for the cache
  std::map<std::vector<std::uint64_t>, long> encoded_;  ///< Encode(gains) bits -> id (Decode)
  bool baseline_in_space_ = false;
  std::vector<std::uint64_t> baseline_encoded_;
  std::map<long, std::vector<double>> residuals_;  ///< the residuals of evaluations that have them
  std::vector<ScoredEvaluation> history_;
  long cache_hits_ = 0;
  ResidualSettings residual_settings_;
};

/// True for an objective that is maximised (settled_fraction), minimised as 1 - value.
bool IsMaximized(const std::string& objective);
/// The value a report shows for objective `name` whose minimised form is `f`.
double ReportedObjective(const std::string& name, double f);
/// The value a report holds for objective `name` of `e`: ReportedObjective of the minimised
/// form Scoring gives it, so that a report's point evaluated again compares equal to the
/// report's value bit for bit (for settled_fraction, 1 - (1 - v) is not always v). `name`
/// must be a tuner metric (TunerMetricIndex(name) >= 0).
double ReportedObjectiveOf(const Evaluation& e, const std::string& name);

/// Hypervolume reference point in the normalised space.
constexpr double kHypervolumeReference = 1.1;

/// True if a normalised objective vector lies strictly inside the hypervolume's reference
/// box (so it can add volume).
inline bool InReferenceBox(const std::vector<double>& normalized) {
  for (double v : normalized) {
    if (!(v < kHypervolumeReference)) return false;
  }
  return true;
}

}  // namespace ringtune
