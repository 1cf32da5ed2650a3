// The optimiser drivers. Each runs on a TuningProblem (which counts, archives and journals
// every evaluation) and returns one summary per optimiser run.
#pragma once

#include <string>
#include <vector>

#include "tuner/problem.h"

namespace ringtune {

struct RunSummary {
  std::string driver;              ///< "nlopt" or "ceres"
  std::string algorithm;
  std::vector<double> weights;     ///< Chebyshev weights (empty for Ceres)
  long start = 0;                  ///< multi-start index
  double best_value = 0.0;         ///< best scalarised value (Ceres: final cost 0.5 |r|^2)
  long best_id = -1;               ///< evaluation id of the best point
  Gains best_gains;
  std::string termination;         ///< NLopt result / Ceres termination / budget / interrupted
  long evaluations = 0;
};

/// True if the NLopt algorithm takes inequality constraints natively.
bool NloptHasNativeConstraints(const std::string& algorithm);

/// One NLopt run per (weight vector, start), sharing `budget` evaluations equally. Stops early
/// (returning the runs so far) when the problem's budget is spent or the run is interrupted;
/// *stopped says which ("" if neither).
std::vector<RunSummary> RunNlopt(TuningProblem* problem, long budget, std::string* stopped);

/// One Ceres Levenberg-Marquardt run from `start`, at most `budget` evaluations.
RunSummary RunCeres(TuningProblem* problem, const Gains& start, long budget, std::string* stopped);

}  // namespace ringtune
