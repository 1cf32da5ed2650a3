// The library entry points of ringtune::tune: Tune() with a stop token, FamilyConfig(), and
// summaries that agree with the problem they came from.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "ringtune/tune/compare.h"
#include "ringtune/tune/sanity.h"
#include "ringtune/tune/tune.h"
#include "tune_analytic.h"

namespace ringtune {
namespace {

TEST(TuneApi, ASetStopTokenGivesAnEmptyPartialSummary) {
  const Config config = LoadConfig("builtin:ci_sanity", {"tuner.budget=20"});
  std::atomic<bool> stop{true};
  TuneOptions options;
  options.threads = 1;
  options.stop = StopToken(&stop);
  const TuneSummary s = Tune(config, options);
  EXPECT_TRUE(s.partial);
  EXPECT_EQ(s.stop, StopReason::kInterrupted);
  EXPECT_EQ(s.evaluations, 0);
  EXPECT_TRUE(s.front.empty());
  EXPECT_FALSE(s.has_knee());
  EXPECT_EQ(s.baseline.gains.mu1, config.tuner.baseline.mu1);  // the baseline still ran
}

TEST(TuneApi, StopTokenStopsMidRun) {
  const Config config = ParseConfig(TunerJson("LN_BOBYQA", 200, ""), "test",
                                    {"tuner.objectives=[\"settling_time\"]"});
  TuningProblem problem(config, Quadratic, 2, 1, nullptr);
  std::atomic<bool> stop{false};
  problem.set_stop_token(StopToken(&stop));
  problem.on_evaluation = [&stop](const TuningProblem& p, const ScoredEvaluation&) {
    if (p.evaluations() == 7) stop.store(true);
  };
  const TuneOutcome outcome = RunTune(&problem);
  EXPECT_TRUE(outcome.partial);
  EXPECT_EQ(outcome.stop, StopReason::kInterrupted);
  EXPECT_EQ(problem.evaluations(), 7);
  ASSERT_FALSE(outcome.runs.empty());
  EXPECT_EQ(outcome.runs.back().stop, StopReason::kInterrupted);
  EXPECT_EQ(outcome.runs.back().termination, "interrupted");
}

TEST(TuneApi, SummaryFrontHoldsTheArchivedEvaluations) {
  const Config config = ParseConfig(TunerJson("LN_BOBYQA", 60, ""), "test",
                                    {"tuner.objectives=[\"settling_time\", \"saturation_duration\"]"});
  TuningProblem problem(config, Quadratic, 2, 1, nullptr);
  const TuneSummary s = Summarize(problem, RunTune(&problem), 1);
  ASSERT_EQ(s.front.size(), problem.archive().size());
  for (size_t i = 0; i < s.front.size(); ++i) {
    const ArchiveEntry& e = problem.archive().entries()[i];
    EXPECT_EQ(s.front[i].record.id, e.id);
    EXPECT_EQ(s.front[i].record.objectives, e.f);
    EXPECT_EQ(s.front[i].record.gains.mu1, e.x[0]);
    EXPECT_EQ(s.front[i].record.gains.k2, e.x[3]);
    EXPECT_EQ(s.front[i].record.aggregate[kSaturation], s.front[i].record.gains.mu1);
  }
  EXPECT_EQ(s.knee, KneeOf(problem));
  EXPECT_EQ(s.hypervolume, problem.Hypervolume());
  EXPECT_EQ(s.evaluations, problem.evaluations());
  EXPECT_LE(s.evaluations, 60);
}

TEST(TuneApi, FamilyConfigsHaveTheFamiliesSearchSpaces) {
  const Config base = LoadConfig("builtin:paper_tune");
  const Config g = FamilyConfig(base, true);
  EXPECT_TRUE(g.tuner.is_fixed[1]);
  EXPECT_EQ(g.tuner.fixed[1], 0.0);
  EXPECT_TRUE(g.tuner.has_bounds[5]);
  EXPECT_EQ(g.tuner.bounds[5].min, base.compare.gradient_vref_max.min);
  EXPECT_EQ(g.tuner.bounds[5].max, base.compare.gradient_vref_max.max);
  EXPECT_EQ(g.resolved["tuner"]["fixed"]["mu2"], 0.0);
  const Config d = FamilyConfig(base, false);
  EXPECT_TRUE(d.tuner.is_fixed[5]);
  EXPECT_TRUE(std::isinf(d.tuner.fixed[5]));
  EXPECT_FALSE(d.tuner.has_bounds[5]);
  EXPECT_TRUE(d.resolved["tuner"]["fixed"]["vref_max"].is_null());
  // Each resolves to a config that reloads to itself.
  for (const Config* c : {&g, &d}) {
    EXPECT_EQ(ConfigFromJson(c->resolved, c->name).resolved, c->resolved);
  }
}

TEST(TuneApi, VerdictsPickTheLowerValue) {
  EXPECT_EQ(Winner(2.0, 1.0), Verdict::kDamped);
  EXPECT_EQ(Winner(1.0, 2.0), Verdict::kGradient);
  EXPECT_EQ(Winner(1.0, 1.0 + 1e-12), Verdict::kTie);
  EXPECT_STREQ(VerdictName(Verdict::kNoneFeasible), "none feasible");
}

TEST(TuneApi, WinnerOfAnyNumberOfFamilies) {
  const double nan = std::nan("");
  // Two values: exactly Winner()'s verdicts, as indexes (0 = gradient, 1 = damped).
  for (const auto& [g, d] : std::vector<std::pair<double, double>>{
           {2.0, 1.0}, {1.0, 2.0}, {1.0, 1.0 + 1e-12}, {0.0, 0.0}, {3.0, 3.5}}) {
    const Verdict two = Winner(g, d);
    const int n = WinnerOf({g, d});
    EXPECT_EQ(n, two == Verdict::kGradient ? 0 : (two == Verdict::kDamped ? 1 : kVerdictTie))
        << g << " " << d;
  }
  EXPECT_EQ(WinnerOf({3.0, 2.0, 1.0}), 2);
  EXPECT_EQ(WinnerOf({3.0, 0.5, 1.0, 2.0}), 1);
  EXPECT_EQ(WinnerOf({1.0, 2.0, 1.0 + 1e-12}), kVerdictTie);  // the two lowest tie
  EXPECT_EQ(WinnerOf({1.0, 1.0 + 1e-6, 5.0}), 0);             // not within 1e-9
  EXPECT_EQ(WinnerOf({nan, 2.0, 3.0}), 1);                    // no value never wins
  EXPECT_EQ(WinnerOf({nan, 3.0}), 1);
  EXPECT_EQ(WinnerOf({nan, nan, nan}), kVerdictNoneFeasible);
}

TEST(TuneApi, FeedForwardFamiliesAddTheTermToTheirFamilysSearchSpace) {
  Config base = LoadConfig("builtin:paper_tune");
  base.reference.feedforward = true;  // the families set it, whatever the base says
  for (CompareFamily f : {CompareFamily::kGradient, CompareFamily::kDamped,
                          CompareFamily::kDampedFf, CompareFamily::kGradientFf}) {
    SCOPED_TRACE(CompareFamilyName(f));
    const Config c = FamilyConfig(base, f);
    const Config plain = FamilyConfig(base, IsGradientFamily(f));
    EXPECT_EQ(c.reference.feedforward, IsFeedForwardFamily(f));
    EXPECT_EQ(c.resolved["tuner"], plain.resolved["tuner"]);
    EXPECT_EQ(c.resolved.contains("reference"), IsFeedForwardFamily(f));
    EXPECT_EQ(ConfigFromJson(c.resolved, c.name).resolved, c.resolved);
  }
  EXPECT_STREQ(CompareFamilyName(CompareFamily::kDampedFf), "damped_ff");
  EXPECT_STREQ(CompareFamilyName(CompareFamily::kGradientFf), "gradient_ff");
}

}  // namespace
}  // namespace ringtune
