// Front refinement: batches of candidates bred from the front's points inside the
// hypervolume's reference box, evaluated as parallel candidates.
//
// Each batch ranks the feasible front points inside the box by their exclusive hypervolume
// contribution (the volume only they dominate), largest first. Candidate i of the batch takes
// parent p = ranked[i mod K] (K = min(ranked, batch)) and, in the search coordinates
// (log(gain) for a log-scale gain),
//   y = y_p + 0.5 (y_a - y_b) + sigma * range * z,
// with a, b two other ranked points drawn at random and z a standard normal vector (a
// differential-evolution step, whose length follows the spread of the front, plus a small
// Gaussian one), clipped to the bounds. sigma falls linearly with the share of the budget
// spent, from 0.05 at the first evaluation to 0.01 at the last: wide steps while the front
// is young, fine ones at the end (measured on paper_tune against a fixed 0.02: as good or
// better at budgets 200 and 400 on seeds 1 to 3, see the README). With fewer than three points in the box, the parents
// are all feasible front points, nearest the ideal point first, and the step is 0.05 * range
// * z alone. A batch is 8 candidates whatever the thread count, so the result is the same at
// every thread count. Every draw comes from UniformDraw(seed ^ tag, .,.):
// the candidates depend on tuner.seed, the stream and the archive, and on nothing else.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "ringtune/eval/scenarios.h"
#include "ringtune/tune/drivers.h"

namespace ringtune {

namespace {

/// Candidates per batch.
constexpr long kRefineBatch = 8;

/// The Gaussian step's scale (a fraction of each coordinate's range) at the start and at the
/// end of the budget.
constexpr double kSigmaStart = 0.05;
constexpr double kSigmaEnd = 0.01;

/// Indices into the archive's entries of the feasible points inside the reference box, by
/// exclusive hypervolume contribution (largest first; ties: lower index).
std::vector<size_t> RankedParents(const TuningProblem& p) {
  const auto& entries = p.archive().entries();
  std::vector<size_t> inside;
  std::vector<std::vector<double>> pts;
  for (size_t i = 0; i < entries.size(); ++i) {
    if (!entries[i].feasible) continue;
    std::vector<double> f = p.Normalized(entries[i].f);
    if (!InReferenceBox(f)) continue;
    inside.push_back(i);
    pts.push_back(std::move(f));
  }
  if (pts.size() < 3) {
    // Too few to breed from: every feasible front point, nearest the ideal point first.
    std::vector<std::pair<double, size_t>> by_distance;
    for (size_t i = 0; i < entries.size(); ++i) {
      if (!entries[i].feasible) continue;
      double d2 = 0.0;
      for (double v : p.Normalized(entries[i].f)) d2 += v * v;
      by_distance.emplace_back(d2, i);
    }
    std::stable_sort(by_distance.begin(), by_distance.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<size_t> all;
    for (const auto& [d2, i] : by_distance) all.push_back(i);
    return all;
  }
  const std::vector<double> ref(pts.front().size(), kHypervolumeReference);
  const double all = Hypervolume(pts, ref);
  std::vector<double> contribution(pts.size());
  std::vector<std::vector<double>> others;
  for (size_t k = 0; k < pts.size(); ++k) {
    others.assign(pts.begin(), pts.end());
    others.erase(others.begin() + static_cast<long>(k));
    contribution[k] = all - Hypervolume(others, ref);
  }
  std::vector<size_t> order(pts.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return contribution[a] > contribution[b]; });
  std::vector<size_t> ranked;
  for (size_t k : order) ranked.push_back(inside[k]);
  return ranked;
}

}  // namespace

DriverResult RunRefine(TuningProblem* problem, long count, std::uint64_t stream) {
  const TunerSpec& t = problem->config().tuner;
  const SearchSpace& space = problem->space();
  const int d = space.dim();
  DriverResult out;
  RunSummary summary;
  summary.driver = DriverKind::kRefine;
  summary.algorithm = "front_differential";
  summary.start = static_cast<long>(stream);
  if (count <= 0 || d == 0) return out;
  const std::uint64_t seed =
      static_cast<std::uint64_t>(t.seed) ^ (0x726566696e65ULL + 0x9E3779B97F4A7C15ULL * stream);
  // A fixed batch, not one sized by the thread count: the archive each batch breeds from
  // must not depend on it.
  const long batch = kRefineBatch;
  std::uint64_t draw = 0;
  auto uniform = [&](std::uint64_t k) { return UniformDraw(seed, draw, k); };
  long made = 0;
  int idle = 0;
  while (made < count) {
    const std::vector<size_t> ranked = RankedParents(*problem);
    if (ranked.empty()) break;  // nothing to breed from
    const bool differential = ranked.size() >= 3;
    const auto& entries = problem->archive().entries();
    std::vector<std::vector<double>> ys;  // the ranked parents, in the search coordinates
    for (size_t r : ranked) ys.push_back(space.Encode(problem->front_record(entries[r].id).gains));
    const long size = std::min(batch, count - made);
    const size_t k_parents = std::min<size_t>(ranked.size(), static_cast<size_t>(size));
    std::vector<Gains> candidates;
    for (long i = 0; i < size; ++i, ++draw) {
      const size_t parent = static_cast<size_t>(i) % k_parents;
      const std::vector<double>& yp = ys[parent];
      std::vector<double> step(d, 0.0);
      if (differential) {
        // a, b: two distinct ranked points other than the parent.
        const size_t n = ranked.size();
        size_t a = std::min(n - 1, static_cast<size_t>(uniform(0) * static_cast<double>(n)));
        while (a == parent) a = (a + 1) % n;
        size_t b = std::min(n - 1, static_cast<size_t>(uniform(1) * static_cast<double>(n)));
        while (b == parent || b == a) b = (b + 1) % n;
        for (int j = 0; j < d; ++j) step[j] = 0.5 * (ys[a][j] - ys[b][j]);
      }
      const double spent = static_cast<double>(problem->evaluations()) /
                           static_cast<double>(std::max(1L, problem->budget()));
      const double sigma =
          differential ? kSigmaStart + (kSigmaEnd - kSigmaStart) * std::min(1.0, spent) : 0.05;
      std::vector<double> y(d);
      for (int j = 0; j < d; ++j) {
        // Box-Muller from two uniforms per coordinate.
        const double u1 = std::max(uniform(2 + 2 * static_cast<std::uint64_t>(j)), 1e-300);
        const double u2 = uniform(3 + 2 * static_cast<std::uint64_t>(j));
        const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
        const double range = space.upper()[j] - space.lower()[j];
        y[j] = std::clamp(yp[j] + step[j] + sigma * range * z, space.lower()[j],
                          space.upper()[j]);
      }
      candidates.push_back(space.Decode(y.data()));
    }
    const long before = problem->evaluations();
    if (!EvaluateCandidates(problem, candidates, &summary, &out)) break;
    const long added = problem->evaluations() - before;
    made += added;
    idle = added == 0 ? idle + 1 : 0;
    if (idle > 3) break;  // the front breeds only points already evaluated
  }
  if (summary.termination.empty()) summary.termination = "complete";
  out.runs.push_back(summary);
  return out;
}

}  // namespace ringtune
