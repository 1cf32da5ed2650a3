// ringtune sanity CONFIG [--out FILE] [--threads N] [--set k=v ...]
//
// A small tuning run for CI (ringtune::Sanity). Exit 0 only if the run is sound (a
// non-dominated front, finite values, within sanity.max_wall_time_s) and one feasible front
// point meets every sanity.thresholds bound (and, with sanity.no_worse_than_baseline, is no
// worse than the baseline on each objective). Otherwise exit 1, naming each failed check and
// by how much it failed.
#include <fmt/format.h>

#include <memory>

#include "ringtune/eval/batch.h"
#include "ringtune/report/report.h"
#include "ringtune/tune/sanity.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"

namespace ringtune {

namespace {

struct SanityOptions {
  std::string config = "builtin:ci_sanity";
  std::vector<std::string> sets;
  std::string out;
  int threads = 0;
};

int Run(const SanityOptions& o) {
  const Config config = LoadConfig(o.config, o.sets);
  if (!o.out.empty()) CheckWritable(o.out, InputsOf(o.config), "--out");
  TuneOptions options;
  options.threads = o.threads > 0 ? o.threads : DefaultThreads();
  const SanitySummary summary = Sanity(config, options);
  if (!o.out.empty()) WriteFileAtomic(o.out, TuneReportJson(summary.tune).dump(2) + "\n");
  std::fputs(FrontTable(summary.tune).c_str(), stdout);
  for (const std::string& w : summary.tune.warnings) {
    std::fprintf(stderr, "sanity: warning: %s\n", w.c_str());
  }
  if (summary.passed()) {
    std::printf("sanity: PASS (%ld evaluations, %.1f s, %zu front points, hypervolume %.6g)\n",
                summary.tune.evaluations, summary.tune.wall_time_s, summary.tune.front.size(),
                summary.tune.hypervolume);
    std::fflush(stdout);
    return kExitOk;
  }
  std::fflush(stdout);
  for (const std::string& f : summary.failures) {
    std::fprintf(stderr, "sanity: FAIL: %s\n", f.c_str());
  }
  return kExitFailure;
}

}  // namespace

void AddSanityCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<SanityOptions>();
  CLI::App* cmd = app->add_subcommand("sanity", "A quick tuning run that passes or fails, for CI");
  cmd->add_option("CONFIG", o->config, "Config file, or builtin:NAME (default builtin:ci_sanity)");
  AddSetOption(cmd, &o->sets);
  cmd->add_option("--out", o->out, "Also write the Pareto report here");
  cmd->add_option("--threads", o->threads, "OpenMP threads")->check(CLI::Range(1, kMaxThreads));
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
