#include "ringtune/tune/tune.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

#include <fmt/format.h>

#include "ringtune/config/version.h"

namespace ringtune {

TuneOutcome RunTune(TuningProblem* problem) {
  const TunerSpec& t = problem->config().tuner;
  TuneOutcome out;
  const int n = problem->space().dim();
  // Appends a driver's runs; false once the search must end (interrupted, or the budget spent).
  auto take = [&out](const DriverResult& r) {
    out.runs.insert(out.runs.end(), r.runs.begin(), r.runs.end());
    if (r.stop == StopReason::kInterrupted) {
      out.partial = true;
      out.stop = r.stop;
      return false;
    }
    if (r.stop == StopReason::kBudget) out.stop = r.stop;
    return r.stop == StopReason::kNone;
  };

  // 1. The seeded Latin-hypercube design.
  const long design = std::min(problem->remaining(),
                               static_cast<long>(std::llround(t.initial_design *
                                                              static_cast<double>(t.budget))));
  if (design > 0 && !take(RunDesign(problem, design))) return out;

  // 2. The configured drivers. NLopt gets the budget less Ceres' share; Ceres starts from the
  //    knee of the archive so far.
  const bool ceres_on = t.ceres.enabled && std::find(t.drivers.begin(), t.drivers.end(),
                                                     DriverKind::kCeres) != t.drivers.end();
  const long ceres_share =
      ceres_on ? std::min(problem->budget() / 4, (2L * n + 2) * (t.ceres.max_iterations + 1)) : 0;
  for (const DriverKind kind : t.drivers) {
    long share = 0;
    Gains start = t.baseline;
    if (kind == DriverKind::kNlopt) {
      share = problem->remaining() - (ceres_on ? ceres_share : 0);
      if (share <= 0) continue;
    } else {
      if (!ceres_on) continue;
      const int knee = KneeOf(*problem);
      if (knee >= 0) start = problem->front_record(problem->archive().entries()[knee].id).gains;
      share = std::min(ceres_share, problem->remaining());
      if (share < 2L * n + 2) continue;
    }
    if (!take(MakeDriver(kind)->Run(problem, start, share))) return out;
  }

  // 3. Top-up, so that the budget is spent exactly: more NLopt passes from the best points
  //    found for each weight vector while they still find new points, then fresh design
  //    points.
  const bool nlopt_on =
      std::find(t.drivers.begin(), t.drivers.end(), DriverKind::kNlopt) != t.drivers.end();
  for (int pass = 0; nlopt_on && pass < 4 && problem->remaining() > 0; ++pass) {
    const long before = problem->evaluations();
    if (!take(RunNlopt(problem, problem->remaining()))) return out;
    if (problem->evaluations() == before) break;
  }
  for (std::uint64_t stream = 1; stream <= 8 && problem->remaining() > 0; ++stream) {
    if (!take(RunDesign(problem, problem->remaining(), stream))) return out;
  }
  return out;
}

int KneeOf(const TuningProblem& problem) {
  const auto& entries = problem.archive().entries();
  long most_settled = -1;
  for (const ArchiveEntry& e : entries) {
    if (e.feasible) most_settled = std::max(most_settled, problem.front_record(e.id).settled);
  }
  std::vector<std::vector<double>> pts;
  std::vector<int> index;
  for (size_t i = 0; i < entries.size(); ++i) {
    if (!entries[i].feasible || problem.front_record(entries[i].id).settled != most_settled) {
      continue;
    }
    pts.push_back(problem.Normalized(entries[i].f));
    index.push_back(static_cast<int>(i));
  }
  const int k = KneeIndex(pts);
  return k < 0 ? -1 : index[k];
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
                       value);
  };
  if (s.has_knee()) {
    const Gains& g = s.front[s.knee].record.gains;
    for (int j = 0; j < d; ++j) {
      const int at = side(g, j);
      if (at == 0) continue;
      const int gain = space.free_gains()[j];
      out.push_back(fmt::format("the knee has {} = {} at its {}: widen {}", GainName(gain),
                                GainAt(g, gain), at < 0 ? "minimum" : "maximum",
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
  return s;
}

TuneSummary Tune(const Config& config, const TuneOptions& options) {
  const int threads = options.threads > 0 ? options.threads : DefaultThreads();
  const Batch batch(config);
  const auto t0 = std::chrono::steady_clock::now();
  TuningProblem problem(config, batch, threads, options.journal);
  problem.set_stop_token(options.stop);
  problem.on_evaluation = options.on_evaluation;
  if (options.on_start) options.on_start(problem, batch.size());
  TuneOutcome outcome = RunTune(&problem);
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return Summarize(problem, outcome, threads);
}

nlohmann::json JournalHeader(const Config& config) {
  // The build id, not only the git hash: a binary rebuilt from a changed tree is another build.
  return {{"journal", "ringtune.journal/1"},
          {"config", config.resolved},
          {"tool", ToolJson()},
          {"build", BuildId()}};
}

}  // namespace ringtune
