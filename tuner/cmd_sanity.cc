// ringtune sanity CONFIG [--out FILE] [--threads N] [--set k=v ...]
//
// A small tuning run for CI. Exit 0 only if the report is valid (schema, keys, a
// non-dominated front, finite values, within sanity.max_wall_time_s) and one feasible front
// point meets every sanity.thresholds bound (and, with sanity.no_worse_than_baseline, is no
// worse than the baseline on each objective). Otherwise exit 1, naming each failed check and
// by how much it failed.
#include <fmt/format.h>

#include <memory>

#include "tuner/cli.h"
#include "tuner/commands.h"
#include "tuner/io.h"
#include "tuner/report.h"

namespace ringtune {

std::vector<std::string> CheckReport(const nlohmann::json& r, const SanitySpec& spec) {
  std::vector<std::string> failures;
  if (!r.contains("schema") || r["schema"] != "ringtune.pareto/1") {
    failures.push_back("schema: expected \"ringtune.pareto/1\"");
    return failures;
  }
  for (const char* key : {"tool", "config", "seed", "threads", "evaluations", "wall_time_s",
                          "objectives", "aggregation", "baseline", "pareto", "knee",
                          "hypervolume", "runs"}) {
    if (!r.contains(key)) failures.push_back(fmt::format("report: missing key \"{}\"", key));
  }
  if (!failures.empty()) return failures;
  const auto& names = r["objectives"];
  const auto& front = r["pareto"];
  auto vec = [&](const nlohmann::json& e) {
    std::vector<double> f;
    for (const auto& n : names) {
      const auto& v = e["objectives"][n.get<std::string>()];
      f.push_back(v.is_number() ? v.get<double>() : std::nan(""));
    }
    return f;
  };
  for (size_t i = 0; i < front.size(); ++i) {
    for (double x : vec(front[i])) {
      if (!std::isfinite(x)) failures.push_back(fmt::format("pareto[{}]: non-finite objective", i));
    }
    for (const char* g : {"mu1", "mu2", "k", "k2", "k3"}) {
      const auto& v = front[i]["gains"][g];
      if (!v.is_number() || !std::isfinite(v.get<double>())) {
        failures.push_back(fmt::format("pareto[{}].gains.{}: not a finite number", i, g));
      }
    }
  }
  for (size_t i = 0; i < front.size(); ++i) {
    for (size_t j = 0; j < front.size(); ++j) {
      if (i != j && front[i]["feasible"].get<bool>() && Dominates(vec(front[i]), vec(front[j]))) {
        failures.push_back(fmt::format("pareto: point {} dominates point {}", i, j));
      }
    }
  }
  const double hv = r["hypervolume"]["value"].is_number() ? r["hypervolume"]["value"].get<double>()
                                                          : std::nan("");
  if (!std::isfinite(hv)) failures.push_back("hypervolume: not a finite number");
  const double wall = r["wall_time_s"].get<double>();
  if (wall > spec.max_wall_time_s) {
    failures.push_back(fmt::format("wall time: {:.1f} s > max {:.1f} s (over by {:.1f} s)", wall,
                                   spec.max_wall_time_s, wall - spec.max_wall_time_s));
  }
  if (!failures.empty()) return failures;

  // One feasible point must meet every bound together.
  const std::vector<double> base = vec(r["baseline"]);
  auto misses = [&](const nlohmann::json& e) {
    std::vector<std::string> m;
    const std::vector<double> f = vec(e);
    for (const ConstraintSpec& t : spec.thresholds) {
      const double v = e["objectives"][t.metric].get<double>();
      if (v > t.max) m.push_back(fmt::format("{} = {:.6g} > {:.6g} (over by {:.6g})", t.metric, v, t.max, v - t.max));
    }
    if (spec.no_worse_than_baseline) {
      for (size_t i = 0; i < f.size(); ++i) {
        if (f[i] > base[i]) {
          m.push_back(fmt::format("{} = {:.6g} is worse than the baseline's {:.6g} (by {:.6g})",
                                  names[i].get<std::string>(), f[i], base[i], f[i] - base[i]));
        }
      }
    }
    return m;
  };
  long best = -1;
  size_t fewest = SIZE_MAX;
  std::vector<std::string> best_misses;
  for (size_t i = 0; i < front.size(); ++i) {
    if (!front[i]["feasible"].get<bool>()) continue;
    const std::vector<std::string> m = misses(front[i]);
    if (m.size() < fewest) {
      fewest = m.size();
      best = static_cast<long>(i);
      best_misses = m;
    }
  }
  if (best < 0) {
    failures.push_back("pareto: no feasible point");
  } else if (!best_misses.empty()) {
    for (const std::string& m : best_misses) {
      failures.push_back(fmt::format("thresholds: no front point meets them all; the closest, "
                                     "pareto[{}], has {}", best, m));
    }
  }
  return failures;
}

namespace {

struct SanityOptions {
  std::string config = "builtin:ci_sanity";
  std::vector<std::string> sets;
  std::string out;
  int threads = 0;
};

int Run(const SanityOptions& o) {
  const Config config = LoadConfig(o.config, o.sets);
  if (!o.out.empty()) CheckWritable(o.out);
  const int threads = o.threads > 0 ? o.threads : DefaultThreads();
  const nlohmann::json report = TuneReport(config, threads);
  if (!o.out.empty()) WriteFileAtomic(o.out, report.dump(2) + "\n");
  const std::vector<std::string> failures = CheckReport(report, config.sanity);
  std::fputs(FrontTable(report).c_str(), stdout);
  if (failures.empty()) {
    std::printf("sanity: PASS (%ld evaluations, %.1f s, %zu front points, hypervolume %.6g)\n",
                report["evaluations"].get<long>(), report["wall_time_s"].get<double>(),
                report["pareto"].size(), report["hypervolume"]["value"].get<double>());
    std::fflush(stdout);
    return kExitOk;
  }
  std::fflush(stdout);
  for (const std::string& f : failures) std::fprintf(stderr, "sanity: FAIL: %s\n", f.c_str());
  return kExitFailure;
}

}  // namespace

void AddSanityCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<SanityOptions>();
  CLI::App* cmd = app->add_subcommand("sanity", "A quick tuning run that passes or fails, for CI");
  cmd->add_option("CONFIG", o->config, "Config file, or builtin:NAME (default builtin:ci_sanity)");
  AddSetOption(cmd, &o->sets);
  cmd->add_option("--out", o->out, "Also write the Pareto report here");
  cmd->add_option("--threads", o->threads, "OpenMP threads")->check(CLI::Range(1, 4096));
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
