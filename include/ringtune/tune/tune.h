/// \file
/// ringtune::tune: a tuning run from a config to a typed summary (after Ceres's
/// Solver::Options / Solve / Summary). The report module turns a summary into JSON and text;
/// nothing here writes a file except the journal.
///
/// \code
///   ringtune::Config config = ringtune::LoadConfig("builtin:paper_tune");
///   ringtune::TuneOptions options;
///   options.threads = 2;
///   const ringtune::TuneSummary summary = ringtune::Tune(config, options);
///   if (summary.knee >= 0) use(summary.front[summary.knee].record.gains);
/// \endcode
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/tune/drivers.h"
#include "ringtune/tune/problem.h"

namespace ringtune {

/// How to run a search (what is not in the config): threads, SIMD width, stop token, journal,
/// callbacks, distributor and the drivers' SearchOptions. `scales` and `search` change what is
/// searched and `stop` ends the search early; the others do not change the summary, which is
/// the same bits at every thread count, SIMD width and rank count (but for wall_time_s and
/// ranks), and the same for a run resumed from its journal.
///
/// \code
/// std::atomic<bool> stop{false};        // set it from a signal handler to end the search early
/// ringtune::TuneOptions options;
/// options.threads = 4;
/// options.stop = ringtune::StopToken(&stop);
/// options.on_evaluation = [](const ringtune::TuningProblem& p, const ringtune::ScoredEvaluation& e) {
///   std::printf("%ld/%ld %s\n", p.evaluations(), p.budget(), e.feasible ? "feasible" : "");
/// };
/// \endcode
struct TuneOptions {
  int threads = 0;             ///< OpenMP threads for the batch; 0: DefaultThreads()
  StopToken stop;              ///< a set token ends the search with a partial summary
  Journal* journal = nullptr;  ///< journal every evaluation (and replay it on resume)
  /// If not empty (one per objective, each > 0): normalise by these scales instead of the
  /// baseline's objectives (compare: the feed-forward families get the paper reference's).
  std::vector<double> scales;
  /// Called once the batch and the problem are built (the baseline evaluated), before the
  /// search: the batch size and the problem, e.g. for a start line. Called on the calling
  /// thread, as is on_evaluation; an exception thrown by either propagates out of Tune().
  std::function<void(const TuningProblem&, size_t scenarios)> on_start;
  /// Called after every evaluation (e.g. a progress line).
  std::function<void(const TuningProblem&, const ScoredEvaluation&)> on_evaluation;
  /// With a distributor (ringtune-mpi), every rank runs the search in lockstep and each
  /// evaluation is shared out over the ranks (ringtune/eval/distributor.h); the summary is the
  /// same on every rank and, but for wall_time_s and ranks, the same as without.
  Distributor* distributor = nullptr;
  /// The SIMD width of the scenario batches (Batch::set_simd); the results are the same bits at
  /// every width.
  SimdWidth simd = SimdWidth::kAuto;
  /// How the drivers work (validated by Tune(): an invalid field is an InvalidArgument).
  SearchOptions search;
};

/// What the drivers did on a problem (RunTune()'s result; Summarize() makes it a TuneSummary).
struct TuneOutcome {
  std::vector<RunSummary> runs;         ///< every optimiser run, in the order they ran
  bool partial = false;                 ///< interrupted before the drivers finished
  /// kBudget (the budget spent), kInterrupted, or kConverged (budget left, nothing new to
  /// evaluate)
  StopReason stop = StopReason::kNone;
  double wall_time_s = 0.0;             ///< the search's wall time, s (set by Tune())
};

/// One point of a tuned front.
struct FrontPoint {
  ScoredEvaluation record;               ///< the evaluation (gains, aggregate, objectives, ...)
  std::vector<double> normalized;  ///< objectives / scales
  /// The point's objectives Pareto-dominate the baseline's (no worse in all, better in one).
  bool dominates_baseline = false;
  std::vector<std::string> flags;  ///< "diverged:N", "infeasible"
};

/// The result of a tuning run: everything its report says, as C++ values. TuneReportJson()
/// and FrontTable() (ringtune/report/report.h) turn it into the CLI's report and table.
///
/// \code
/// const ringtune::TuneSummary summary = ringtune::Tune(config, options);
/// if (summary.has_knee()) {
///   const ringtune::FrontPoint& knee = summary.front[summary.knee];
///   const ringtune::Gains& tuned = knee.record.gains;   // the gains to fly
///   // knee.record.aggregate[ringtune::MetricIndex("settling_time")], knee.normalized, ...
/// }
/// for (const std::string& w : summary.warnings) std::fprintf(stderr, "%s\n", w.c_str());
/// \endcode
struct TuneSummary {
  Config config;                   ///< the config the run used (its resolved form included)
  int threads = 1;                 ///< OpenMP threads the batch ran on
  long evaluations = 0;            ///< evaluations counted (<= tuner.budget), replayed included
  long replayed = 0;               ///< of which replayed from a journal
  double wall_time_s = 0.0;        ///< the search's wall time, s (varies from run to run)
  int ranks = 0;                   ///< MPI ranks of a distributed run (0: not one; not reported)
  bool partial = false;            ///< a StopToken ended the search before its drivers finished
  /// Why the search ended: kBudget, kInterrupted or kConverged (never kNone).
  StopReason stop = StopReason::kNone;
  ScoredEvaluation baseline;             ///< tuner.baseline on the batch (not counted)
  std::vector<double> scales;      ///< the normalisation: objective i is divided by scales[i]
  std::vector<FrontPoint> front;   ///< the archive, sorted by objectives then id
  int knee = -1;                   ///< index into front, or -1 if no point is feasible
  double hypervolume = 0.0;        ///< of the feasible front, normalised, reference 1.1
  std::vector<RunSummary> runs;    ///< every optimiser run (the baseline's first, if evaluated)
  /// Bound warnings: the knee, or more than a quarter of the feasible front, on a bound of a
  /// searched gain (BoundWarnings); with no feasible point, InfeasibleWarnings.
  std::vector<std::string> warnings;

  /// True if some front point is feasible (then front[knee] is the knee).
  bool has_knee() const { return knee >= 0; }
};

/// Runs the search on the problem: the baseline first (evaluation 0, when it is a point of the
/// search space), the seeded design, then the drivers of tuner.drivers in their order:
/// NLopt's first and adaptive passes, the front refinement, and Ceres (if listed and enabled)
/// from the knee of the archive so far, after the refinement when it is listed after nlopt and
/// right after the design when it is listed first; then the top-up. NLopt gets the budget less
/// Ceres' share and the refinement's, Ceres min(budget/4, (2n+2)(max_iterations+1))
/// evaluations. The outcome's stop is never kNone.
TuneOutcome RunTune(TuningProblem* problem, const SearchOptions& options = SearchOptions());

/// The seeded design's size for a budget of `budget` evaluations over n searched gains:
/// initial_design · budget, but at least initial_design_per_gain · n points, up to a quarter
/// of the budget (the floor applies only when initial_design > 0). The design is the
/// refinement's first training set: with too few points per gain its model, and the front it
/// breeds from, start too thin (docs/tuning.md, "How the search spends the budget").
/// The floor can take the design past initial_design · budget, and with the refinement's
/// share past the validator's initial_design + refine <= 0.9: NLopt then gets what the two
/// leave, but always its first run of 3n + 3 evaluations (RunTune).
long DesignSize(const TunerSpec& t, long budget, int n);

/// The adaptive allocation: of `left` evaluations, run i gets left * gain_i / sum of the
/// positive gains (at least min_run); a run whose gain is 0 (or negative, or NaN) gets 0.
/// The shares may add up to more than `left`: the runs are taken in order until it is spent.
std::vector<long> AdaptiveShares(const std::vector<double>& gains, long left, long min_run);

/// The knee rule: among the feasible front points with the most settled scenarios (and of
/// those, the ones that dominate the baseline, if any do), the one nearest (Euclidean) to the
/// ideal point 0 in the normalised objective space (ties: the lower index); -1 if no point is
/// feasible. Index into the archive's entries.
int KneeOf(const TuningProblem& problem);

/// The knee rule's candidates among `n` front points: the feasible ones with the most settled
/// scenarios and, of those, the ones that dominate the baseline if any do. KneeOf() takes the
/// nearest of them to the ideal point; `pick` explains its choice with the counts.
struct KneeCandidates {
  std::vector<size_t> index;   ///< the candidates, ascending
  size_t feasible = 0;         ///< the feasible points
  long most_settled = -1;      ///< the most scenarios a feasible point settles (-1: none is)
  size_t settle_most = 0;      ///< the feasible points that settle most_settled
  bool any_dominates = false;  ///< whether one of those dominates the baseline
};
/// KneeCandidates of points 0..n-1 given by `feasible`, `settled` and `dominates` (of the
/// baseline, on every objective).
KneeCandidates KneeCandidatesOf(size_t n, const std::function<bool(size_t)>& feasible,
                                const std::function<long(size_t)>& settled,
                                const std::function<bool(size_t)>& dominates);

/// A searched coordinate within this share of its range (in the search coordinates) of a bound
/// is "on" that bound.
constexpr double kOnBoundTolerance = 1e-3;

/// Warnings for a summarised front: the knee on a bound of a searched gain, or more than a
/// quarter of the feasible front on the same bound, each naming the gain and the bound to
/// widen, e.g. "the knee has k2 = 50 at its maximum: widen tuner.bounds.k2.max (50)".
std::vector<std::string> BoundWarnings(const SearchSpace& space, const TuneSummary& summary);

/// Warnings for a search none of whose evaluations meets every constraint (none otherwise):
/// each constraint with the best value reached and whether any point met it alone, then the
/// evaluation of the least total normalised violation, its constrained values and its searched
/// gains (at full precision, e.g. for `evaluate --gains`).
std::vector<std::string> InfeasibleWarnings(const TuningProblem& problem);

/// The summary of a problem after RunTune(): bound warnings, then InfeasibleWarnings().
TuneSummary Summarize(const TuningProblem& problem, const TuneOutcome& outcome, int threads);

/// The whole tuning run: builds the Batch of `config` (at options.simd), the TuningProblem
/// (evaluating the baseline), runs RunTune() and summarises. Exactly tuner.budget distinct
/// gain vectors are evaluated unless the search converges first or options.stop is set (then
/// `partial`). The summary is bit-identical at every thread count and SIMD width (but for
/// wall_time_s).
///
/// Throws InvalidArgument if options.search is not valid (SearchOptions::IsValid()), the
/// journal's OutputError, ResumeError or IoError, and any exception from a callback.
///
/// `config` must be validated (LoadConfig(), or Resolve() after an edit).
///
/// \code
/// ringtune::Config config = ringtune::LoadConfig("builtin:paper_tune", {"tuner.budget=60"});
/// ringtune::TuneOptions options;
/// options.threads = 2;
/// const ringtune::TuneSummary summary = ringtune::Tune(config, options);
/// std::printf("%zu front points, hypervolume %.4f\n", summary.front.size(), summary.hypervolume);
/// \endcode
TuneSummary Tune(const Config& config, const TuneOptions& options = {});

/// The header a journal of this config must start with (what a resume must match): the
/// journal format, the resolved config, ToolJson() and BuildId().
nlohmann::json JournalHeader(const Config& config);

}  // namespace ringtune
