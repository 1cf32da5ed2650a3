// The seeded space-filling start: a Latin hypercube over the search space.
//
// Point i of an n-point design has coordinate j at (perm_j[i] + u_ij) / n of the way across the
// bounds of gain j (in the search coordinates: log(gain) for a log-scale gain), where perm_j is
// a Fisher-Yates shuffle of 0..n-1 and u_ij a uniform draw, both from the counter-based stream
// UniformDraw(seed ^ tag(stream), ., .). So each of the n equal slices of every gain's range
// holds exactly one point, and the design depends on tuner.seed and nothing else.
#include <algorithm>
#include <cstdint>
#include <numeric>
#include <vector>

#include "ringtune/eval/scenarios.h"
#include "ringtune/tune/drivers.h"

namespace ringtune {

bool EvaluateCandidates(TuningProblem* problem, const std::vector<Gains>& candidates,
                        RunSummary* summary, DriverResult* out) {
  const long before = problem->evaluations();
  try {
    problem->EvaluateMany(candidates);
  } catch (const StopRequest& s) {
    summary->evaluations += problem->evaluations() - before;
    summary->stop = s.reason;
    summary->termination = StopReasonName(s.reason);
    out->stop = s.reason;
    return false;
  }
  summary->evaluations += problem->evaluations() - before;
  return true;
}

DriverResult RunDesign(TuningProblem* problem, long count, std::uint64_t stream) {
  const TunerSpec& t = problem->config().tuner;
  const SearchSpace& space = problem->space();
  const int d = space.dim();
  DriverResult out;
  RunSummary summary;
  summary.driver = DriverKind::kDesign;
  summary.algorithm = "latin_hypercube";
  summary.start = static_cast<long>(stream);
  if (count <= 0 || d == 0) return out;
  const std::uint64_t seed =
      static_cast<std::uint64_t>(t.seed) ^ (0x6c6873ULL + 0x9E3779B97F4A7C15ULL * stream);

  // perm[j]: the slice of gain j that point i takes.
  std::vector<std::vector<long>> perm(d, std::vector<long>(count));
  for (int j = 0; j < d; ++j) {
    std::iota(perm[j].begin(), perm[j].end(), 0L);
    for (long k = count - 1; k > 0; --k) {
      const double u = UniformDraw(seed, static_cast<std::uint64_t>(j),
                                   static_cast<std::uint64_t>(k));
      const long r = std::min(k, static_cast<long>(u * static_cast<double>(k + 1)));
      std::swap(perm[j][k], perm[j][r]);
    }
  }
  std::vector<double> y(d);
  std::vector<Gains> points;
  for (long i = 0; i < count; ++i) {
    for (int j = 0; j < d; ++j) {
      const double u = UniformDraw(seed ^ 0x5a5a5a5aULL, static_cast<std::uint64_t>(i),
                                   static_cast<std::uint64_t>(j));
      const double frac = (static_cast<double>(perm[j][i]) + u) / static_cast<double>(count);
      y[j] = space.lower()[j] + (space.upper()[j] - space.lower()[j]) * frac;
    }
    points.push_back(space.Decode(y.data()));
  }
  // The points are independent: evaluated as batches of candidates in parallel, in chunks so
  // that progress and a stop request are seen between them.
  const size_t chunk = static_cast<size_t>(std::max(1, problem->threads())) * 8;
  for (size_t first = 0; first < points.size(); first += chunk) {
    const std::vector<Gains> part(points.begin() + first,
                                  points.begin() + std::min(points.size(), first + chunk));
    if (!EvaluateCandidates(problem, part, &summary, &out)) break;
  }
  if (summary.termination.empty()) summary.termination = "complete";
  out.runs.push_back(summary);
  return out;
}

}  // namespace ringtune
