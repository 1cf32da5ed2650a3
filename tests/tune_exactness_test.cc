// What a tuning run promises about its points: budget N is N distinct gain vectors,
// evaluation 0 is the baseline's exact bits, every gain lies inside its bounds (on a bound
// exactly), the report's stop says why the run ended, and a run that finds no feasible point
// names its constraints and the point closest to feasibility.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/tune/drivers.h"
#include "ringtune/tune/tune.h"
#include "tune_analytic.h"

namespace ringtune {
namespace {

using Bits = std::vector<std::uint64_t>;  // BitsOf() (tune_analytic.h)

/// mu1 on a log scale over [1e-6, 100] (exp(log(100)) rounds past 100), k2 linear.
Config LogBoundsConfig(long budget, const std::string& drivers = R"(["nlopt"])",
                       const std::string& extra = "") {
  return ParseConfig(R"({"tuner": {
      "bounds": {"mu1": {"min": 1e-6, "max": 100, "log": true},
                 "k2": {"min": 0.5, "max": 10, "log": false}},
      "fixed": {"mu2": 2, "k": 0.5, "k3": 1},
      "baseline": {"mu1": 10, "mu2": 2, "k": 0.5, "k2": 2, "k3": 1},
      "drivers": )" + drivers + R"(,
      "ceres": {"enabled": true, "max_iterations": 3},
      "budget": )" + std::to_string(budget) + R"(, "seed": 5)" + extra + "}}",
                     "test");
}

TEST(SearchSpaceExactness, DecodedGainsStayInsideTheirBoundsAndHitThemExactly) {
  const Config config = LogBoundsConfig(10);
  const SearchSpace space(config.tuner, config.gains);
  ASSERT_EQ(space.dim(), 2);
  // The bounds' own coordinates, and anything past them, give the bounds' exact values.
  for (const double y0 : {space.upper()[0], space.upper()[0] + 1.0, 1e300}) {
    const double y[2] = {y0, space.upper()[1]};
    const Gains g = space.Decode(y);
    EXPECT_EQ(g.mu1, 100.0);
    EXPECT_EQ(g.k2, 10.0);
  }
  for (const double y0 : {space.lower()[0], space.lower()[0] - 1.0, std::nan("")}) {
    const double y[2] = {y0, space.lower()[1]};
    const Gains g = space.Decode(y);
    EXPECT_EQ(g.mu1, 1e-6);
    EXPECT_EQ(g.k2, 0.5);
  }
  // Just inside the upper log bound, exp() may round past it: the decoded gain never does.
  double y = space.upper()[0];
  for (int i = 0; i < 200; ++i) {
    y = std::nextafter(y, 0.0);
    const double c[2] = {y, 1.0};
    const Gains g = space.Decode(c);
    EXPECT_LE(g.mu1, 100.0);
    EXPECT_GE(g.mu1, 1e-6);
  }
  EXPECT_TRUE(space.Contains(config.tuner.baseline));
  Gains outside = config.tuner.baseline;
  outside.mu1 = 200.0;
  EXPECT_FALSE(space.Contains(outside));
  Gains other_fixed = config.tuner.baseline;
  other_fixed.k = 0.25;  // a fixed gain that differs
  EXPECT_FALSE(space.Contains(other_fixed));
}

TEST(TuneExactness, EvaluationZeroIsTheBaselinesBitsAndCostsNoSimulation) {
  const Config config = LogBoundsConfig(60);
  long calls = 0;
  TuningProblem problem(
      config,
      CountingQuadratic(&calls),
      2, 1, nullptr);
  ASSERT_TRUE(problem.baseline_in_space());
  const TuneOutcome out = RunTune(&problem);
  ASSERT_FALSE(problem.history().empty());
  EXPECT_EQ(BitsOf(problem.history()[0].gains), BitsOf(config.tuner.baseline));
  EXPECT_EQ(problem.history()[0].id, 0);
  EXPECT_EQ(out.runs.front().algorithm, "baseline");
  // 60 evaluations, of which the baseline's was the constructor's simulation.
  EXPECT_EQ(problem.evaluations(), 60);
  EXPECT_EQ(calls, 60);
  // The NLopt start at the baseline's coordinates asks for the baseline itself: a cache hit,
  // not a neighbour one rounding error away (mu1 = exp(log(10)) is not 10).
  const std::vector<double> y = problem.space().Encode(config.tuner.baseline);
  EXPECT_EQ(BitsOf(problem.Decode(y.data())), BitsOf(config.tuner.baseline));
  EXPECT_NE(BitsOf(problem.space().Decode(y.data())), BitsOf(config.tuner.baseline));
}

TEST(TuneExactness, ABaselineOutsideTheBoxIsNotEvaluation0) {
  Config config = LogBoundsConfig(20);
  config.tuner.baseline.mu1 = 500.0;  // above tuner.bounds.mu1.max
  TuningProblem problem(config, Quadratic, 2, 1, nullptr);
  EXPECT_FALSE(problem.baseline_in_space());
  RunTune(&problem);
  ASSERT_FALSE(problem.history().empty());
  EXPECT_NE(problem.history()[0].gains.mu1, 500.0);
  for (const ScoredEvaluation& e : problem.history()) EXPECT_TRUE(problem.space().Contains(e.gains));
}

TEST(TuneExactness, BudgetNIsNDistinctGainVectorsWithCeresToo) {
  // Ceres asks for the residuals of its start (evaluated before without them): they are
  // simulated again, but that is not a new evaluation.
  for (const long budget : {40L, 120L}) {
    const Config config = LogBoundsConfig(budget, R"(["nlopt", "ceres"])");
    long calls = 0, residual_calls = 0;
    TuningProblem problem(
        config,
        CountingQuadratic(&calls, &residual_calls),
        2, 1, nullptr);
    const TuneOutcome out = RunTune(&problem);
    EXPECT_EQ(problem.evaluations(), budget);
    std::set<Bits> distinct;
    for (const ScoredEvaluation& e : problem.history()) distinct.insert(BitsOf(e.gains));
    EXPECT_EQ(static_cast<long>(distinct.size()), budget) << budget;
    bool ceres_ran = false;
    for (const RunSummary& r : out.runs) ceres_ran = ceres_ran || r.driver == DriverKind::kCeres;
    EXPECT_TRUE(ceres_ran) << budget;
    EXPECT_GT(residual_calls, 0) << budget;
    // Every gain of every evaluation inside its bounds.
    for (const ScoredEvaluation& e : problem.history()) {
      EXPECT_TRUE(problem.space().Contains(e.gains)) << "evaluation " << e.id;
    }
  }
}

TEST(TuneExactness, AResidualRequestForAKnownPointIsNoEvaluation) {
  const Config config = LogBoundsConfig(10, R"(["nlopt", "ceres"])");
  long calls = 0;
  TuningProblem problem(
      config,
      CountingQuadratic(&calls),
      2, 1, nullptr);
  Gains g = problem.space().base();
  g.mu1 = 3.0;
  g.k2 = 4.0;
  const ScoredEvaluation a = problem.Evaluate(g);
  EXPECT_TRUE(a.residuals.empty());
  const ScoredEvaluation b = problem.Evaluate(g, true);
  EXPECT_EQ(b.id, a.id);
  EXPECT_EQ(problem.evaluations(), 1);
  EXPECT_EQ(b.residuals, (std::vector<double>{-4.0, 1.0}));
  EXPECT_EQ(calls, 3);  // the baseline, a, and b's residuals
  const ScoredEvaluation c = problem.Evaluate(g, true);  // now cached with its residuals
  EXPECT_EQ(c.residuals, b.residuals);
  EXPECT_EQ(calls, 3);
}

TEST(TuneExactness, StopSaysWhyTheRunEnded) {
  // Built from temporary configs: the problem keeps its own copy (the sanitizer build checks
  // that nothing refers to the temporaries afterwards).
  TuningProblem problem(LogBoundsConfig(50), Quadratic, 2, 1, nullptr);
  EXPECT_EQ(std::string(StopReasonName(RunTune(&problem).stop)), "budget");
  std::atomic<bool> flag{true};
  TuningProblem stopped(LogBoundsConfig(50), Quadratic, 2, 1, nullptr);
  stopped.set_stop_token(StopToken(&flag));
  const TuneOutcome out = RunTune(&stopped);
  EXPECT_EQ(std::string(StopReasonName(out.stop)), "interrupted");
  EXPECT_TRUE(out.partial);
  EXPECT_EQ(std::string(StopReasonName(StopReason::kConverged)), "converged");
}

TEST(TuneConstraints, ARunWithNoFeasiblePointNamesEachConstraintAndTheClosestPoint) {
  // saturation_duration is mu1, in [1, 20]: mu1 <= 0.5 is out of reach.
  const Config config = ParseConfig(
      TunerJson("LN_BOBYQA", 40,
                R"(, "constraints": [{"metric": "saturation_duration", "max": 0.5}])"),
      "test");
  TuningProblem problem(config, Quadratic, 2, 1, nullptr);
  const TuneOutcome out = RunTune(&problem);
  const TuneSummary s = Summarize(problem, out, 1);
  EXPECT_FALSE(s.has_knee());
  ASSERT_GE(s.warnings.size(), 2u);
  const std::string& first = s.warnings[s.warnings.size() - 2];
  const std::string& second = s.warnings.back();
  EXPECT_NE(first.find("no evaluated point meets every constraint"), std::string::npos) << first;
  EXPECT_NE(first.find("saturation_duration <= 0.5"), std::string::npos) << first;
  EXPECT_NE(first.find("never met"), std::string::npos) << first;
  // The closest point is the one of the least mu1: the search pushes mu1 to its bound, 1.
  long closest = -1;
  double least = 1e300;
  for (const ScoredEvaluation& e : problem.history()) {
    if (e.violation < least) {
      least = e.violation;
      closest = e.id;
    }
  }
  EXPECT_NE(second.find("evaluation " + std::to_string(closest) + " "), std::string::npos)
      << second;
  EXPECT_NE(second.find("mu1=1,"), std::string::npos) << second;
  EXPECT_EQ(InfeasibleWarnings(problem), std::vector<std::string>(s.warnings.end() - 2,
                                                                  s.warnings.end()));
  // A run with a feasible point has no such warning.
  const Config reachable = ParseConfig(
      TunerJson("LN_BOBYQA", 40,
                R"(, "constraints": [{"metric": "saturation_duration", "max": 5}])"),
      "test");
  TuningProblem ok(reachable, Quadratic, 2, 1, nullptr);
  RunTune(&ok);
  EXPECT_TRUE(InfeasibleWarnings(ok).empty());
}

/// A problem whose feasible region is a small disc away from the baseline and from most of
/// the design: settling_time = mu1 (minimised), overshoot = k2; constraint saturation_duration
/// = distance from (15, 8) <= 1.
Evaluation Disc(const Gains& g, bool) {
  Evaluation e;
  e.aggregate.assign(kNumMetrics, 0.0);
  e.aggregate[kSettling] = g.mu1;
  e.aggregate[kOvershoot] = g.k2;
  e.aggregate[kSaturation] = std::hypot(g.mu1 - 15.0, g.k2 - 8.0);
  e.settled = 1;
  e.scenarios = 1;
  return e;
}

TEST(TuneConstraints, TheRefinementBreedsTowardsFeasibilityAndThenAlongIt) {
  // No NLopt: the design and then the refinement alone must find the disc and fill its front.
  for (const long seed : {1L, 2L, 3L}) {
    const Config config = ParseConfig(
        TunerJson("LN_BOBYQA", 160,
                  R"(, "constraints": [{"metric": "saturation_duration", "max": 1}])"),
        "test",
        {"tuner.objectives=[\"settling_time\", \"overshoot\"]", "tuner.drivers=[\"ceres\"]",
         "tuner.ceres.enabled=false", "tuner.initial_design=0.1",
         "tuner.seed=" + std::to_string(seed)});
    TuningProblem problem(config, Disc, 2, 1, nullptr);
    RunTune(&problem);
    ASSERT_TRUE(problem.archive().has_feasible()) << seed;
    long feasible = 0;
    for (const ScoredEvaluation& e : problem.history()) feasible += e.feasible ? 1 : 0;
    // The front of the disc is its lower-left arc; the refinement fills it.
    EXPECT_GE(static_cast<long>(problem.archive().size()), 10) << seed;
    EXPECT_GE(feasible, 40) << seed;
  }
}

}  // namespace
}  // namespace ringtune
