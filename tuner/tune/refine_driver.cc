// Front refinement: batches of candidates bred from the front, screened by surrogates of the
// objectives and the constraints, evaluated as parallel candidates.
//
// Parents. While some evaluated point is feasible, the parents are the front's points inside
// the hypervolume's reference box, ranked by exclusive hypervolume contribution (the volume
// only they dominate), largest first; with fewer than three in the box, every front point,
// nearest the ideal point first. While no point is feasible, they are the infeasible_parents
// evaluations of the least total constraint violation: the refinement breeds towards
// feasibility instead of waiting for a random point to be feasible.
//
// Local slots. Slot i of a batch takes parent p = ranked[i mod K] (K = min(parents, batch))
// and, in the search coordinates (log(gain) for a log-scale gain),
//   y = y_p + 0.5 (y_a - y_b) + sigma * range * z,
// with a, b two other parents drawn at random and z a standard normal vector (a
// differential-evolution step, whose length follows the spread of the front, plus a small
// Gaussian one), clipped to the bounds. sigma falls linearly with the share of the budget
// spent, from sigma_start to sigma_end: wide steps while the front is young, fine ones at the
// end. With fewer than three parents the step is sigma_few_parents * range * z alone. The
// names are SearchOptions' fields (ringtune/tune/search_options.h), which hold the defaults.
//
// Global slots. Up to global_slots slots of a batch draw global_draws uniform points over the
// whole box instead, and keep the best by an optimistic prediction (a lower confidence bound
// that widens with the distance from the training points, Screen::Predict): a region no
// parent is near still gets evaluated when the model cannot rule it out. The slots go to the
// global draws in proportion to how often each kind of slot's candidates joined the front
// (Laplace's rule on both), with one global slot at least, and none once half the budget is
// spent.
//
// The screen. Each local slot draws screen_draws children and keeps one. A
// draw predicted feasible (predicted total violation <= feasible_slack) comes first; of
// those, the one whose predicted objectives add the most hypervolume to the front, the
// batch's earlier picks included as if their predictions were true (so that a batch spreads
// out), else the one nearest to being non-dominated; of draws predicted infeasible, the one
// of the least predicted violation. While nothing is feasible, the least predicted violation
// decides. Each objective has its own cubic RBF (RbfSurrogate) of log(min(normalised objective,
// surrogate_clip) + surrogate_floor), fitted to the surrogate_points evaluations nearest the front (an infeasible one
// counting as farther by its violation), over the search coordinates scaled to [0, 1] and
// stretched by that objective's own scale per coordinate, refitted once per batch. The scales
// are relearned every relearn_every batches up to batch 8 relearn_every and then, after batch
// b, b / 4 batches later (a geometric schedule: the scales settle as the training points do,
// and the relearnings cost a share of the run that falls with the budget), by the
// leave-one-out error (LearnRbfScales) over
// the scale_probes training points nearest the front: a gain an objective hardly depends on
// is shrunk, one it is sharp in is stretched. One more RBF, over the unscaled coordinates,
// models every constraint's relative excess.
//
// A batch is refine_batch candidates whatever the thread count, so the result is the same at every
// thread count. Every draw comes from UniformDraw(seed ^ tag, .,.): the candidates depend on
// tuner.seed, the stream and the archive, and on nothing else.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include "ringtune/eval/scenarios.h"
#include "ringtune/tune/drivers.h"
#include "ringtune/tune/search_options.h"
#include "tuner/tune/contribution_cache.h"
#include "tuner/tune/surrogate.h"

namespace ringtune {

namespace {

/// Indices of at most k of the points spread over them: each objective's best point first
/// (in objective order; ties: the lower index), then, one at a time, the point farthest
/// (Euclidean) from those taken (ties: the lower index). All of them, in order, if n <= k.
std::vector<size_t> SpreadSubset(const std::vector<std::vector<double>>& pts, size_t k) {
  std::vector<size_t> out;
  const size_t n = pts.size();
  if (n <= k) {
    out.resize(n);
    std::iota(out.begin(), out.end(), size_t{0});
    return out;
  }
  std::vector<char> taken(n, 0);
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  // take(t) also finds, in the same pass, the point farthest from those taken after it.
  size_t far = n;
  auto take = [&](size_t t) {
    taken[t] = 1;
    out.push_back(t);
    far = n;
    const std::vector<double>& pt = pts[t];
    for (size_t i = 0; i < n; ++i) {
      if (taken[i]) continue;
      const std::vector<double>& pi = pts[i];
      double d2 = 0.0;
      for (size_t j = 0; j < pi.size(); ++j) d2 += (pi[j] - pt[j]) * (pi[j] - pt[j]);
      nearest[i] = std::min(nearest[i], d2);
      if (far == n || nearest[i] > nearest[far]) far = i;
    }
  };
  for (size_t j = 0; j < pts.front().size() && out.size() < k; ++j) {
    size_t best = 0;
    for (size_t i = 1; i < n; ++i) {
      if (pts[i][j] < pts[best][j]) best = i;
    }
    if (!taken[best]) take(best);
  }
  while (out.size() < k) take(far);
  std::sort(out.begin(), out.end());
  return out;
}

/// The archive's entries the refinement works with (indices, in entry order): all of them, or
/// a spread subset of SearchOptions::max_front in the normalised objective space, so that a
/// batch costs the same however large the front grows.
std::vector<size_t> WorkingFront(const TuningProblem& p, const SearchOptions& o) {
  const auto& entries = p.archive().entries();
  std::vector<std::vector<double>> pts;
  pts.reserve(entries.size());
  for (const ArchiveEntry& e : entries) pts.push_back(p.Normalized(e.f));
  return SpreadSubset(pts, static_cast<size_t>(o.max_front));
}

/// Indices into the archive's entries of the feasible points inside the reference box, by
/// exclusive hypervolume contribution (largest first; ties: lower index).
/// `working`: WorkingFront(p, .); `cache`: the contributions of the last batch's parents.
std::vector<size_t> RankedParents(const TuningProblem& p, const std::vector<size_t>& working,
                                  ContributionCache* cache) {
  const auto& entries = p.archive().entries();
  if (!p.archive().has_feasible()) return {};  // the infeasible phase: see LeastViolating
  std::vector<size_t> inside;
  std::vector<long> ids;
  std::vector<std::vector<double>> pts;
  for (size_t i : working) {
    if (!entries[i].feasible) continue;
    std::vector<double> f = p.Normalized(entries[i].f);
    if (!InReferenceBox(f)) continue;
    inside.push_back(i);
    ids.push_back(entries[i].id);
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
  const std::vector<double> contribution = cache->Contributions(ids, pts, ref);
  std::vector<size_t> order(pts.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return contribution[a] > contribution[b]; });
  std::vector<size_t> ranked;
  for (size_t k : order) ranked.push_back(inside[k]);
  return ranked;
}

/// Parents while no point is feasible: ids of the SearchOptions::infeasible_parents evaluations
/// of the least total constraint violation (ties: the lower id), least first.
std::vector<long> LeastViolating(const TuningProblem& p, const SearchOptions& o) {
  std::vector<std::pair<double, long>> by_violation;
  for (const ScoredEvaluation& e : p.history()) {
    if (std::isfinite(e.violation)) by_violation.emplace_back(e.violation, e.id);
  }
  const size_t k = std::min(static_cast<size_t>(o.infeasible_parents), by_violation.size());
  std::partial_sort(by_violation.begin(), by_violation.begin() + static_cast<long>(k),
                    by_violation.end());
  std::vector<long> ids;
  for (size_t i = 0; i < k; ++i) ids.push_back(by_violation[i].second);
  return ids;
}

/// The coordinate search's steps (powers of 2) when the scales are relearned (see the top of
/// this file for when).
const std::vector<double> kScaleSteps = {1.0, 0.5, 0.25};
const std::vector<double> kRescaleSteps = {0.5, 0.25};  ///< from the last batch's scales

double SquaredDistance(const std::vector<double>& a, const std::vector<double>& b) {
  double d2 = 0.0;
  for (size_t j = 0; j < a.size(); ++j) d2 += (a[j] - b[j]) * (a[j] - b[j]);
  return d2;
}

/// The surrogate screen: a cubic RBF over the search coordinates scaled to [0, 1], fitted to
/// the SearchOptions::surrogate_points evaluations nearest the front (by how far, in the model's log space,
/// the front's nearest point leads them on their worst objective).
class Screen {
 public:
  /// `scales`: each objective's coordinate scales, carried from batch to batch; relearned
  /// from them when `relearn`. `working`: WorkingFront(p, o). `modelled`: the history's
  /// objectives in the model's space (empty where not finite), carried from batch to batch and
  /// extended here to the whole history (the scales of Normalized() are fixed, so an entry
  /// never changes).
  Screen(const TuningProblem& p, const SearchOptions& o, const std::vector<size_t>& working,
         std::vector<std::vector<double>>* scales, std::vector<std::vector<double>>* modelled,
         bool relearn)
      : p_(p), o_(o) {
    const SearchSpace& space = p.space();
    const auto& entries = p.archive().entries();
    // The working front in the model's space, one row of `width` after another.
    const size_t width = p.scales().size();
    std::vector<double> front;
    front.reserve(working.size() * width);
    for (size_t i : working) {
      for (double v : p.Normalized(entries[i].f)) front.push_back(ToModel(v));
    }
    const size_t fronts = width > 0 ? front.size() / width : 0;
    const auto& history = p.history();
    for (size_t k = modelled->size(); k < history.size(); ++k) {
      const ScoredEvaluation& e = history[k];
      std::vector<double> z;
      if (!e.objectives.empty()) {
        z = p.Normalized(e.objectives);
        bool finite = true;
        for (double& v : z) {
          finite = finite && std::isfinite(v);
          v = ToModel(v);
        }
        if (!finite) z.clear();
      }
      modelled->push_back(std::move(z));
    }
    std::vector<std::pair<double, size_t>> behind;  // (lag, history index)
    for (size_t k = 0; k < history.size(); ++k) {
      const ScoredEvaluation& e = history[k];
      const std::vector<double>& z = (*modelled)[k];
      if (z.empty()) continue;
      double lag = std::numeric_limits<double>::infinity();
      const double* a = front.data();
      for (size_t f = 0; f < fronts; ++f, a += width) {
        double worst = -std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < z.size(); ++i) worst = std::max(worst, z[i] - a[i]);
        lag = std::min(lag, worst);
      }
      // An infeasible point is as far behind as it is from feasibility, too.
      if (!e.feasible) lag += o.violation_lag * std::min(e.violation, o.surrogate_clip);
      behind.emplace_back(lag, k);
    }
    std::stable_sort(behind.begin(), behind.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::vector<double>> x, y, c;
    const size_t constraints = p.config().tuner.constraints.size();
    for (const auto& [lag, k] : behind) {
      if (x.size() == static_cast<size_t>(o.surrogate_points)) break;
      // A point next to one already taken (an optimiser's last steps) would make the
      // system singular and tells the model nothing new.
      std::vector<double> s = Scaled(space.Encode(history[k].gains));
      bool near = false;
      for (const std::vector<double>& t : x) {
        double d2 = 0.0;
        for (size_t j = 0; j < s.size(); ++j) d2 += (s[j] - t[j]) * (s[j] - t[j]);
        near = near || d2 < o.min_spacing * o.min_spacing;
      }
      if (near) continue;
      x.push_back(std::move(s));
      y.push_back((*modelled)[k]);
      if (constraints > 0) {
        std::vector<double> excess(constraints);
        for (size_t j = 0; j < constraints; ++j) {
          excess[j] = std::clamp(p.ConstraintExcess(j, history[k].constraints[j]),
                                 -o.excess_clip, o.excess_clip);
        }
        c.push_back(std::move(excess));
      }
    }
    if (x.empty()) return;
    centers_ = x;
    // The typical spacing: the median, over the training points, of the distance to the
    // nearest other one.
    {
      std::vector<double> nearest;
      for (size_t a = 0; a < x.size(); ++a) {
        double best = std::numeric_limits<double>::infinity();
        for (size_t b = 0; b < x.size(); ++b) {
          if (a != b) best = std::min(best, SquaredDistance(x[a], x[b]));
        }
        if (std::isfinite(best)) nearest.push_back(best);
      }
      if (!nearest.empty()) {
        std::nth_element(nearest.begin(), nearest.begin() + static_cast<long>(nearest.size() / 2),
                         nearest.end());
        spacing_ = std::sqrt(nearest[nearest.size() / 2]);
      }
    }
    // The constraints' excesses: one model of every constraint, over the unscaled coordinates.
    if (constraints > 0 && !constraint_model_.Fit(x, c)) return;
    const int m = static_cast<int>(y.front().size());
    if (static_cast<int>(scales->size()) != m) {
      scales->assign(static_cast<size_t>(m), std::vector<double>(x.front().size(), 1.0));
    }
    models_.resize(static_cast<size_t>(m));
    std::vector<char> ok(static_cast<size_t>(m), 0);
    // One model per objective, each with its own scales: the objectives are independent, so
    // they are fitted in parallel, each in a fixed order (the same bits at every thread count).
#pragma omp parallel for num_threads(std::max(1, std::min(p.threads(), m))) schedule(static)
    for (int j = 0; j < m; ++j) {
      const size_t jj = static_cast<size_t>(j);
      std::vector<std::vector<double>> yj;
      yj.reserve(y.size());
      for (const std::vector<double>& v : y) yj.push_back({v[jj]});
      if (relearn) {
        // The first time from 1 with every step, after that from the last scales; over the
        // training points nearest the front only, so that a trial costs a small factorisation.
        const bool first = (*scales)[jj] == std::vector<double>(x.front().size(), 1.0);
        const size_t probes = std::min(static_cast<size_t>(o.scale_probes), x.size());
        const std::vector<std::vector<double>> xp(x.begin(), x.begin() + static_cast<long>(probes));
        const std::vector<std::vector<double>> yp(yj.begin(),
                                                  yj.begin() + static_cast<long>(probes));
        (*scales)[jj] = LearnRbfScales(xp, yp, (*scales)[jj],
                                       first ? kScaleSteps : kRescaleSteps);
      }
      ok[jj] = models_[jj].Fit(x, yj, (*scales)[jj]) ? 1 : 0;
    }
    fitted_ = std::all_of(ok.begin(), ok.end(), [](char v) { return v != 0; });
  }

  bool fitted() const { return fitted_; }

  /// The predicted normalised objectives at search coordinates y; *violation gets the
  /// predicted total constraint violation (0 without constraints). With `optimism` > 0, each
  /// objective is predicted that much better (in the model's log space) per typical spacing of
  /// the training points between y and the nearest of them: a lower confidence bound, whose
  /// width grows with the distance from what was evaluated.
  std::vector<double> Predict(const std::vector<double>& y, double* violation,
                              double optimism = 0.0) const {
    const std::vector<double> s = Scaled(y);
    std::vector<double> f(models_.size());
    for (size_t j = 0; j < models_.size(); ++j) models_[j].Predict(s.data(), &f[j]);
    if (optimism > 0.0 && spacing_ > 0.0) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const std::vector<double>& c : centers_) nearest = std::min(nearest, SquaredDistance(s, c));
      const double width = optimism * std::sqrt(nearest) / spacing_;
      for (double& v : f) v -= width;
    }
    for (double& v : f) v = FromModel(v);
    *violation = 0.0;
    if (!constraint_model_.empty()) {
      std::vector<double> excess(static_cast<size_t>(constraint_model_.outputs()));
      constraint_model_.Predict(s.data(), excess.data());
      for (double e : excess) *violation += std::max(0.0, e);
    }
    return f;
  }

 private:
  std::vector<double> Scaled(const std::vector<double>& y) const {
    const SearchSpace& space = p_.space();
    std::vector<double> s(y.size());
    for (size_t j = 0; j < y.size(); ++j) {
      const double range = space.upper()[j] - space.lower()[j];
      s[j] = range > 0.0 ? (y[j] - space.lower()[j]) / range : 0.0;
    }
    return s;
  }

  /// log(min(f, clip) + floor) and back: the model's space of a normalised objective f.
  double ToModel(double f) const {
    return std::log(std::clamp(f, 0.0, o_.surrogate_clip) + o_.surrogate_floor);
  }
  double FromModel(double z) const { return std::exp(z) - o_.surrogate_floor; }

  const TuningProblem& p_;
  const SearchOptions& o_;
  std::vector<RbfSurrogate> models_;  ///< one per objective
  RbfSurrogate constraint_model_;     ///< every constraint's excess (empty: no constraints)
  std::vector<std::vector<double>> centers_;  ///< the training points, scaled to [0, 1]
  double spacing_ = 0.0;  ///< their median nearest-neighbour distance
  bool fitted_ = false;
};

/// How far predicted point f is from being dominated by any of `front`: the smallest, over the
/// front, of its largest lead on one objective (> 0: no front point dominates it).
double Margin(const std::vector<std::vector<double>>& front, const std::vector<double>& f) {
  double margin = std::numeric_limits<double>::infinity();
  for (const std::vector<double>& a : front) {
    double lead = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < f.size(); ++i) lead = std::max(lead, a[i] - f[i]);
    margin = std::min(margin, lead);
  }
  return margin;
}

}  // namespace

DriverResult RunRefine(TuningProblem* problem, long count, std::uint64_t stream,
                       const SearchOptions& o) {
  const int screen_draws = o.screen_draws;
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
  const long batch = o.refine_batch;
  std::uint64_t draw = 0, global_draw = 0;
  double global_tried = 0.0, global_kept = 0.0, local_tried = 0.0, local_kept = 0.0;
  auto uniform = [&](std::uint64_t k) { return UniformDraw(seed, draw, k); };
  long made = 0;
  int idle = 0;
  std::vector<std::vector<double>> scales;
  std::vector<std::vector<double>> modelled;  // the Screen's history in the model's space
  ContributionCache contributions;             // the parents' exclusive contributions
  long batches = 0, next_relearn = 0;  // the batches so far, and the next to relearn the scales
  while (made < count) {
    // The parents: the feasible front ranked by contribution or, while no point is feasible,
    // the evaluations of the least violation.
    const bool feasible_phase = problem->archive().has_feasible();
    const auto& entries = problem->archive().entries();
    const std::vector<size_t> working = WorkingFront(*problem, o);
    std::vector<std::vector<double>> ys;  // the ranked parents, in the search coordinates
    if (feasible_phase) {
      for (size_t r : RankedParents(*problem, working, &contributions)) {
        ys.push_back(space.Encode(problem->front_record(entries[r].id).gains));
      }
    } else {
      for (long id : LeastViolating(*problem, o)) {
        ys.push_back(space.Encode(problem->history()[static_cast<size_t>(id)].gains));
      }
    }
    if (ys.empty()) break;  // nothing to breed from
    const bool differential = ys.size() >= 3;
    const long size = std::min(batch, count - made);
    const size_t k_parents = std::min<size_t>(ys.size(), static_cast<size_t>(size));
    // One draw of slot i's candidate, in the search coordinates.
    auto draw_candidate = [&](size_t parent) {
      const std::vector<double>& yp = ys[parent];
      std::vector<double> step(d, 0.0);
      if (differential) {
        // a, b: two distinct ranked points other than the parent.
        const size_t n = ys.size();
        size_t a = std::min(n - 1, static_cast<size_t>(uniform(0) * static_cast<double>(n)));
        while (a == parent) a = (a + 1) % n;
        size_t b = std::min(n - 1, static_cast<size_t>(uniform(1) * static_cast<double>(n)));
        while (b == parent || b == a) b = (b + 1) % n;
        for (int j = 0; j < d; ++j) step[j] = 0.5 * (ys[a][j] - ys[b][j]);
      }
      const double spent = static_cast<double>(problem->evaluations()) /
                           static_cast<double>(std::max(1L, problem->budget()));
      const double sigma =
          differential ? o.sigma_start + (o.sigma_end - o.sigma_start) * std::min(1.0, spent)
                       : o.sigma_few_parents;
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
      ++draw;
      return y;
    };
    // The screen: of screen_draws draws per slot, the one whose predicted objectives add the
    // most hypervolume to the front (with the batch's earlier picks believed), else the one
    // nearest to not being dominated.
    const bool relearn = batches == next_relearn;
    if (relearn) {
      next_relearn = batches + (batches < 8 * o.relearn_every ? o.relearn_every : batches / 4);
    }
    ++batches;
    const Screen screen(*problem, o, working, &scales, &modelled, relearn);
    std::vector<std::vector<double>> believed;
    const std::vector<double> ref(problem->scales().size(), kHypervolumeReference);
    if (screen.fitted()) {
      for (size_t k : working) believed.push_back(problem->Normalized(entries[k].f));
    }
    // A draw's predicted standing: predicted feasible first (with the feasible front's
    // hypervolume gain, then the margin), else the least predicted violation. While no point
    // is feasible, the least predicted violation alone (then the margin).
    struct Standing {
      bool feasible;
      double gain, margin, violation;
    };
    // The hypervolume a predicted point adds. A point some believed one weakly dominates
    // (margin <= 0), or outside the reference box, adds nothing: only the others need it.
    auto gain_of = [&](const Standing& st, const std::vector<double>& f) {
      const bool can_add = (believed.empty() || st.margin > 0.0) && InReferenceBox(f);
      return feasible_phase && st.feasible && can_add ? HypervolumeImprovement(believed, f, ref)
                                                      : 0.0;
    };
    // An upper bound of the hypervolume a predicted point f adds (gain_of() where it is not 0):
    // the volume of [f, ref] less that of the largest box one believed point's projection onto
    // it dominates, with a margin far above the rounding of either. A draw whose bound is below
    // the gain of the best draw so far cannot beat it, so its own gain is not needed.
    auto gain_bound = [&](const std::vector<double>& f) {
      double box = 1.0;
      for (size_t i = 0; i < f.size(); ++i) box *= ref[i] - f[i];
      double largest = 0.0;
      for (const std::vector<double>& q : believed) {
        bool used = true;
        double v = 1.0;
        for (size_t i = 0; i < f.size(); ++i) {
          used = used && q[i] < ref[i];
          v *= ref[i] - std::max(f[i], q[i]);
        }
        if (used) largest = std::max(largest, v);
      }
      return box - largest + 1e-9 * box;
    };
    // gain_of(), or 0 where it cannot make `st` better than `best` (see gain_bound).
    auto gain_against = [&](const Standing& st, const std::vector<double>& f,
                            const Standing& best) {
      if (feasible_phase && st.feasible && best.feasible && best.gain > 0.0 &&
          gain_bound(f) < best.gain) {
        return 0.0;
      }
      return gain_of(st, f);
    };
    auto predict = [&](const std::vector<double>& y, std::vector<double>* f,
                       double optimism = 0.0, bool with_gain = true) {
      Standing st{};
      *f = screen.Predict(y, &st.violation, optimism);
      st.feasible = st.violation <= o.feasible_slack;
      st.margin = believed.empty() ? 0.0 : Margin(believed, *f);
      st.gain = with_gain ? gain_of(st, *f) : 0.0;
      return st;
    };
    auto better = [&](const Standing& a, const Standing& b) {
      if (!feasible_phase) {
        if (a.violation != b.violation) return a.violation < b.violation;
        return a.margin > b.margin;
      }
      if (a.feasible != b.feasible) return a.feasible;
      if (!a.feasible) return a.violation < b.violation;
      if (a.gain != b.gain) return a.gain > b.gain;
      return a.gain == 0.0 && a.margin > b.margin;
    };
    const double spent_share = static_cast<double>(problem->evaluations()) /
                               static_cast<double>(std::max(1L, problem->budget()));
    // Slots go to the global draws in proportion to how often each kind of slot's candidates
    // have joined the front (with one success and one failure assumed of each), at most
    // SearchOptions::global_slots, and at least one while less than half the budget is spent.
    const double p_global = (global_kept + 1.0) / (global_tried + 2.0);
    const double p_local = (local_kept + 1.0) / (local_tried + 2.0);
    const long global_slots = std::clamp(
        std::lround(static_cast<double>(batch) * p_global / (p_global + p_local)),
        spent_share < 0.5 ? 1L : 0L, spent_share < 0.5 ? o.global_slots : 0L);
    std::vector<Gains> candidates;
    std::vector<bool> is_global;
    for (long i = 0; i < size; ++i) {
      if (screen.fitted() && screen_draws > 1 && i >= batch - global_slots) {
        // A global slot: of SearchOptions::global_draws uniform points over the whole box, the best by its
        // optimistic prediction, so that a region the front has not reached gets evaluated.
        // The draws are ranked by their standing without the hypervolume first (predicted
        // feasible, then the margin); only the global_finalists best get it computed.
        struct Draw {
          std::vector<double> y, f;
          Standing st;
        };
        std::vector<Draw> draws(static_cast<size_t>(o.global_draws));
        for (Draw& g : draws) {
          g.y.resize(static_cast<size_t>(d));
          for (int j = 0; j < d; ++j) {
            const double u = UniformDraw(seed ^ 0x676c6f62616cULL, global_draw,
                                         static_cast<std::uint64_t>(j));
            g.y[j] = space.lower()[j] + (space.upper()[j] - space.lower()[j]) * u;
          }
          ++global_draw;
          g.st = predict(g.y, &g.f, o.optimism, false);
        }
        std::stable_sort(draws.begin(), draws.end(), [&](const Draw& a, const Draw& b) {
          return better(a.st, b.st);
        });
        draws.resize(std::min(draws.size(), static_cast<size_t>(o.global_finalists)));
        std::vector<double> best, best_f;
        Standing best_st{};
        for (Draw& g : draws) {
          g.st.gain = best.empty() ? gain_of(g.st, g.f) : gain_against(g.st, g.f, best_st);
          if (best.empty() || better(g.st, best_st)) {
            best = g.y;
            best_f = g.f;
            best_st = g.st;
          }
        }
        // Believed at its mean prediction, as the other picks are.
        double violation = 0.0;
        const std::vector<double> mean = screen.Predict(best, &violation);
        if (violation <= o.feasible_slack && HypervolumeImprovement(believed, mean, ref) > 0.0) {
          believed.push_back(mean);
        }
        candidates.push_back(problem->Decode(best.data()));
        is_global.push_back(true);
        continue;
      }
      const size_t parent = static_cast<size_t>(i) % k_parents;
      std::vector<double> best = draw_candidate(parent);
      if (screen.fitted() && screen_draws > 1) {
        std::vector<double> best_f, f;
        Standing best_st = predict(best, &best_f);
        for (int m = 1; m < screen_draws; ++m) {
          std::vector<double> y = draw_candidate(parent);
          Standing st = predict(y, &f, 0.0, false);
          st.gain = gain_against(st, f, best_st);
          if (better(st, best_st)) {
            best = std::move(y);
            best_f = f;
            best_st = st;
          }
        }
        if (best_st.gain > 0.0) believed.push_back(best_f);
      }
      candidates.push_back(problem->Decode(best.data()));
      is_global.push_back(false);
    }
    const long before = problem->evaluations();
    if (!EvaluateCandidates(problem, candidates, &summary, &out)) break;
    const long added = problem->evaluations() - before;
    // Which kind of slot fed the front: a new evaluation still in the archive after the batch.
    {
      std::vector<long> kept;
      for (const ArchiveEntry& e : problem->archive().entries()) kept.push_back(e.id);
      std::sort(kept.begin(), kept.end());
      for (size_t i = 0; i < candidates.size(); ++i) {
        const long id = problem->IdOf(candidates[i]);
        if (id < before) continue;  // not new
        const bool global = is_global[i];
        const bool success = std::binary_search(kept.begin(), kept.end(), id);
        (global ? global_tried : local_tried) += 1;
        (global ? global_kept : local_kept) += success ? 1 : 0;
      }
    }
    made += added;
    idle = added == 0 ? idle + 1 : 0;
    if (idle > 3) break;  // the front breeds only points already evaluated
  }
  if (summary.termination.empty()) summary.termination = "complete";
  out.runs.push_back(summary);
  return out;
}

}  // namespace ringtune
