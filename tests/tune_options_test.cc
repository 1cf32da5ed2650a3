// SearchOptions: its defaults are valid, IsValid() names the field, the value and the rule of
// every broken range, Tune() and RunTune() refuse invalid options, and the fields reach the
// drivers (a changed field changes the search).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "ringtune/config/errors.h"
#include "ringtune/tune/search_options.h"
#include "ringtune/tune/tune.h"
#include "tune_analytic.h"

namespace ringtune {
namespace {

TEST(SearchOptions, TheDefaultsAreValid) {
  std::string error = "untouched";
  EXPECT_TRUE(SearchOptions().IsValid(&error));
  EXPECT_EQ(error, "");
  EXPECT_TRUE(SearchOptions().IsValid(nullptr));
}

TEST(SearchOptions, IsValidNamesTheFieldTheValueAndTheRule) {
  struct Case {
    void (*set)(SearchOptions*);
    const char* message;
  };
  const std::vector<Case> cases = {
      {[](SearchOptions* o) { o->refine_batch = 0; }, "refine_batch: 0 must be >= 1"},
      {[](SearchOptions* o) { o->sigma_start = -1; }, "sigma_start: -1 must be finite and > 0"},
      {[](SearchOptions* o) { o->sigma_end = 0.1; },
       "sigma_end: 0.1 must be <= sigma_start (0.05)"},
      {[](SearchOptions* o) { o->screen_draws = 0; }, "screen_draws: 0 must be >= 1"},
      {[](SearchOptions* o) { o->global_slots = 8; }, "global_slots: 8 must be < refine_batch (8)"},
      {[](SearchOptions* o) { o->global_draws = 0; }, "global_draws: 0 must be >= 1"},
      {[](SearchOptions* o) { o->optimism = -0.5; }, "optimism: -0.5 must be >= 0"},
      {[](SearchOptions* o) { o->surrogate_clip = 0; }, "surrogate_clip: 0 must be finite and > 0"},
      {[](SearchOptions* o) { o->feasible_slack = 1.0 / 0.0; },
       "feasible_slack: inf must be finite"},
      {[](SearchOptions* o) { o->relearn_every = 0; }, "relearn_every: 0 must be >= 1"},
      {[](SearchOptions* o) { o->nlopt_max_restarts = -1; }, "nlopt_max_restarts: -1 must be >= 0"},
  };
  for (const Case& c : cases) {
    SearchOptions o;
    c.set(&o);
    std::string error;
    EXPECT_FALSE(o.IsValid(&error)) << c.message;
    EXPECT_EQ(error, c.message);
  }
}

TEST(SearchOptions, TuneAndRunTuneRefuseInvalidOptions) {
  const Config config =
      ParseConfig(TunerJson("LN_BOBYQA", 30, ""), "test", {"tuner.objectives=[\"settling_time\"]"});
  TuningProblem problem(config, Quadratic, 2, 1, nullptr);
  SearchOptions bad;
  bad.refine_batch = 0;
  EXPECT_THROW(RunTune(&problem, bad), InvalidArgument);
  EXPECT_EQ(problem.evaluations(), 0);  // refused before any evaluation
  TuneOptions options;
  options.search = bad;
  try {
    Tune(LoadConfig("builtin:ci_sanity", {"tuner.budget=10"}), options);
    FAIL() << "Tune() accepted refine_batch = 0";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(std::string(e.what()), "search options: refine_batch: 0 must be >= 1");
  }
}

TEST(SearchOptions, TheFieldsReachTheRefinement) {
  // The same config and seed with another batch width and step scale: the refinement's
  // candidates differ, the design's (before it) do not.
  const Config config =
      ParseConfig(TunerJson("LN_BOBYQA", 80, ""), "test",
                  {"tuner.objectives=[\"settling_time\", \"saturation_duration\"]"});
  auto gains_of = [&config](const SearchOptions& o) {
    TuningProblem problem(config, Quadratic, 2, 1, nullptr);
    RunTune(&problem, o);
    std::vector<std::vector<std::uint64_t>> out;
    for (const ScoredEvaluation& e : problem.history()) out.push_back(BitsOf(e.gains));
    return out;
  };
  const auto base = gains_of(SearchOptions());
  SearchOptions other;
  other.refine_batch = 4;
  other.global_slots = 1;
  other.sigma_start = 0.2;
  const auto changed = gains_of(other);
  ASSERT_EQ(base.size(), changed.size());
  EXPECT_EQ(base.front(), changed.front());  // evaluation 0, the baseline
  EXPECT_NE(base, changed);
  EXPECT_EQ(base, gains_of(SearchOptions()));  // and the defaults reproduce themselves
}

}  // namespace
}  // namespace ringtune
