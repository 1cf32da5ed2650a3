#include "tuner/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tuner/commands.h"

namespace ringtune {

TuneOutcome RunTune(TuningProblem* problem) {
  const TunerSpec& t = problem->config().tuner;
  TuneOutcome out;
  const int n = problem->space().dim();
  const bool ceres_on =
      t.ceres.enabled && std::find(t.drivers.begin(), t.drivers.end(), "ceres") != t.drivers.end();
  const long ceres_share =
      ceres_on ? std::min(problem->budget() / 4, (2L * n + 2) * (t.ceres.max_iterations + 1)) : 0;
  for (const std::string& driver : t.drivers) {
    std::string stopped;
    if (driver == "nlopt") {
      const long share = problem->remaining() - (ceres_on ? ceres_share : 0);
      if (share <= 0) continue;
      std::vector<RunSummary> runs = RunNlopt(problem, share, &stopped);
      out.runs.insert(out.runs.end(), runs.begin(), runs.end());
    } else if (driver == "ceres" && ceres_on) {
      const int knee = KneeOf(*problem);
      const Gains start = knee >= 0 ? GainsOfEntry(problem->archive().entries()[knee]) : t.baseline;
      const long share = std::min(ceres_share, problem->remaining());
      if (share < 2L * n + 2) continue;
      out.runs.push_back(RunCeres(problem, start, share, &stopped));
    }
    if (stopped == "interrupted") {
      out.partial = true;
      out.stop = stopped;
      break;
    }
    if (stopped == "budget") out.stop = stopped;
  }
  return out;
}

int KneeOf(const TuningProblem& problem) {
  std::vector<std::vector<double>> pts;
  std::vector<int> index;
  const auto& entries = problem.archive().entries();
  for (size_t i = 0; i < entries.size(); ++i) {
    if (!entries[i].feasible) continue;
    pts.push_back(problem.Normalized(entries[i].f));
    index.push_back(static_cast<int>(i));
  }
  const int k = KneeIndex(pts);
  return k < 0 ? -1 : index[k];
}

namespace {

nlohmann::json ObjectivesJson(const TuningProblem& p, const std::vector<double>& f) {
  nlohmann::json j = nlohmann::json::object();
  const auto& names = p.config().tuner.objectives;
  for (size_t i = 0; i < names.size(); ++i) j[names[i]] = f[i];
  return j;
}

nlohmann::json RunJson(const RunSummary& r) {
  return {{"driver", r.driver},         {"algorithm", r.algorithm},
          {"weights", r.weights},       {"start", r.start},
          {"best_value", r.best_value}, {"best_id", r.best_id},
          {"best_gains", GainsJson(r.best_gains)}, {"termination", r.termination},
          {"evaluations", r.evaluations}};
}

}  // namespace

nlohmann::json BuildReport(const TuningProblem& p, const TuneOutcome& outcome, int threads) {
  const Config& c = p.config();
  const TunerSpec& t = c.tuner;
  nlohmann::json r;
  r["schema"] = "ringtune.pareto/1";
  r["tool"] = ToolJson();
  r["config"] = c.resolved;
  r["seed"] = t.seed;
  r["threads"] = threads;
  r["evaluations"] = p.evaluations();
  r["wall_time_s"] = outcome.wall_time_s;
  r["objectives"] = t.objectives;
  nlohmann::json agg = nlohmann::json::object();
  for (const std::string& name : t.objectives) {
    agg[name] = AggregationName(c.aggregation.For(MetricIndex(name)));
  }
  r["aggregation"] = agg;
  nlohmann::json cons = nlohmann::json::array();
  for (const ConstraintSpec& cs : t.constraints) cons.push_back({{"metric", cs.metric}, {"max", cs.max}});
  r["constraints"] = cons;
  r["partial"] = outcome.partial;
  r["stop"] = outcome.stop;

  const EvalRecord& b = p.baseline();
  r["baseline"] = {{"gains", GainsJson(b.gains)},
                   {"objectives", ObjectivesJson(p, b.objectives)},
                   {"feasible", b.feasible},
                   {"aggregate", AggregateJson(b.aggregate)}};

  nlohmann::json front = nlohmann::json::array();
  const auto& entries = p.archive().entries();
  for (const ArchiveEntry& e : entries) {
    const bool dominates = Dominates(e.f, b.objectives);
    front.push_back({{"id", e.id},
                     {"gains", GainsJson(GainsOfEntry(e))},
                     {"objectives", ObjectivesJson(p, e.f)},
                     {"normalized", ObjectivesJson(p, p.Normalized(e.f))},
                     {"feasible", e.feasible},
                     {"violation", e.violation},
                     {"dominates_baseline", dominates},
                     {"flags", e.flags}});
  }
  r["pareto"] = front;

  const int knee = KneeOf(p);
  if (knee >= 0) {
    r["knee"] = {{"index", knee},
                 {"id", entries[knee].id},
                 {"gains", GainsJson(GainsOfEntry(entries[knee]))},
                 {"objectives", ObjectivesJson(p, entries[knee].f)},
                 {"rule", "the feasible front point nearest (Euclidean) to the ideal point 0 in "
                          "the normalised objective space"}};
  } else {
    r["knee"] = nullptr;
  }
  std::vector<double> ref_units;
  for (double s : p.scales()) ref_units.push_back(kHypervolumeReference * s);
  r["hypervolume"] = {
      {"value", p.Hypervolume()},
      {"reference_point", std::vector<double>(t.objectives.size(), kHypervolumeReference)},
      {"reference_point_units", ObjectivesJson(p, ref_units)},
      {"normalization",
       {{"rule", "f_i / s_i, s_i = the baseline's value of objective i on this batch (1 where "
                 "that value is 0); ideal point 0"},
        {"scales", ObjectivesJson(p, p.scales())}}}};
  nlohmann::json runs = nlohmann::json::array();
  for (const RunSummary& rs : outcome.runs) runs.push_back(RunJson(rs));
  r["runs"] = runs;
  return r;
}

nlohmann::json TuneReport(
    const Config& config, int threads,
    const std::function<void(const TuningProblem&, const EvalRecord&)>& on_evaluation) {
  const Batch batch(config);
  const auto t0 = std::chrono::steady_clock::now();
  TuningProblem problem(config, batch, threads, nullptr);
  problem.on_evaluation = on_evaluation;
  TuneOutcome outcome = RunTune(&problem);
  outcome.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return BuildReport(problem, outcome, threads);
}

std::string FrontTable(const nlohmann::json& report) {
  const auto& names = report.at("objectives");
  std::string t = fmt::format("{:>5} {:>6}  {:>9} {:>9} {:>9} {:>9} {:>9} {:>8}", "", "id", "mu1",
                              "mu2", "k", "k2", "k3", "vref_max");
  for (const auto& n : names) t += fmt::format(" {:>14}", n.get<std::string>().substr(0, 14));
  t += "  flags\n";
  auto row = [&](const std::string& label, const nlohmann::json& e, const std::string& flags) {
    const auto& g = e.at("gains");
    std::string vm = g.at("vref_max").is_null() ? "-" : fmt::format("{:.3g}", g.at("vref_max").get<double>());
    std::string line = fmt::format("{:>5} {:>6}  {:>9.4g} {:>9.4g} {:>9.4g} {:>9.4g} {:>9.4g} {:>8}",
                                   label, e.contains("id") ? std::to_string(e.at("id").get<long>()) : "-",
                                   g.at("mu1").get<double>(), g.at("mu2").get<double>(),
                                   g.at("k").get<double>(), g.at("k2").get<double>(),
                                   g.at("k3").get<double>(), vm);
    for (const auto& n : names) line += fmt::format(" {:>14.5g}", e.at("objectives").at(n.get<std::string>()).get<double>());
    return line + "  " + flags + "\n";
  };
  t += row("base", report.at("baseline"), "baseline gains");
  const auto& front = report.at("pareto");
  const long knee_id = report.at("knee").is_null() ? -2 : report.at("knee").at("id").get<long>();
  const size_t shown = std::min<size_t>(front.size(), 30);
  for (size_t i = 0; i < front.size(); ++i) {
    const auto& e = front[i];
    const bool is_knee = e.at("id").get<long>() == knee_id;
    if (i >= shown && !is_knee) continue;
    std::string flags;
    if (is_knee) flags += "knee ";
    if (e.at("dominates_baseline").get<bool>()) flags += "dominates-baseline ";
    if (!e.at("feasible").get<bool>()) flags += "infeasible ";
    for (const auto& f : e.at("flags")) flags += f.get<std::string>() + " ";
    t += row(std::to_string(i), e, flags);
  }
  if (front.size() > shown) t += fmt::format("({} of {} front points shown; all are in the report)\n", shown, front.size());
  return t;
}

}  // namespace ringtune
