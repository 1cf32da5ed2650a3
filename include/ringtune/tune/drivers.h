/// \file
/// The optimiser drivers. Each runs on a TuningProblem (which counts, archives and journals
/// every evaluation) within a share of its budget, and returns one summary per optimiser run.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ringtune/tune/problem.h"
#include "ringtune/tune/search_options.h"

namespace ringtune {

/// One optimiser run.
struct RunSummary {
  DriverKind driver = DriverKind::kNlopt;  ///< the driver (kDesign also for the baseline's run)
  std::string algorithm;           ///< the NLopt algorithm, or "LEVENBERG_MARQUARDT"
  std::vector<double> weights;     ///< Chebyshev weights (empty for Ceres)
  long start = 0;                  ///< multi-start index
  double best_value = 0.0;         ///< best scalarised value (Ceres: final cost 0.5 |r|^2)
  long best_id = -1;               ///< evaluation id of the best point
  Gains best_gains;                ///< the gains of best_id
  StopReason stop = StopReason::kNone;  ///< why the run ended early, if it did
  /// The optimiser's own termination text (NLopt's result, Ceres' termination and message),
  /// or StopReasonName(stop) when the run was stopped.
  std::string termination;
  long evaluations = 0;            ///< new evaluations the run made (cache hits not counted)
};

/// What one driver call did: its runs, and whether the whole search must stop.
struct DriverResult {
  std::vector<RunSummary> runs;         ///< one per optimiser run, in order
  StopReason stop = StopReason::kNone;  ///< kBudget or kInterrupted ends the search
};

/// True if the NLopt algorithm takes inequality constraints natively.
bool NloptHasNativeConstraints(const std::string& algorithm);

/// The Chebyshev weight vectors of the search: the simplex lattice of tuner.scalarization
/// .divisions, each pulled tuner.scalarization.centroid_pull of the way to the centroid.
std::vector<std::vector<double>> SearchWeights(const TunerSpec& tuner);

/// One NLopt run and why it ended.
struct NloptRun {
  RunSummary summary;                   ///< the run
  StopReason stop = StopReason::kNone;  ///< kBudget or kInterrupted: the search must stop
};

/// One NLopt run for weights `w` and multi-start index `start`, spending at most `share` new
/// evaluations. Start 0 begins at the evaluated point best for `w`; start s > 0 at a seeded
/// uniform point (stream `run_index`).
NloptRun RunNloptOnce(TuningProblem* problem, const std::vector<double>& w, long start,
                      long run_index, long share, const SearchOptions& options = SearchOptions());

/// One NLopt run per (weight vector, start), sharing `budget` evaluations equally. Stops early
/// (returning the runs so far) when the problem's budget is spent or a stop was requested.
DriverResult RunNlopt(TuningProblem* problem, long budget,
                      const SearchOptions& options = SearchOptions());

/// Evaluates `candidates` (TuningProblem::EvaluateMany), adding the new evaluations to
/// summary->evaluations. On a StopRequest, records its reason in *summary and *out and returns
/// false. The batch step of the design and the refinement.
bool EvaluateCandidates(TuningProblem* problem, const std::vector<Gains>& candidates,
                        RunSummary* summary, DriverResult* out);

/// A seeded Latin-hypercube design of `count` points over the search space (in the search
/// coordinates: log for a log-scale gain). Stream `stream` selects an independent design of the
/// same seed (0: the initial design; the top-up uses others).
DriverResult RunDesign(TuningProblem* problem, long count, std::uint64_t stream = 0);

/// Front refinement: `count` new evaluations bred from the front points inside the
/// hypervolume's reference box (or, while no point is feasible, from the least violating
/// ones), in parallel batches, with global slots drawn over the whole box (see
/// refine_driver.cc). Stream `stream` selects an independent sequence of draws of the same
/// seed. Each local candidate is the one of options.screen_draws draws that cubic RBF
/// surrogates of the objectives and the constraints rank best: predicted feasible, then the
/// most hypervolume added; 1 turns the screen off. @pre options.IsValid().
DriverResult RunRefine(TuningProblem* problem, long count, std::uint64_t stream = 0,
                       const SearchOptions& options = SearchOptions());

/// Ceres logs through glog. The library never sets glog up (Ceres runs with logging_type
/// SILENT and no progress output, so it has nothing to say below a warning); a host program
/// that has not set glog up itself and wants no word from it calls this once: it initialises
/// glog with nothing below FATAL logged and no log files. A host that initialised glog keeps
/// its settings. The ringtune CLI, ringtune-mpi and the Python package call it.
void QuietCeresLogging();

/// One Ceres Levenberg-Marquardt run from `start`, at most `budget` evaluations.
DriverResult RunCeres(TuningProblem* problem, const Gains& start, long budget);

}  // namespace ringtune
