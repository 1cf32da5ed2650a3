// ringtune compare CONFIG [--budget N] [--out FILE] [--threads N] [--seed S] [--set k=v ...]
//
// The gradient family (mu2 = 0, with its v_ref cap) against the damped family (mu2 searched,
// no cap), on the same batch: first at their configured gains (compare.gradient and
// compare.damped), then each tuned with the same budget and seed. Both fronts are normalised
// by the same scales (tuner.baseline's objectives on the batch), so their hypervolumes are
// comparable. Report schema "ringtune.compare/1".
#include <fmt/format.h>

#include <memory>

#include "tuner/cli.h"
#include "tuner/commands.h"
#include "tuner/io.h"
#include "tuner/report.h"

namespace ringtune {

namespace {

/// The config of one family: the base config with the family's search space.
Config FamilyConfig(const Config& base, bool gradient) {
  nlohmann::json doc = base.resolved;
  nlohmann::json& t = doc["tuner"];
  if (!t.contains("bounds")) t["bounds"] = nlohmann::json::object();
  if (!t.contains("fixed")) t["fixed"] = nlohmann::json::object();
  if (gradient) {
    t["bounds"].erase("mu2");
    t["fixed"]["mu2"] = 0.0;
    t["fixed"].erase("vref_max");
    const GainBounds& b = base.compare.gradient_vref_max;
    t["bounds"]["vref_max"] = {{"min", b.min}, {"max", b.max}, {"log", b.log}};
  } else {
    t["bounds"].erase("vref_max");
    t["fixed"]["vref_max"] = nullptr;  // no cap
  }
  return ConfigFromJson(doc, base.name);
}

std::string Winner(double gradient, double damped) {
  const double scale = std::max({std::fabs(gradient), std::fabs(damped), 1e-300});
  if (std::fabs(gradient - damped) <= 1e-9 * scale) return "tie";
  return damped < gradient ? "damped" : "gradient";
}

/// Objectives of fixed gains on the batch (one evaluation, not tuned).
nlohmann::json ConfiguredJson(const Config& config, const Batch& batch, const Gains& g,
                              int threads) {
  const Evaluation e = Evaluate(batch, config.aggregation, g, threads);
  nlohmann::json obj = nlohmann::json::object();
  for (const std::string& name : config.tuner.objectives) obj[name] = e.aggregate[MetricIndex(name)];
  return {{"gains", GainsJson(g)}, {"objectives", obj}, {"settled", e.settled},
          {"diverged", e.diverged}};
}

int Run(const SearchRunOptions& o) {
  const Config config = LoadSearchConfig(o);
  const std::string out = o.out.empty() ? "results/" + config.name + "-compare.json" : o.out;
  CheckWritable(out);
  const int threads = ThreadsOf(o);
  const std::vector<std::string>& names = config.tuner.objectives;

  // 1. At the configured gains.
  const Batch batch(config);
  const nlohmann::json cg = ConfiguredJson(config, batch, config.compare.gradient, threads);
  const nlohmann::json cd = ConfiguredJson(config, batch, config.compare.damped, threads);
  nlohmann::json configured_verdict = nlohmann::json::object();
  for (const std::string& n : names) {
    configured_verdict[n] = Winner(cg["objectives"][n].get<double>(), cd["objectives"][n].get<double>());
  }

  // 2. Each family tuned with the same budget and seed.
  nlohmann::json families = nlohmann::json::array();
  std::vector<nlohmann::json> reports;
  for (const bool gradient : {true, false}) {
    const Config fc = FamilyConfig(config, gradient);
    const char* family = gradient ? "gradient" : "damped";
    std::fprintf(stderr, "compare: tuning the %s family (budget %ld, seed %ld)...\n", family,
                 fc.tuner.budget, fc.tuner.seed);
    nlohmann::json rep = TuneReport(fc, threads);
    std::fprintf(stderr, "compare: %s: %ld evaluations, %zu front points, HV %.6g\n", family,
                 rep["evaluations"].get<long>(), rep["pareto"].size(),
                 rep["hypervolume"]["value"].get<double>());
    nlohmann::json best = nlohmann::json::object();
    for (const std::string& n : names) {
      double b = kInf;
      for (const auto& p : rep["pareto"]) {
        if (p["feasible"].get<bool>()) b = std::min(b, p["objectives"][n].get<double>());
      }
      best[n] = std::isfinite(b) ? nlohmann::json(b) : nlohmann::json(nullptr);
    }
    families.push_back({{"name", family},
                        {"configured", gradient ? cg : cd},
                        {"baseline", rep["baseline"]},
                        {"pareto", rep["pareto"]},
                        {"knee", rep["knee"]},
                        {"hypervolume", rep["hypervolume"]},
                        {"best", best},
                        {"evaluations", rep["evaluations"]},
                        {"runs", rep["runs"]},
                        {"search_space", rep["config"]["tuner"]}});
  }
  nlohmann::json tuned_verdict = nlohmann::json::object();
  for (const std::string& n : names) {
    const auto& g = families[0]["best"][n];
    const auto& d = families[1]["best"][n];
    if (g.is_null() || d.is_null()) {
      tuned_verdict[n] = g.is_null() && d.is_null() ? "none feasible" : (g.is_null() ? "damped" : "gradient");
    } else {
      tuned_verdict[n] = Winner(g.get<double>(), d.get<double>());
    }
  }
  const double hg = families[0]["hypervolume"]["value"].get<double>();
  const double hd = families[1]["hypervolume"]["value"].get<double>();

  nlohmann::json report;
  report["schema"] = "ringtune.compare/1";
  report["tool"] = ToolJson();
  report["config"] = config.resolved;
  report["seed"] = config.tuner.seed;
  report["budget"] = config.tuner.budget;
  report["threads"] = threads;
  report["objectives"] = names;
  report["normalization"] = families[1]["hypervolume"]["normalization"];
  report["configured"] = {{"gradient", cg}, {"damped", cd}, {"verdict", configured_verdict}};
  report["families"] = families;
  report["tuned_verdict"] = tuned_verdict;
  report["hypervolume_verdict"] = {{"gradient", hg}, {"damped", hd}, {"winner", Winner(-hg, -hd)}};
  WriteFileAtomic(out, report.dump(2) + "\n");

  // The side-by-side table.
  std::string t = fmt::format("{} ({} scenarios): gradient (mu2 = 0, capped) vs damped\n",
                              config.name, batch.size());
  t += fmt::format("  {:<22} {:>13} {:>13} {:>9}   {:>13} {:>13} {:>9}\n", "objective",
                   "gradient", "damped", "verdict", "gradient", "damped", "verdict");
  t += fmt::format("  {:<22} {:>37}   {:>37}\n", "", "-- configured gains --",
                   "-- best on tuned front --");
  auto num = [](const nlohmann::json& v) {
    return v.is_null() ? std::string("-") : fmt::format("{:.5g}", v.get<double>());
  };
  for (const std::string& n : names) {
    t += fmt::format("  {:<22} {:>13} {:>13} {:>9}   {:>13} {:>13} {:>9}\n", n,
                     num(cg["objectives"][n]), num(cd["objectives"][n]),
                     configured_verdict[n].get<std::string>(), num(families[0]["best"][n]),
                     num(families[1]["best"][n]), tuned_verdict[n].get<std::string>());
  }
  t += fmt::format("  {:<22} {:>13} {:>13} {:>9}   {:>13.5g} {:>13.5g} {:>9}\n", "hypervolume",
                   "", "", "", hg, hd, Winner(-hg, -hd));
  t += fmt::format("report {}\n", out);
  std::fputs(t.c_str(), stdout);
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace

void AddCompareCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<SearchRunOptions>();
  CLI::App* cmd = app->add_subcommand(
      "compare", "Gradient (mu2 = 0) vs damped reference: configured, then both tuned");
  AddSearchRunOptions(cmd, o.get(), "Report path (default results/<config>-compare.json)",
                      "Evaluations per family (overrides tuner.budget)");
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
