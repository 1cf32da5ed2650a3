// The compare report (ringtune.compare/1): the configured gains, each family's tuned front and
// the verdicts.
#include "ringtune/report/report.h"

#include <cmath>
#include <string>
#include <vector>

#include "tuner/report/report_common.h"

namespace ringtune {

using internal::BaselineJson;
using internal::FrontJson;
using internal::HypervolumeJson;
using internal::KneeJson;
using internal::ReportedJson;
using internal::RunsJson;

namespace {

/// "settled" counts of the batch's "scenarios" (a key of the report).
nlohmann::json ConfiguredJson(const std::vector<std::string>& names, const ConfiguredPoint& p) {
  return {{"gains", GainsJson(p.gains)},
          {"objectives", ReportedJson(names, p.objectives)},
          {"settled", p.settled},
          {"diverged", p.diverged}};
}

/// Per objective, the winner's name; and per family, how many objectives it wins.
nlohmann::json WinsJson(const CompareSummary& s, const std::vector<int>& v) {
  nlohmann::json wins = nlohmann::json::object();
  for (size_t k = 0; k < s.families.size(); ++k) {
    long c = 0;
    for (int w : v) c += w == static_cast<int>(k) ? 1 : 0;
    wins[s.families[k].name] = c;
  }
  return wins;
}

nlohmann::json BestJson(const std::vector<std::string>& names, const FamilySummary& f) {
  nlohmann::json best = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) {
    const double b = i < f.best.size() ? f.best[i] : std::nan("");
    best[names[i]] =
        std::isnan(b) ? nlohmann::json(nullptr) : nlohmann::json(ReportedObjective(names[i], b));
  }
  return best;
}

nlohmann::json VerdictsJson(const CompareSummary& s, const std::vector<std::string>& names,
                            const std::vector<int>& v) {
  nlohmann::json j = nlohmann::json::object();
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = s.VerdictText(v[i]);
  return j;
}

}  // namespace

nlohmann::json CompareReportJson(const CompareSummary& s) {
  const std::vector<std::string>& names = s.config.tuner.objectives;
  nlohmann::json families = nlohmann::json::array();
  for (const FamilySummary& f : s.families) {
    const TuneSummary& t = f.tuned;
    families.push_back({{"name", f.name},
                        {"configured", ConfiguredJson(names, f.configured)},
                        {"baseline", BaselineJson(t)},
                        {"pareto", FrontJson(t)},
                        {"knee", KneeJson(t)},
                        {"hypervolume", HypervolumeJson(t)},
                        {"best", BestJson(names, f)},
                        {"evaluations", t.evaluations},
                        {"runs", RunsJson(t)},
                        {"search_space", t.config.resolved["tuner"]},
                        {"warnings", f.warnings}});
  }
  nlohmann::json report;
  report["schema"] = "ringtune.compare/1";
  report["tool"] = ToolJson();
  report["config"] = s.config.resolved;
  report["seed"] = s.config.tuner.seed;
  report["budget"] = s.config.tuner.budget;
  report["threads"] = s.threads;
  if (s.ranks > 0) report["ranks"] = s.ranks;
  report["objectives"] = names;
  // Every family has the same normalisation (compare.h).
  report["normalization"] = families[1]["hypervolume"]["normalization"];
  nlohmann::json configured = nlohmann::json::object();
  nlohmann::json hypervolume = nlohmann::json::object();
  for (const FamilySummary& f : s.families) {
    configured[f.name] = ConfiguredJson(names, f.configured);
    hypervolume[f.name] = f.tuned.hypervolume;
  }
  configured["verdict"] = VerdictsJson(s, names, s.configured_verdict);
  hypervolume["winner"] = s.VerdictText(s.hypervolume_verdict);
  report["configured"] = configured;
  report["families"] = families;
  report["tuned_verdict"] = VerdictsJson(s, names, s.tuned_verdict);
  report["hypervolume_verdict"] = hypervolume;
  report["scenarios"] = s.scenarios;
  // The knees side by side: one front point per family (the point `pick --family` gives).
  nlohmann::json knees = nlohmann::json::object();
  for (const FamilySummary& f : s.families) {
    const TuneSummary& t = f.tuned;
    if (!t.has_knee()) {
      knees[f.name] = nullptr;
      continue;
    }
    const FrontPoint& k = t.front[t.knee];
    knees[f.name] = {{"index", t.knee},
                     {"id", k.record.id},
                     {"objectives", ReportedJson(names, k.record.objectives)},
                     {"settled", k.record.settled}};
  }
  report["knee_comparison"] = {{"families", knees},
                               {"verdict", VerdictsJson(s, names, s.knee_verdict)},
                               {"wins", WinsJson(s, s.knee_verdict)}};
  // The hypervolumes, all in the one normalisation of "normalization".
  nlohmann::json volumes = nlohmann::json::object();
  for (const FamilySummary& f : s.families) volumes[f.name] = f.tuned.hypervolume;
  report["hypervolume_comparison"] = {{"families", volumes},
                                      {"winner", s.VerdictText(s.hypervolume_verdict)}};
  // The best values join different front points of a family: what each family wins there.
  report["best_wins"] = WinsJson(s, s.tuned_verdict);
  nlohmann::json warnings = nlohmann::json::array();
  for (const FamilySummary& f : s.families)
    for (const std::string& w : f.warnings) warnings.push_back(f.name + ": " + w);
  report["warnings"] = warnings;
  return report;
}

}  // namespace ringtune
