// The search as a whole: the exact evaluation cache, the exact budget, the seeded
// Latin-hypercube start, parallel candidates, the settled-fraction metric, the knee rule and
// the bound warnings. Analytic problems (tests/tune_analytic.h) unless a batch is needed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/config/errors.h"
#include "ringtune/eval/batch.h"
#include "ringtune/tune/drivers.h"
#include "ringtune/tune/problem.h"
#include "ringtune/tune/tune.h"
#include "tune_analytic.h"

namespace ringtune {
namespace {

using Key = std::vector<std::uint64_t>;  // BitsOf() (tune_analytic.h)

/// Two objectives over (mu1, k2): settling = mu1, overshoot = 1 - sqrt(mu1) + (k2 - 3)^2.
Evaluation TwoObjectives(const Gains& g, bool) {
  Evaluation e;
  e.aggregate.assign(kNumMetrics, 0.0);
  const double b = g.k2 - 3.0;
  e.aggregate[kSettling] = g.mu1;
  e.aggregate[kOvershoot] = 1.0 - std::sqrt(g.mu1) + b * b;
  e.scenarios = 4;
  e.settled = g.mu1 > 0.2 ? 4 : 2;  // settles everywhere only at the slow end of the front
  return e;
}

Config TwoObjectiveConfig(long budget, long seed, const std::string& extra = "") {
  return ParseConfig(TunerJson("LN_BOBYQA", budget, extra, 0.01, 1.0,
                               R"({"mu1": 0.5, "mu2": 2, "k": 0.5, "k2": 2, "k3": 1})"),
                     "test",
                     {"tuner.objectives=[\"settling_time\", \"overshoot\"]",
                      "tuner.seed=" + std::to_string(seed)});
}

TEST(TuneSearch, TheCacheNeverSimulatesTheSameBitsTwice) {
  const Config config = TwoObjectiveConfig(10, 1);
  long calls = 0;
  TuningProblem problem(
      config,
      [&](const Gains& g, bool want) {
        ++calls;
        return TwoObjectives(g, want);
      },
      2, 1, nullptr);
  EXPECT_EQ(calls, 1);  // the baseline
  Gains g = problem.space().base();
  g.mu1 = 0.25;
  const ScoredEvaluation a = problem.Evaluate(g);
  const ScoredEvaluation b = problem.Evaluate(g);
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(problem.evaluations(), 1);
  EXPECT_EQ(problem.cache_hits(), 1);
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.objectives, b.objectives);
  // The next representable value is another point.
  g.mu1 = std::nextafter(0.25, 1.0);
  EXPECT_EQ(problem.Evaluate(g).id, 1);
  EXPECT_EQ(calls, 3);
}

TEST(TuneSearch, BudgetNMeansNDistinctEvaluations) {
  for (const long budget : {1L, 7L, 37L, 150L, 401L}) {
    const Config config = TwoObjectiveConfig(budget, 2);
    TuningProblem problem(config, TwoObjectives, 2, 1, nullptr);
    const TuneOutcome out = RunTune(&problem);
    EXPECT_EQ(problem.evaluations(), budget) << budget;
    EXPECT_EQ(static_cast<long>(problem.history().size()), budget);
    std::set<Key> distinct;
    for (const ScoredEvaluation& e : problem.history()) distinct.insert(BitsOf(e.gains));
    EXPECT_EQ(static_cast<long>(distinct.size()), budget) << budget;
    EXPECT_FALSE(out.partial);
    long counted = 0;
    for (const RunSummary& r : out.runs) counted += r.evaluations;
    EXPECT_EQ(counted, budget) << "the runs' evaluations add up to the budget";
  }
}

TEST(TuneSearch, TheLatinHypercubePutsOnePointInEverySlice) {
  const long n = 40;
  const Config config = TwoObjectiveConfig(n, 5);
  TuningProblem problem(config, TwoObjectives, 2, 1, nullptr);
  const DriverResult r = RunDesign(&problem, n);
  ASSERT_EQ(problem.evaluations(), n);
  ASSERT_EQ(r.runs.size(), 1u);
  EXPECT_EQ(r.runs[0].evaluations, n);
  const SearchSpace& space = problem.space();
  for (int j = 0; j < space.dim(); ++j) {
    std::vector<int> hits(n, 0);
    for (const ScoredEvaluation& e : problem.history()) {
      const double y = space.Encode(e.gains)[j];
      const double frac = (y - space.lower()[j]) / (space.upper()[j] - space.lower()[j]);
      ++hits[std::min<long>(n - 1, static_cast<long>(frac * n))];
    }
    for (long s = 0; s < n; ++s) EXPECT_EQ(hits[s], 1) << "coordinate " << j << " slice " << s;
  }
}

std::vector<Key> DesignOf(long seed, std::uint64_t stream) {
  const Config config = TwoObjectiveConfig(20, seed);
  TuningProblem problem(config, TwoObjectives, 2, 1, nullptr);
  RunDesign(&problem, 20, stream);
  std::vector<Key> keys;
  for (const ScoredEvaluation& e : problem.history()) keys.push_back(BitsOf(e.gains));
  return keys;
}

TEST(TuneSearch, TheDesignDependsOnTheSeedAndOnNothingElse) {
  EXPECT_EQ(DesignOf(1, 0), DesignOf(1, 0));
  EXPECT_NE(DesignOf(1, 0), DesignOf(2, 0));
  EXPECT_NE(DesignOf(1, 0), DesignOf(1, 1));  // the top-up's streams are other designs
}

TEST(TuneSearch, DifferentSeedsGiveDifferentFronts) {
  std::vector<std::set<Key>> fronts;
  for (const long seed : {1L, 2L, 3L}) {
    const Config config = TwoObjectiveConfig(120, seed);
    TuningProblem problem(config, TwoObjectives, 2, 1, nullptr);
    RunTune(&problem);
    std::set<Key> front;
    for (const ArchiveEntry& e : problem.archive().entries()) {
      front.insert(BitsOf(problem.front_record(e.id).gains));
    }
    fronts.push_back(front);
  }
  EXPECT_NE(fronts[0], fronts[1]);
  EXPECT_NE(fronts[1], fronts[2]);
  EXPECT_NE(fronts[0], fronts[2]);
}

TEST(TuneSearch, TheDesignIsAShareOfTheBudgetWithAFloorPerGain) {
  TunerSpec t;  // the defaults: a tenth of the budget, at least 10 points per gain
  EXPECT_EQ(DesignSize(t, 800, 5), 80);   // the share
  EXPECT_EQ(DesignSize(t, 400, 5), 50);   // the floor, 10 x 5 gains
  EXPECT_EQ(DesignSize(t, 200, 5), 50);   // the floor, at a quarter of the budget
  EXPECT_EQ(DesignSize(t, 100, 5), 25);   // the floor, capped at a quarter of the budget
  EXPECT_EQ(DesignSize(t, 100, 2), 20);   // 10 x 2 gains
  EXPECT_EQ(DesignSize(t, 3, 5), 1);      // llround(0.75)
  t.initial_design_per_gain = 0;          // no floor: the share alone
  EXPECT_EQ(DesignSize(t, 400, 5), 40);
  EXPECT_EQ(DesignSize(t, 200, 5), 20);
  t.initial_design_per_gain = 10;
  t.initial_design = 0.0;                 // no design: the floor does not make one
  EXPECT_EQ(DesignSize(t, 800, 5), 0);
  t.initial_design = 0.9;
  EXPECT_EQ(DesignSize(t, 800, 5), 720);
  EXPECT_EQ(DesignSize(t, 0, 5), 0);
  // In a search, after the baseline (evaluation 0), the design driver's first run makes
  // exactly that many evaluations.
  const Config config = TwoObjectiveConfig(120, 1);  // 2 gains: max(12, min(20, 30)) = 20
  TuningProblem problem(config, TwoObjectives, 2, 1, nullptr);
  const TuneOutcome out = RunTune(&problem);
  ASSERT_GE(out.runs.size(), 2u);
  EXPECT_EQ(out.runs[0].algorithm, "baseline");
  EXPECT_EQ(out.runs[0].evaluations, 1);
  EXPECT_EQ(out.runs[1].driver, DriverKind::kDesign);
  EXPECT_EQ(out.runs[1].algorithm, "latin_hypercube");
  EXPECT_EQ(out.runs[1].evaluations, DesignSize(config.tuner, 120, 2));
  EXPECT_EQ(out.runs[1].evaluations, 20);
}

TEST(TuneSearch, RunsThatGrowTheHypervolumeGetMoreBudget) {
  // The budget left goes to the runs that added hypervolume, in proportion.
  EXPECT_EQ(AdaptiveShares({0.3, 0.0, 0.1, -1e-3}, 400, 18), (std::vector<long>{300, 0, 100, 0}));
  EXPECT_EQ(AdaptiveShares({0.99, 0.01}, 400, 18), (std::vector<long>{396, 18}));  // a floor
  EXPECT_EQ(AdaptiveShares({std::nan(""), 0.0}, 400, 18), (std::vector<long>{0, 0}));
  EXPECT_EQ(AdaptiveShares({0.2, 0.2}, 0, 18), (std::vector<long>{0, 0}));
  // In a search, the weights whose first runs grew the front are run again.
  const Config config = TwoObjectiveConfig(400, 1);
  TuningProblem problem(config, TwoObjectives, 2, 1, nullptr);
  const TuneOutcome out = RunTune(&problem);
  std::map<std::vector<double>, int> runs_per_weight;
  for (const RunSummary& r : out.runs) {
    if (r.driver == DriverKind::kNlopt) ++runs_per_weight[r.weights];
  }
  int again = 0;
  for (const auto& [w, runs] : runs_per_weight) again += runs > 1 ? 1 : 0;
  EXPECT_GT(again, 0);
  EXPECT_EQ(problem.evaluations(), 400);
}

// ---- Parallel candidates -------------------------------------------------------------------

const char* kSmallBatch = R"({
  "gains": {"mu1": 10, "mu2": 2, "k": 0.5, "k2": 2, "k3": 1, "vref_max": null},
  "sim": {"dt": 0.05, "T": 20},
  "scenarios": {"include_base": true,
    "generators": [{"name": "mc", "count": 3, "seed": 11,
                    "follower": {"offset": {"min": [-60, -30, -10], "max": [-30, 30, 10]}}}]},
  "tuner": {"bounds": {"mu1": {"min": 0.01, "max": 100, "log": true}, "mu2": {"min": 0, "max": 10},
                       "k2": {"min": 0.05, "max": 20, "log": true}},
            "objectives": ["settling_time", "overshoot", "saturation_duration"],
            "drivers": ["nlopt"], "budget": 12, "seed": 4}
})";

std::vector<Gains> Candidates(const SearchSpace& space) {
  std::vector<Gains> list;
  for (int i = 0; i < 9; ++i) {
    Gains g = space.base();
    g.mu1 = 0.02 * std::pow(3.0, i);
    g.k2 = 0.1 + 0.7 * i;
    list.push_back(g);
  }
  list.push_back(list[2]);  // a repeat within the list: the cache answers it
  list.push_back(list[0]);
  Gains last = space.base();
  last.mu2 = 7.5;
  list.push_back(last);
  for (int i = 0; i < 3; ++i) {  // past the budget of 12 distinct points
    Gains g = space.base();
    g.mu2 = 0.5 * i;
    list.push_back(g);
  }
  return list;
}

TEST(TuneSearch, ParallelCandidatesGiveTheSequentialResultsBitForBit) {
  const Config config = ParseConfig(kSmallBatch, "test");
  const Batch batch(config);
  TuningProblem seq(config, batch, 1, nullptr), par(config, batch, 2, nullptr);
  const std::vector<Gains> list = Candidates(seq.space());
  std::vector<Evaluation> one_by_one;
  bool seq_stopped = false;
  for (const Gains& g : list) {
    try {
      one_by_one.push_back(seq.Evaluate(g));
    } catch (const StopRequest& s) {
      EXPECT_EQ(s.reason, StopReason::kBudget);
      seq_stopped = true;
      break;
    }
  }
  EXPECT_TRUE(seq_stopped);
  bool par_stopped = false;
  try {
    par.EvaluateMany(list);
  } catch (const StopRequest& s) {
    EXPECT_EQ(s.reason, StopReason::kBudget);
    par_stopped = true;
  }
  EXPECT_TRUE(par_stopped);
  EXPECT_EQ(seq.evaluations(), 12);
  EXPECT_EQ(par.evaluations(), 12);
  EXPECT_EQ(par.cache_hits(), seq.cache_hits());
  ASSERT_EQ(par.history().size(), seq.history().size());
  for (size_t i = 0; i < seq.history().size(); ++i) {
    const ScoredEvaluation& a = seq.history()[i];
    const ScoredEvaluation& b = par.history()[i];
    EXPECT_EQ(BitsOf(a.gains), BitsOf(b.gains)) << i;
    ASSERT_EQ(a.aggregate.size(), b.aggregate.size());
    EXPECT_EQ(0, std::memcmp(a.aggregate.data(), b.aggregate.data(),
                             a.aggregate.size() * sizeof(double)))
        << i;
    EXPECT_EQ(a.settled, b.settled);
  }
  EXPECT_EQ(par.Hypervolume(), seq.Hypervolume());
}

// ---- settled_fraction ----------------------------------------------------------------------

TEST(TuneSearch, SettledFractionIsMaximisedAsAnObjective) {
  const Config config = ParseConfig(
      TunerJson("LN_BOBYQA", 10, ""), "test",
      {"tuner.objectives=[\"settling_time\", \"settled_fraction\"]"});
  TuningProblem problem(
      config,
      [](const Gains& g, bool want) {
        Evaluation e = Quadratic(g, want);
        e.scenarios = 8;
        e.settled = g.mu1 > 10.0 ? 6 : 2;
        return e;
      },
      2, 1, nullptr);
  // The baseline (mu1 = 10): 2 of 8 settle; its objective is the unsettled share 0.75.
  EXPECT_EQ(problem.baseline().objectives[1], 0.75);
  EXPECT_EQ(problem.scales()[1], 0.75);
  Gains g = problem.space().base();
  g.mu1 = 12.0;
  const ScoredEvaluation e = problem.Evaluate(g);
  EXPECT_EQ(e.objectives[1], 0.25);
  EXPECT_EQ(ReportedObjective("settled_fraction", e.objectives[1]), 0.75);
  EXPECT_EQ(ReportedObjective("settling_time", 3.5), 3.5);
  EXPECT_TRUE(IsMaximized("settled_fraction"));
  EXPECT_FALSE(IsMaximized("overshoot"));
}

TEST(TuneSearch, SettledFractionMinIsAConstraint) {
  const Config config = ParseConfig(
      TunerJson("LN_BOBYQA", 10, R"(, "constraints": [{"metric": "settled_fraction", "min": 1}])"),
      "test", {"tuner.objectives=[\"settling_time\"]"});
  ASSERT_EQ(config.tuner.constraints.size(), 1u);
  EXPECT_TRUE(config.tuner.constraints[0].has_min);
  EXPECT_FALSE(config.tuner.constraints[0].has_max);
  TuningProblem problem(
      config,
      [](const Gains& g, bool want) {
        Evaluation e = Quadratic(g, want);
        e.scenarios = 4;
        e.settled = g.mu1 >= 8.0 ? 4 : 3;
        return e;
      },
      2, 1, nullptr);
  Gains g = problem.space().base();
  g.mu1 = 7.0;
  const ScoredEvaluation low = problem.Evaluate(g);
  EXPECT_FALSE(low.feasible);
  EXPECT_EQ(low.constraints[0], 0.75);
  EXPECT_DOUBLE_EQ(low.violation, 0.25);  // (1 - 0.75) / 1
  g.mu1 = 9.0;
  EXPECT_TRUE(problem.Evaluate(g).feasible);
}

TEST(TuneSearch, ConstraintBoundsAreValidated) {
  auto error_of = [](const std::string& constraint) {
    try {
      ParseConfig(TunerJson("LN_BOBYQA", 10, ", \"constraints\": [" + constraint + "]"), "test");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error_of(R"({"metric": "overshoot", "min": 2, "max": 1})"),
            "tuner.constraints[0]: min 2 > max 1");
  EXPECT_EQ(error_of(R"({"metric": "settled_fraction", "min": 1.5})"),
            "tuner.constraints[0]: settled_fraction is a share in [0, 1]; min 1.5 > 1");
  EXPECT_EQ(error_of(R"({"metric": "settled_fraktion", "min": 1})"),
            "tuner.constraints[0].metric: \"settled_fraktion\" is not a metric (did you mean "
            "\"settled_fraction\"?)");
  EXPECT_EQ(error_of(R"({"metric": "overshoot"})"), "tuner.constraints[0].max: missing required field");
  EXPECT_EQ(error_of(R"({"metric": "overshoot", "min": 0.1, "max": 1})"), "accepted");
}

// ---- The knee and the bound warnings -------------------------------------------------------

TEST(TuneSearch, TheKneeHasTheMostSettledScenarios) {
  const Config config = TwoObjectiveConfig(80, 1);
  TuningProblem problem(config, TwoObjectives, 2, 1, nullptr);
  RunTune(&problem);
  TuneOutcome none;
  const TuneSummary s = Summarize(problem, none, 1);
  ASSERT_TRUE(s.has_knee());
  long most = 0;
  for (const FrontPoint& p : s.front) most = std::max(most, p.record.settled);
  EXPECT_EQ(most, 4);
  EXPECT_EQ(s.front[s.knee].record.settled, 4);
  // The plain nearest-to-ideal point settles less: the rule is what chose the knee.
  int nearest = -1;
  double best = 0.0;
  for (size_t i = 0; i < s.front.size(); ++i) {
    double d = 0.0;
    for (double v : s.front[i].normalized) d += v * v;
    if (nearest < 0 || d < best) {
      nearest = static_cast<int>(i);
      best = d;
    }
  }
  EXPECT_LT(s.front[nearest].record.settled, 4);
  // Among the most settled, the knee is the nearest to the ideal point.
  double knee_d = 0.0;
  for (double v : s.front[s.knee].normalized) knee_d += v * v;
  for (const FrontPoint& p : s.front) {
    if (p.record.settled != 4) continue;
    double d = 0.0;
    for (double v : p.normalized) d += v * v;
    EXPECT_GE(d, knee_d);
  }
}

TEST(TuneSearch, BoundWarningsNameTheGainAndTheBound) {
  const Config config = TwoObjectiveConfig(10, 1);
  TuningProblem problem(config, TwoObjectives, 2, 1, nullptr);
  TuneSummary s;
  s.config = config;
  auto point = [&](double mu1, double k2) {
    FrontPoint p;
    p.record.gains = problem.space().base();
    p.record.gains.mu1 = mu1;
    p.record.gains.k2 = k2;
    return p;
  };
  // mu1 in [0.01, 1], k2 in [0.5, 10]: the knee at k2's maximum; 2 of 4 points at mu1's
  // minimum (more than a quarter); 1 of 4 at mu1's maximum (not more than a quarter).
  s.front = {point(0.01, 3), point(0.01 + 1e-5, 4), point(0.5, 10), point(1.0, 3)};
  s.knee = 2;
  const std::vector<std::string> w = BoundWarnings(problem.space(), s);
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], "the knee has k2 = 10 at its maximum: widen tuner.bounds.k2.max (10)");
  EXPECT_EQ(w[1],
            "2 of 4 feasible front points have mu1 at its minimum: widen tuner.bounds.mu1.min "
            "(0.01)");
  s.front[2].record.gains.k2 = 9.5;
  s.front[1].record.gains.mu1 = 0.2;
  EXPECT_TRUE(BoundWarnings(problem.space(), s).empty());
}

// A gain back from the log-scaled search space is a few ulps off its bound: the warning
// shows the value a person reads, 10, not 10.000000000000002.
TEST(TuneSearch, BoundWarningsShowNoRoundingNoise) {
  const Config config = TwoObjectiveConfig(10, 1);
  TuningProblem problem(config, TwoObjectives, 2, 1, nullptr);
  TuneSummary s;
  s.config = config;
  FrontPoint p;
  p.record.gains = problem.space().base();
  p.record.gains.k2 = 10.000000000000002;
  p.record.gains.mu1 = 0.010000000000000002;
  ASSERT_NE(p.record.gains.k2, 10.0);
  s.front = {p};
  s.knee = 0;
  const std::vector<std::string> w = BoundWarnings(problem.space(), s);
  ASSERT_EQ(w.size(), 4u);
  EXPECT_EQ(w[0], "the knee has mu1 = 0.01 at its minimum: widen tuner.bounds.mu1.min (0.01)");
  EXPECT_EQ(w[1], "the knee has k2 = 10 at its maximum: widen tuner.bounds.k2.max (10)");
}

}  // namespace
}  // namespace ringtune

namespace ringtune {
namespace {

TEST(TuneSearch, RefinementBreedsBetterPointsThanMoreDesign) {
  // The same 40-point design, then 40 more evaluations: bred from the front, or 40 more
  // Latin-hypercube points. Breeding from the front must grow the hypervolume more.
  auto run = [](bool refine, std::vector<Key>* keys) {
    const Config config = TwoObjectiveConfig(80, 7);
    TuningProblem problem(config, TwoObjectives, 2, 2, nullptr);
    RunDesign(&problem, 40);
    const DriverResult r = refine ? RunRefine(&problem, 40) : RunDesign(&problem, 40, 1);
    EXPECT_EQ(problem.evaluations(), 80);
    EXPECT_EQ(r.runs.at(0).evaluations, 40);
    for (const ScoredEvaluation& e : problem.history()) {
      EXPECT_GE(e.gains.mu1, 0.01);
      EXPECT_LE(e.gains.mu1, 1.0);
      EXPECT_GE(e.gains.k2, 0.5);
      EXPECT_LE(e.gains.k2, 10.0);
      if (keys) keys->push_back(BitsOf(e.gains));
    }
    return problem.Hypervolume();
  };
  std::vector<Key> a, b;
  const double bred = run(true, &a);
  const double design = run(false, nullptr);
  std::printf("[measured] hypervolume after 40 design points + 40 bred: %.4f, + 40 more design: "
              "%.4f\n", bred, design);
  EXPECT_GT(bred, design);
  run(true, &b);
  EXPECT_EQ(a, b) << "the same seed breeds the same points";
}


TEST(TuneSearch, TheSurrogateScreenBreedsBetterPointsThanUnscreenedDraws) {
  // The same 40-point design, then 40 bred evaluations, each the best predicted of 8 draws or
  // the first draw alone (the screen off): the screen must grow the hypervolume more.
  auto run = [](int draws) {
    const Config config = TwoObjectiveConfig(80, 7);
    TuningProblem problem(config, TwoObjectives, 2, 2, nullptr);
    RunDesign(&problem, 40);
    SearchOptions options;
    options.screen_draws = draws;
    RunRefine(&problem, 40, 0, options);
    EXPECT_EQ(problem.evaluations(), 80);
    return problem.Hypervolume();
  };
  const double screened = run(SearchOptions().screen_draws);
  const double unscreened = run(1);
  std::printf("[measured] hypervolume after 40 design points + 40 bred: screened %.4f, "
              "unscreened %.4f\n", screened, unscreened);
  EXPECT_GT(screened, unscreened);
}

TEST(TuneSearch, DriversRunInTheirListedOrder) {
  // The first optimiser run after the baseline and the design is the first listed driver's.
  auto first_after_design = [](const std::string& drivers) {
    const Config config = ParseConfig(
        TunerJson("LN_BOBYQA", 120, ""), "test",
        {"tuner.objectives=[\"settling_time\"]", "tuner.drivers=" + drivers,
         "tuner.ceres.enabled=true", "tuner.ceres.max_iterations=2"});
    TuningProblem problem(config, Quadratic, 2, 1, nullptr);
    const TuneOutcome out = RunTune(&problem);
    std::vector<DriverKind> kinds;
    for (const RunSummary& r : out.runs) {
      if (r.driver == DriverKind::kNlopt || r.driver == DriverKind::kCeres) {
        kinds.push_back(r.driver);
      }
    }
    return kinds;
  };
  const std::vector<DriverKind> nlopt_first = first_after_design(R"(["nlopt", "ceres"])");
  const std::vector<DriverKind> ceres_first = first_after_design(R"(["ceres", "nlopt"])");
  ASSERT_GE(nlopt_first.size(), 2u);
  ASSERT_GE(ceres_first.size(), 2u);
  EXPECT_EQ(nlopt_first.front(), DriverKind::kNlopt);
  EXPECT_EQ(ceres_first.front(), DriverKind::kCeres);
  EXPECT_EQ(ceres_first[1], DriverKind::kNlopt);
  EXPECT_NE(std::find(nlopt_first.begin(), nlopt_first.end(), DriverKind::kCeres),
            nlopt_first.end());
}

}  // namespace
}  // namespace ringtune
