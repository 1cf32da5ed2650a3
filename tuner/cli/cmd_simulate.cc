// ringtune simulate CONFIG [--set k=v ...] [--csv FILE] [--every N] [--json FILE]
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "ringtune/config/config.h"
#include "ringtune/config/json.h"
#include "ringtune/eval/plant.h"
#include "ringtune/eval/scenarios.h"
#include "ringtune/eval/trace.h"
#include "ringtune/report/report.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"
#include "tuner/cli/pick.h"

namespace ringtune {

namespace {

struct SimulateOptions {
  SimdWidth simd = SimdWidth::kAuto;  // accepted for uniformity: one scenario runs at width 1
  std::string config = "builtin:paper_case2_damped";
  bool config_given = false;
  std::string from_report;
  PointSelector selector;
  std::string scenario;
  std::vector<std::string> sets;
  std::string csv;
  long every = 1;
  std::string json;
};

std::string Summary(const Config& config, const std::string& scenario, const Plant& plant,
                    const SimStatus& status, const SeriesExtremes& x, const Metrics& m) {
  std::string s;
  auto line = [&s](const std::string& key, const std::string& value) {
    s += fmt::format("  {:<22} {}\n", key, value);
  };
  s += fmt::format("{}: T = {} s, dt = {} s, {} steps, leader {}{}\n", Printable(config.name), plant.sim.T,
                   plant.sim.dt, plant.sim.Steps(), LeaderKindName(plant.leader.params().kind),
                   !plant.reference.feedforward ? ""
                   : UsesFeedForward(plant)
                       ? ", v_ref with feed-forward"
                       : ", v_ref with feed-forward (zero: the leader frame does not turn)");
  s += fmt::format("  {:<22} {}\n", "scenario", scenario);
  s += fmt::format("  {:<22} {}\n", "gains", GainsListText(config.gains));
  line("termination", fmt::format("{} at t = {:.2f} s", TerminationName(status.termination),
                                  status.t_end));
  line("final ring error", fmt::format("{:.6g} m", m.final_ring_error));
  // A range no finite sample gave: the run diverged before (or overflowed from) its start.
  auto range = [&status](double lo, double hi, const char* unit) {
    if (SeriesExtremes::Seen(lo, hi)) return fmt::format("{:.6g} / {:.6g} {}", lo, hi, unit);
    return fmt::format("none (no finite sample: {} at t = {:.2f} s)",
                       TerminationName(status.termination), status.t_end);
  };
  line("f1 min / max", range(x.f1_min, x.f1_max, "m^2"));
  line("f2 min / max", range(x.f2_min, x.f2_max, "m^2"));
  for (int i = 0; i < 3; ++i) {
    line(fmt::format("u_{} min / max", "xyz"[i]),
         range(x.u_min[i], x.u_max[i], "m/s^2") +
             fmt::format(" (limit {:g})", plant.controller.ubar[i]));
  }
  line("time saturated", fmt::format("{:.2f} s", m.saturation_duration));
  s += "metrics:\n";
  for (int i = 0; i < kNumMetrics; ++i) {
    const std::string& name = MetricNames()[i];
    std::string value = fmt::format("{:.6g} {}", MetricAt(m, i), MetricUnit(name));
    if (name == "settling_time" && !m.settled) value += " (not settled: penalised value)";
    line(name, value);
  }
  line("settled", m.settled ? "true" : "false");
  line("diverged", m.diverged ? "true" : "false");
  return s;
}

/// The scenario --scenario names: an index into the resolved batch or a scenario's name.
ScenarioSpec ChooseScenario(const Config& config, const std::string& which) {
  const std::vector<ScenarioSpec> list = ResolveScenarios(config);
  const bool digits = !which.empty() && which.find_first_not_of("0123456789") == std::string::npos;
  if (digits) {
    const size_t i = which.size() <= 9 ? std::stoul(which) : list.size();
    if (i < list.size()) return list[i];
    throw UsageError(fmt::format("--scenario {}: the batch of {} has {} scenarios (index 0 to {})",
                                 Clip(which), Printable(config.name), list.size(), list.size() - 1));
  }
  std::string names;
  for (const ScenarioSpec& s : list) {
    if (s.name == which) return s;
    if (names.size() < 400) names += (names.empty() ? "" : ", ") + Printable(s.name);
  }
  throw UsageError("--scenario '" + Clip(which) + "': no scenario of that name in the batch of " +
                   Printable(config.name) + " (" + std::to_string(list.size()) + " scenarios: " + names +
                   (names.size() >= 400 ? ", ..." : "") + "; `ringtune scenarios` lists them)");
}

int Run(const SimulateOptions& o) {
  if (!o.from_report.empty() && o.config_given) {
    throw UsageError("--from-report takes the config from the report; drop CONFIG '" + o.config +
                     "' (use --set to change a field)");
  }
  if (o.from_report.empty() && o.selector.given()) {
    throw UsageError("--point, --where and --minimise select a point of --from-report REPORT");
  }
  std::vector<std::string> inputs;
  Config config = CommandConfig("simulate", o.config, o.from_report, o.sets, o.selector, true,
                                &inputs);
  const ScenarioSpec scenario =
      o.scenario.empty() ? BaseScenario(config) : ChooseScenario(config, o.scenario);
  // Which scenario of the batch this is, so that its metrics are not read as the batch's
  // aggregates that evaluate and tune's table show.
  const std::vector<ScenarioSpec> batch = ResolveScenarios(config);
  long index = -1;
  if (o.scenario.empty()) {
    if (config.scenarios.include_base) index = 0;
  } else {
    // ChooseScenario() accepted it: an index in range, or a name in the batch.
    if (o.scenario.find_first_not_of("0123456789") == std::string::npos) {
      index = std::stol(o.scenario);
    } else {
      for (size_t i = 0; i < batch.size() && index < 0; ++i) {
        if (batch[i].name == o.scenario) index = static_cast<long>(i);
      }
    }
  }
  const std::string scenario_text =
      index >= 0 && batch.size() == 1
          ? fmt::format("{}: the only scenario of the batch", Printable(scenario.name))
      : index >= 0
          ? fmt::format("{}: scenario {} of the batch's {} (evaluate and tune's table give "
                        "aggregates over all {}; --scenario I simulates another)",
                        Printable(scenario.name), index, batch.size(), batch.size())
          : fmt::format("{}: the config's own scenario, not in its batch of {} "
                        "(scenarios.include_base is false; --scenario I simulates one of them)",
                        Printable(scenario.name), batch.size());
  if (!o.csv.empty()) CheckWritable(o.csv, inputs, "--csv");
  if (!o.json.empty()) {
    if (o.json == o.csv) throw OutputError("--json and --csv name the same file '" + o.csv + "'");
    std::vector<std::string> others = inputs;
    if (!o.csv.empty()) others.push_back(o.csv);
    CheckWritable(o.json, others, "--json");
  }

  const Plant plant = MakePlant(config, scenario);
  MetricsAccumulator metrics(
      MakeMetricSettings(plant, SettleTolerance(config, plant.ring.radius)), plant.ring);
  SeriesExtremes extremes;
  const bool want_csv = !o.csv.empty();
  std::unique_ptr<AtomicFile> csv_file;
  if (want_csv) csv_file = std::make_unique<AtomicFile>(o.csv);
  CsvRecorder csv(o.every, plant.sim.Steps(), csv_file.get());
  const SimStatus status = Simulate(plant, config.gains, [&](const Sample& s) {
    metrics(s);
    extremes(s);
    if (want_csv) csv(s);
  });
  const Metrics m = metrics.Finish(status);

  std::fputs(Summary(config, scenario_text, plant, status, extremes, m).c_str(), stdout);
  std::fflush(stdout);
  if (want_csv) {
    csv.Finish();
    csv_file->Commit();
  }
  if (!o.json.empty()) {
    WriteFileAtomic(o.json, SimulateReportJson(config, status, m, extremes).dump(2) + "\n");
  }
  return kExitOk;
}

}  // namespace

void AddSimulateCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app->add_subcommand("simulate", "Simulate a config's base scenario (or --scenario)");
  AddSimdOption(cmd, &o->simd);
  cmd->add_option("CONFIG", o->config,
                  "Config file, or builtin:NAME (default: builtin:paper_case2_damped)")
      ->each([o](const std::string&) { o->config_given = true; });
  cmd->add_option("--from-report", o->from_report,
                  "Take the config, and the gains of the --point, from this Pareto report");
  AddPointSelectorOptions(cmd, &o->selector);
  cmd->add_option("--scenario", o->scenario,
                  "Simulate this scenario of the batch (a name or an index, as `ringtune "
                  "scenarios` lists them) instead of the base scenario");
  AddSetOption(cmd, &o->sets);
  cmd->add_option("--csv", o->csv, "Write the time series to this CSV file");
  cmd->add_option("--every", o->every, "One CSV row every N steps (default 1)")
      ->check(CLI::Range(1L, 1000000000L));
  cmd->add_option("--json", o->json, "Write the metrics and the resolved config to this file");
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
