#include "ringtune/tune/tune.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "ringtune/config/json.h"
#include "ringtune/config/version.h"

namespace ringtune {

namespace {

/// Orders weight vectors so that every prefix is spread out: the one nearest the centroid
/// first, then each next the one farthest (Euclidean) from those already taken (ties: the
/// lower lattice index).
std::vector<size_t> SpreadOrder(const std::vector<std::vector<double>>& w) {
  std::vector<size_t> order;
  if (w.empty()) return order;
  const size_t m = w.front().size();
  auto d2 = [](const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0.0;
    for (size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return s;
  };
  const std::vector<double> centroid(m, 1.0 / static_cast<double>(m));
  size_t first = 0;
  for (size_t k = 1; k < w.size(); ++k) {
    if (d2(w[k], centroid) < d2(w[first], centroid)) first = k;
  }
  std::vector<bool> taken(w.size(), false);
  std::vector<double> nearest(w.size(), std::numeric_limits<double>::infinity());
  for (size_t next = first; order.size() < w.size();) {
    order.push_back(next);
    taken[next] = true;
    size_t far = w.size();
    for (size_t k = 0; k < w.size(); ++k) {
      if (taken[k]) continue;
      nearest[k] = std::min(nearest[k], d2(w[k], w[next]));
      if (far == w.size() || nearest[k] > nearest[far]) far = k;
    }
    if (far == w.size()) break;
    next = far;
  }
  return order;
}

/// The drivers in order (RunTune without the baseline and the final stop reason).
TuneOutcome RunDrivers(TuningProblem* problem, const SearchOptions& options) {
  const TunerSpec& t = problem->config().tuner;
  TuneOutcome out;
  const int n = problem->space().dim();
  // Appends a run; false once the search must end (interrupted, or the budget spent).
  auto take_stop = [&out](StopReason stop) {
    if (stop == StopReason::kInterrupted) {
      out.partial = true;
      out.stop = stop;
      return false;
    }
    if (stop == StopReason::kBudget) out.stop = stop;
    return stop == StopReason::kNone;
  };
  auto take = [&](const DriverResult& r) {
    out.runs.insert(out.runs.end(), r.runs.begin(), r.runs.end());
    return take_stop(r.stop);
  };
  auto has = [&t](DriverKind kind) {
    return std::find(t.drivers.begin(), t.drivers.end(), kind) != t.drivers.end();
  };

  // 1. The seeded Latin-hypercube design, evaluated as parallel candidates.
  const long design = std::min(problem->remaining(), DesignSize(t, t.budget, n));
  if (design > 0 && !take(RunDesign(problem, design))) return out;

  const long refine_share = std::min(
      problem->remaining(),
      static_cast<long>(std::llround(t.refine * static_cast<double>(t.budget))));
  // Ceres polishes one point, where the refinement grows the whole front: its share is its
  // iterations' central differences (2n + 2 evaluations each, and one more set), but at most a
  // sixteenth of the budget, or one set where that is less and a set fits in a quarter of it.
  const bool ceres_on = t.ceres.enabled && has(DriverKind::kCeres);
  const long ceres_set = 2L * n + 2;
  const long ceres_share =
      ceres_on ? std::min({problem->budget() / 4, ceres_set * (t.ceres.max_iterations + 1),
                           std::max(ceres_set, problem->budget() / 16)})
               : 0;
  auto run_ceres = [&]() {
    if (!ceres_on) return true;
    const long share = std::min(ceres_share, problem->remaining());
    if (share < ceres_set) return true;
    Gains start = t.baseline;
    const int knee = KneeOf(*problem);
    if (knee >= 0) start = problem->front_record(problem->archive().entries()[knee].id).gains;
    return take(RunCeres(problem, start, share));
  };

  // Ceres listed before NLopt runs before NLopt's first pass (from the design's knee), else
  // last, after the refinement (a polish of the knee it left).
  const auto position = [&t](DriverKind kind) {
    return std::find(t.drivers.begin(), t.drivers.end(), kind) - t.drivers.begin();
  };
  const bool ceres_first = position(DriverKind::kCeres) < position(DriverKind::kNlopt);
  const long ceres_later = ceres_on && !ceres_first ? ceres_share : 0;  // kept for step 5
  if (ceres_first && !run_ceres()) return out;

  if (has(DriverKind::kNlopt)) {
    // 2. The first pass: one run per (weight, start), starting from the evaluated point best
    //    for its weight. Half the NLopt budget, but at least kMinRun evaluations a run, so
    //    that BOBYQA's model (2n + 1 points) pays: with a small budget, fewer weights, taken
    //    in an order whose every prefix is spread over the simplex.
    const std::vector<std::vector<double>> weights = SearchWeights(t);
    const long min_run = 3L * n + 3;
    const long nlopt_budget = problem->remaining() - ceres_share - refine_share;
    struct Slot {
      size_t weight;
      long start;
      long run_index;
      double gain = 0.0;  // hypervolume its last run added
    };
    std::vector<Slot> slots;
    const std::vector<size_t> order = SpreadOrder(weights);
    long run_index = 0;
    for (size_t k = 0; k < weights.size(); ++k) {
      for (long s = 0; s < t.nlopt.starts; ++s) slots.push_back({order[k], s, run_index++});
    }
    const long first_budget = std::max(0L, nlopt_budget / 2);
    const size_t used = std::min(
        slots.size(), static_cast<size_t>(std::max(1L, first_budget / min_run)));
    slots.resize(used);
    long spent = 0;
    double hv = problem->Hypervolume();  // of the archive so far, updated after each run
    // Runs the NLopt run of `s` on `share` evaluations and sets s->gain to what it added.
    auto run_slot = [&](Slot* s, long share) {
      const NloptRun r =
          RunNloptOnce(problem, weights[s->weight], s->start, s->run_index, share, options);
      const double after = problem->Hypervolume();
      s->gain = after - hv;
      hv = after;
      out.runs.push_back(r.summary);
      return r;
    };
    for (size_t i = 0; i < slots.size(); ++i) {
      const long share = std::max(min_run, (first_budget - spent) /
                                               static_cast<long>(slots.size() - i));
      const NloptRun r = run_slot(&slots[i], std::min(share, problem->remaining()));
      spent += r.summary.evaluations;
      if (!take_stop(r.stop)) return out;
    }

    // 3. Adaptive passes: the budget left goes to the runs that grew the hypervolume, in
    //    proportion to what they added, each continuing from its weight's best point. A run
    //    that added nothing gets nothing more.
    auto passes_left = [&] { return problem->remaining() - refine_share - ceres_later; };
    for (int pass = 0; pass < 8 && passes_left() > 0; ++pass) {
      std::vector<double> gains;
      for (const Slot& s : slots) gains.push_back(s.gain);
      const std::vector<long> shares = AdaptiveShares(gains, passes_left(), min_run);
      const long before_pass = problem->evaluations();
      for (size_t i = 0; i < slots.size(); ++i) {
        Slot& s = slots[i];
        if (shares[i] == 0) continue;
        const NloptRun r = run_slot(&s, std::min(shares[i], passes_left()));
        if (!take_stop(r.stop)) return out;
        if (passes_left() <= 0) break;
      }
      if (problem->evaluations() == before_pass) break;
    }
  }

  // 4. The front refinement, less Ceres' share when it runs last.
  const long refine_count = problem->remaining() - std::min(ceres_later, problem->remaining());
  if (refine_count > 0 && !take(RunRefine(problem, refine_count, 0, options))) return out;

  // 5. Ceres last (unless it ran first): a polish of the knee the refinement left.
  if (!ceres_first && !run_ceres()) return out;

  // 6. A top-up so that the budget is spent exactly: more refinement while it finds new
  //    points, then fresh design points.
  for (std::uint64_t stream = 1; stream < 4 && problem->remaining() > 0; ++stream) {
    const long before = problem->evaluations();
    if (!take(RunRefine(problem, problem->remaining(), stream, options))) return out;
    if (problem->evaluations() == before) break;
  }
  for (std::uint64_t stream = 1; stream <= 8 && problem->remaining() > 0; ++stream) {
    if (!take(RunDesign(problem, problem->remaining(), stream))) return out;
  }
  return out;
}

}  // namespace

TuneOutcome RunTune(TuningProblem* problem, const SearchOptions& options) {
  std::string invalid;
  if (!options.IsValid(&invalid)) throw InvalidArgument("search options: " + invalid);
  // ScoredEvaluation 0: the baseline's own gains, when they are a point of the search space (their
  // simulation was made when the problem was built, so this costs one evaluation of the
  // budget and no simulation).
  RunSummary baseline;
  if (problem->baseline_in_space() && problem->evaluations() == 0 && problem->remaining() > 0) {
    baseline.driver = DriverKind::kDesign;
    baseline.algorithm = "baseline";
    try {
      const ScoredEvaluation e = problem->Evaluate(problem->config().tuner.baseline);
      baseline.evaluations = 1;
      baseline.best_id = e.id;
      baseline.best_gains = e.gains;
      baseline.termination = "complete";
    } catch (const StopRequest& s) {
      TuneOutcome out;
      out.stop = s.reason;
      out.partial = s.reason == StopReason::kInterrupted;
      return out;
    }
  }
  TuneOutcome out = RunDrivers(problem, options);
  if (baseline.evaluations > 0) out.runs.insert(out.runs.begin(), baseline);
  if (out.stop == StopReason::kNone) {
    out.stop = problem->remaining() <= 0 ? StopReason::kBudget : StopReason::kConverged;
  }
  return out;
}

long DesignSize(const TunerSpec& t, long budget, int n) {
  if (!(t.initial_design > 0.0) || budget <= 0) return 0;
  const double b = static_cast<double>(budget);
  const long share = static_cast<long>(std::llround(t.initial_design * b));
  const long floor =
      std::min(t.initial_design_per_gain * static_cast<long>(std::max(n, 0)),
               static_cast<long>(std::llround(0.25 * b)));
  return std::min(budget, std::max(share, floor));
}

std::vector<long> AdaptiveShares(const std::vector<double>& gains, long left, long min_run) {
  double total = 0.0;
  for (double g : gains) total += g > 0.0 ? g : 0.0;
  std::vector<long> shares(gains.size(), 0);
  if (!(total > 0.0) || left <= 0) return shares;
  for (size_t i = 0; i < gains.size(); ++i) {
    if (!(gains[i] > 0.0)) continue;
    shares[i] = std::max(min_run, std::lround(static_cast<double>(left) * (gains[i] / total)));
  }
  return shares;
}

KneeCandidates KneeCandidatesOf(size_t n, const std::function<bool(size_t)>& feasible,
                                const std::function<long(size_t)>& settled,
                                const std::function<bool(size_t)>& dominates) {
  KneeCandidates c;
  for (size_t i = 0; i < n; ++i) {
    if (!feasible(i)) continue;
    ++c.feasible;
    c.most_settled = std::max(c.most_settled, settled(i));
  }
  std::vector<size_t> settle_most;
  for (size_t i = 0; i < n; ++i) {
    if (!feasible(i) || settled(i) != c.most_settled) continue;
    settle_most.push_back(i);
    c.any_dominates = c.any_dominates || dominates(i);
  }
  c.settle_most = settle_most.size();
  for (size_t i : settle_most) {
    if (!c.any_dominates || dominates(i)) c.index.push_back(i);
  }
  return c;
}

int KneeOf(const TuningProblem& problem) {
  const auto& entries = problem.archive().entries();
  const KneeCandidates c = KneeCandidatesOf(
      entries.size(), [&](size_t i) { return entries[i].feasible; },
      [&](size_t i) { return problem.front_record(entries[i].id).settled; },
      [&](size_t i) { return Dominates(entries[i].f, problem.baseline().objectives); });
  std::vector<std::vector<double>> pts;
  for (size_t i : c.index) pts.push_back(problem.Normalized(entries[i].f));
  const int k = KneeIndex(pts);
  return k < 0 ? -1 : static_cast<int>(c.index[k]);
}

std::vector<std::string> BoundWarnings(const SearchSpace& space, const TuneSummary& s) {
  std::vector<std::string> out;
  const int d = space.dim();
  // side(p, j): -1 at the lower bound of coordinate j, +1 at the upper, 0 inside.
  auto side = [&](const Gains& g, int j) {
    const std::vector<double> y = space.Encode(g);
    const double span = space.upper()[j] - space.lower()[j];
    if (!(span > 0.0)) return 0;
    if (y[j] - space.lower()[j] <= kOnBoundTolerance * span) return -1;
    if (space.upper()[j] - y[j] <= kOnBoundTolerance * span) return 1;
    return 0;
  };
  auto bound_text = [&](int j, int at) {
    const int gain = space.free_gains()[j];
    const TunerSpec& t = s.config.tuner;
    const double value = at < 0 ? t.bounds[gain].min : t.bounds[gain].max;
    return fmt::format("tuner.bounds.{}.{} ({})", GainName(gain), at < 0 ? "min" : "max",
                       HumanNumber(value));
  };
  if (s.has_knee()) {
    const Gains& g = s.front[s.knee].record.gains;
    for (int j = 0; j < d; ++j) {
      const int at = side(g, j);
      if (at == 0) continue;
      const int gain = space.free_gains()[j];
      out.push_back(fmt::format("the knee has {} = {} at its {}: widen {}", GainName(gain),
                                HumanNumber(GainAt(g, gain)), at < 0 ? "minimum" : "maximum",
                                bound_text(j, at)));
    }
  }
  long feasible = 0;
  std::vector<long> low(d, 0), high(d, 0);
  for (const FrontPoint& p : s.front) {
    if (!p.record.feasible) continue;
    ++feasible;
    for (int j = 0; j < d; ++j) {
      const int at = side(p.record.gains, j);
      if (at < 0) ++low[j];
      if (at > 0) ++high[j];
    }
  }
  for (int j = 0; j < d; ++j) {
    for (int at : {-1, 1}) {
      const long n = at < 0 ? low[j] : high[j];
      if (4 * n <= feasible) continue;
      out.push_back(fmt::format("{} of {} feasible front points have {} at its {}: widen {}", n,
                                feasible, GainName(space.free_gains()[j]),
                                at < 0 ? "minimum" : "maximum", bound_text(j, at)));
    }
  }
  return out;
}

std::vector<std::string> InfeasibleWarnings(const TuningProblem& p) {
  const std::vector<ConstraintSpec>& cs = p.config().tuner.constraints;
  if (cs.empty() || p.archive().has_feasible() || p.history().empty()) return {};
  // Each constraint's least excess reached, and the point of the least total violation.
  std::vector<double> best_excess(cs.size(), std::numeric_limits<double>::infinity());
  std::vector<double> best_value(cs.size(), 0.0);
  const ScoredEvaluation* closest = nullptr;
  for (const ScoredEvaluation& e : p.history()) {
    if (e.constraints.size() != cs.size()) continue;
    for (size_t j = 0; j < cs.size(); ++j) {
      const double x = p.ConstraintExcess(j, e.constraints[j]);
      if (x < best_excess[j]) {
        best_excess[j] = x;
        best_value[j] = e.constraints[j];
      }
    }
    if (closest == nullptr || e.violation < closest->violation) closest = &e;
  }
  if (closest == nullptr) return {};
  auto rule = [](const ConstraintSpec& c) {
    std::string r;
    if (c.has_min) r += fmt::format("{} >= {}", c.metric, HumanNumber(c.min));
    if (c.has_max) {
      r += fmt::format("{}{} <= {}", r.empty() ? "" : ", ", c.metric, HumanNumber(c.max));
    }
    return r;
  };
  std::string each;
  for (size_t j = 0; j < cs.size(); ++j) {
    each += fmt::format("{}{} (best reached {:.6g}{})", j == 0 ? "" : "; ", rule(cs[j]),
                        best_value[j], best_excess[j] > 0.0 ? ", never met" : ", met");
  }
  std::string values, gains;
  for (size_t j = 0; j < cs.size(); ++j) {
    values += fmt::format("{}{} = {:.6g}", j == 0 ? "" : ", ", cs[j].metric,
                          closest->constraints[j]);
  }
  for (int gain : p.space().free_gains()) {
    gains += fmt::format("{}{}={}", gains.empty() ? "" : ",", GainName(gain),
                         HumanNumber(GainAt(closest->gains, gain)));
  }
  return {fmt::format("no evaluated point meets every constraint ({} evaluations): {}",
                      p.evaluations(), each),
          fmt::format("the point closest to feasibility is evaluation {} (total normalised "
                      "violation {:.6g}: {}), gains {}: loosen tuner.constraints or widen "
                      "tuner.bounds",
                      closest->id, closest->violation, values, gains)};
}

TuneSummary Summarize(const TuningProblem& p, const TuneOutcome& outcome, int threads) {
  TuneSummary s;
  s.config = p.config();
  s.threads = threads;
  s.evaluations = p.evaluations();
  s.replayed = p.replayed();
  s.wall_time_s = outcome.wall_time_s;
  s.partial = outcome.partial;
  s.stop = outcome.stop;
  s.baseline = p.baseline();
  s.scales = p.scales();
  for (const ArchiveEntry& e : p.archive().entries()) {
    FrontPoint point;
    point.record = p.front_record(e.id);
    point.normalized = p.Normalized(e.f);
    point.dominates_baseline = Dominates(e.f, s.baseline.objectives);
    point.flags = e.flags;
    s.front.push_back(std::move(point));
  }
  s.knee = KneeOf(p);
  s.hypervolume = p.Hypervolume();
  s.runs = outcome.runs;
  s.warnings = BoundWarnings(p.space(), s);
  for (std::string& w : InfeasibleWarnings(p)) s.warnings.push_back(std::move(w));
  return s;
}

TuneSummary Tune(const Config& config, const TuneOptions& options) {
  std::string invalid;
  if (!options.search.IsValid(&invalid)) throw InvalidArgument("search options: " + invalid);
  const int threads = options.threads > 0 ? options.threads : DefaultThreads();
  const Batch batch(config, options.simd);
  const auto t0 = std::chrono::steady_clock::now();
  TuningProblem problem(config, batch, threads, options.journal, options.distributor);
  if (!options.scales.empty()) problem.SetScales(options.scales);
  problem.set_stop_token(options.stop);
  problem.on_evaluation = options.on_evaluation;
  if (options.on_start) options.on_start(problem, batch.size());
  TuneOutcome outcome = RunTune(&problem, options.search);
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  TuneSummary s = Summarize(problem, outcome, threads);
  if (options.distributor != nullptr) s.ranks = options.distributor->size();
  return s;
}

nlohmann::json JournalHeader(const Config& config) {
  // The build id, not only the git hash: a binary rebuilt from a changed tree is another build.
  return {{"journal", "ringtune.journal/1"},
          {"config", config.resolved},
          {"tool", ToolJson()},
          {"build", BuildId()}};
}

}  // namespace ringtune
