// The tuning problem every driver sees: a search space over the gains and one checking,
// counting, journaling evaluation wrapper around the scenario batch (after pagmo's problem).
//
// Normalisation. Objective i is normalised as f_i / s_i with s_i = the baseline gains' value
// of that objective on the same batch, or 1 (in the metric's unit) where the baseline's value
// is 0. So 1 means "as bad as the baseline" and the ideal point is 0 (every metric is >= 0).
// The scalarised objective of weight vector w is the augmented Chebyshev
//   g(x) = max_i w_i f_i(x)/s_i + rho * sum_i w_i f_i(x)/s_i,
// plus, for an algorithm without native constraints, the penalty
//   100 * sum_j max(0, (c_j(x) - max_j) / max(max_j, 1e-9)).
// The hypervolume is computed in the same normalised space with the reference point 1.1 in
// every coordinate (10 % worse than the baseline).
#pragma once

#include <atomic>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "tuner/batch.h"
#include "tuner/config.h"
#include "tuner/pareto.h"

namespace ringtune {

/// The searched gains and their bounds. y is the optimiser's coordinate: log(gain) for a
/// log-scale gain, the gain itself otherwise.
class SearchSpace {
 public:
  SearchSpace(const TunerSpec& tuner, const Gains& config_gains);

  int dim() const { return static_cast<int>(free_.size()); }
  const std::vector<int>& free_gains() const { return free_; }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  /// The gains of y (clamped into the bounds); gains not searched are fixed or the config's.
  Gains Decode(const double* y) const;
  /// y of the given gains, clipped into the bounds.
  std::vector<double> Encode(const Gains& g) const;
  /// The gains every point starts from (fixed values applied to the config's gains).
  const Gains& base() const { return base_; }

 private:
  Gains base_;
  std::vector<int> free_;
  std::vector<bool> log_;
  std::vector<double> lower_, upper_;
};

/// One evaluated gains vector.
struct EvalRecord {
  long id = -1;                       ///< evaluation index, from 0
  Gains gains;
  std::vector<double> aggregate;      ///< kNumMetrics, registry order
  std::vector<double> objectives;     ///< tuner.objectives order
  std::vector<double> constraints;    ///< tuner.constraints order: the constrained metric
  double violation = 0.0;             ///< sum of relative constraint excesses
  bool feasible = true;
  long settled = 0;
  long diverged = 0;
  std::vector<double> residuals;      ///< only for Ceres evaluations
};

/// Archive decision vectors hold the six gains in registry order, with "no v_ref cap" (+inf)
/// stored as the finite marker -1 (the archive compares finite vectors).
std::vector<double> ArchiveVector(const Gains& g);
/// The gains of an archive entry (the inverse of ArchiveVector).
Gains GainsOfEntry(const ArchiveEntry& e);

/// Thrown out of Evaluate() when the budget is spent or the run is interrupted.
struct StopRequest {
  enum Kind { kBudget, kInterrupted } kind;
};

/// Set by the SIGINT handler; checked before each evaluation.
extern std::atomic<bool> g_interrupted;

/// The append-only evaluation journal used by --resume: one JSON line per finished
/// evaluation, flushed (and fsync'ed) as it is written. A truncated last line (a kill
/// mid-write) is dropped on replay.
class Journal {
 public:
  /// Opens `path`. With resume, loads its records (checking the header against `header`)
  /// and truncates a torn last line; without, starts a new file with `header`.
  Journal(const std::string& path, const nlohmann::json& header, bool resume);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  const std::string& path() const { return path_; }
  /// The records read on resume, in order.
  const std::vector<nlohmann::json>& replay() const { return replay_; }
  void Append(const nlohmann::json& record);

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  std::vector<nlohmann::json> replay_;
};

/// What the problem evaluates: gains -> an Evaluation (aggregate, counts and, when asked,
/// residuals). The default is the scenario batch; tests substitute analytic functions.
using Evaluator = std::function<Evaluation(const Gains& gains, bool want_residuals)>;

class TuningProblem {
 public:
  /// Evaluates over `batch` on `threads` threads.
  TuningProblem(const Config& config, const Batch& batch, int threads, Journal* journal);
  /// Evaluates with `evaluator`, whose residual vectors have `residual_count` entries.
  TuningProblem(const Config& config, Evaluator evaluator, long residual_count, int threads,
                Journal* journal);

  const Config& config() const { return config_; }
  const SearchSpace& space() const { return space_; }
  const ParetoArchive& archive() const { return archive_; }
  const std::vector<double>& scales() const { return scales_; }
  const EvalRecord& baseline() const { return baseline_; }
  long evaluations() const { return next_id_; }
  long budget() const { return budget_; }
  long remaining() const { return budget_ - next_id_; }
  long replayed() const { return replayed_; }
  int threads() const { return threads_; }
  const ResidualSettings& residual_settings() const { return residual_settings_; }
  /// Residuals of one evaluation with want_residuals: every scenario's, stacked.
  long residual_count() const { return residual_count_; }
  /// Lowers the budget so that at most `n` more evaluations happen (for a driver's share).
  void LimitRemaining(long n) { budget_ = std::min(budget_, next_id_ + n); }
  /// Restores the configured budget.
  void RestoreBudget() { budget_ = config_.tuner.budget; }

  /// Scores gains over the batch. Every call is one evaluation: counted, archived, journaled.
  /// Throws StopRequest when the budget is spent or an interrupt is pending.
  EvalRecord Evaluate(const Gains& gains, bool want_residuals = false);

  /// Objectives divided by the scales (see the header comment).
  std::vector<double> Normalized(const std::vector<double>& objectives) const;
  /// g(x) for weights w; with `penalize`, plus the constraint penalty.
  double Scalarize(const EvalRecord& r, const std::vector<double>& w, double rho,
                   bool penalize) const;
  /// Hypervolume of the archive's feasible front in the normalised space.
  double Hypervolume() const;

  /// Called after each evaluation (progress display).
  std::function<void(const TuningProblem&, const EvalRecord&)> on_evaluation;

 private:
  EvalRecord Score(const Gains& gains, long id, const Evaluation& e) const;

  const Config& config_;
  Evaluator evaluator_;
  long residual_count_;
  int threads_;
  Journal* journal_;
  SearchSpace space_;
  long budget_;
  long next_id_ = 0;
  long replayed_ = 0;
  std::vector<int> objective_index_, constraint_index_;
  std::vector<double> scales_;
  EvalRecord baseline_;
  ParetoArchive archive_;
  ResidualSettings residual_settings_;
};

/// Hypervolume reference point in the normalised space.
constexpr double kHypervolumeReference = 1.1;

}  // namespace ringtune
