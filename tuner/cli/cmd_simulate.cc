// ringtune simulate CONFIG [--set k=v ...] [--csv FILE] [--every N] [--json FILE]
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "ringtune/config/config.h"
#include "ringtune/eval/plant.h"
#include "ringtune/eval/trace.h"
#include "ringtune/report/report.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"

namespace ringtune {

namespace {

struct SimulateOptions {
  std::string config = "builtin:paper_case2_damped";
  std::vector<std::string> sets;
  std::string csv;
  long every = 1;
  std::string json;
};

std::string Summary(const Config& config, const Plant& plant, const SimStatus& status,
                    const SeriesExtremes& x, const Metrics& m) {
  std::string s;
  auto line = [&s](const std::string& key, const std::string& value) {
    s += fmt::format("  {:<22} {}\n", key, value);
  };
  s += fmt::format("{}: T = {} s, dt = {} s, {} steps, leader {}{}\n", config.name, plant.sim.T,
                   plant.sim.dt, plant.sim.Steps(), LeaderKindName(plant.leader.params().kind),
                   !plant.reference.feedforward ? ""
                   : UsesFeedForward(plant)
                       ? ", v_ref with feed-forward"
                       : ", v_ref with feed-forward (zero: the leader frame does not turn)");
  line("termination", fmt::format("{} at t = {:.2f} s", TerminationName(status.termination),
                                  status.t_end));
  line("final ring error", fmt::format("{:.6g} m", m.final_ring_error));
  line("f1 min / max", fmt::format("{:.6g} / {:.6g} m^2", x.f1_min, x.f1_max));
  line("f2 min / max", fmt::format("{:.6g} / {:.6g} m^2", x.f2_min, x.f2_max));
  for (int i = 0; i < 3; ++i) {
    line(fmt::format("u_{} min / max", "xyz"[i]),
         fmt::format("{:.6g} / {:.6g} m/s^2 (limit {:g})", x.u_min[i], x.u_max[i],
                     plant.controller.ubar[i]));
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

int Run(const SimulateOptions& o) {
  const Config config = LoadConfig(o.config, o.sets);
  const std::vector<std::string> inputs = InputsOf(o.config);
  if (!o.csv.empty()) CheckWritable(o.csv, inputs, "--csv");
  if (!o.json.empty()) {
    if (o.json == o.csv) throw OutputError("--json and --csv name the same file '" + o.csv + "'");
    std::vector<std::string> others = inputs;
    if (!o.csv.empty()) others.push_back(o.csv);
    CheckWritable(o.json, others, "--json");
  }

  const Plant plant = MakePlant(config, BaseScenario(config));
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

  std::fputs(Summary(config, plant, status, extremes, m).c_str(), stdout);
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
  CLI::App* cmd = app->add_subcommand("simulate", "Simulate a config's base scenario");
  cmd->add_option("CONFIG", o->config,
                  "Config file, or builtin:NAME (default: builtin:paper_case2_damped)");
  AddSetOption(cmd, &o->sets);
  cmd->add_option("--csv", o->csv, "Write the time series to this CSV file");
  cmd->add_option("--every", o->every, "One CSV row every N steps (default 1)")
      ->check(CLI::Range(1L, 1000000000L));
  cmd->add_option("--json", o->json, "Write the metrics and the resolved config to this file");
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
