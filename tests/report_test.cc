// Reports built from typed summaries.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "ringtune/report/report.h"
#include "tune_analytic.h"

namespace ringtune {
namespace {

TEST(TunerDriversConstraintReport, InfeasiblePointsAreFlaggedWhenNoneIsFeasible) {
  // saturation_duration = mu1 >= 1 > 0.5 everywhere: nothing is feasible.
  const Config config = ParseConfig(
      TunerJson("LN_BOBYQA", 60, R"(, "constraints": [{"metric": "saturation_duration", "max": 0.5}])"),
      "test", {"tuner.objectives=[\"settling_time\", \"saturation_duration\"]"});
  TuningProblem problem(config, Quadratic, 2, 1, nullptr);
  TuneOutcome outcome;
  outcome.runs = RunNlopt(&problem, 60).runs;
  EXPECT_FALSE(problem.archive().has_feasible());
  EXPECT_EQ(KneeOf(problem), -1);
  EXPECT_EQ(problem.Hypervolume(), 0.0);
  const nlohmann::json report = TuneReportJson(Summarize(problem, outcome, 1));
  ASSERT_FALSE(report.at("pareto").empty());
  for (const auto& e : report.at("pareto")) {
    EXPECT_FALSE(e.at("feasible").get<bool>());
    EXPECT_GT(e.at("violation").get<double>(), 0.0);
    const auto flags = e.at("flags").get<std::vector<std::string>>();
    EXPECT_NE(std::find(flags.begin(), flags.end(), "infeasible"), flags.end());
    EXPECT_GT(e.at("objectives").at("saturation_duration").get<double>(), 0.5);
  }
  EXPECT_TRUE(report.at("knee").is_null());
  EXPECT_FALSE(report.at("baseline").at("feasible").get<bool>());
}

}  // namespace
}  // namespace ringtune

TEST(MarkupEscape, EntitiesForTheFiveMarkupCharactersAndNoControlCharacters) {
  EXPECT_EQ(ringtune::MarkupEscape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&apos;");
  EXPECT_EQ(ringtune::MarkupEscape(std::string("x\x01y\x1f\tz\n\r")), "x?y?\tz\n\r");
  EXPECT_EQ(ringtune::MarkupEscape("r\xc3\xa9sultat.json"), "r\xc3\xa9sultat.json");  // UTF-8 kept
}
