// ringtune sanity CONFIG [--out FILE] [--junit FILE] [--threads N] [--digits N] [--set k=v ...]
//
// A small tuning run for CI (ringtune::Sanity). Exit 0 only if the run is sound (a
// non-dominated front, finite values, within sanity.max_wall_time_s unless that only warns)
// and one feasible front point meets every sanity.thresholds bound (and, with
// sanity.no_worse_than_baseline, is no worse than the baseline on each objective, and with
// sanity.min_improvement > 0, better than it by that much on one objective). Otherwise exit 1,
// naming each failed check and by how much it failed. --out writes the Pareto report with a
// "sanity" block; --junit one JUnit testcase per check.
#include <fmt/format.h>

#include <cmath>
#include <memory>

#include "ringtune/eval/batch.h"
#include "ringtune/report/report.h"
#include "ringtune/tune/sanity.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"
#include "tuner/cli/pick.h"

namespace ringtune {

namespace {

struct SanityOptions {
  SimdWidth simd = SimdWidth::kAuto;
  std::string config = "builtin:ci_sanity";
  std::vector<std::string> sets;
  std::string out;
  std::string junit;
  int threads = 0;
  int digits = kCompact;
  int ranks_per_run = 0;
};

int Run(const SanityOptions& o) {
  ApplyRanksPerRun(o.ranks_per_run);
  const Config config = LoadConfig(o.config, o.sets);
  const std::vector<std::string> inputs = InputsOf(o.config);
  OnWriter([&] {
    if (!o.out.empty()) CheckWritable(o.out, inputs, "--out");
    if (!o.junit.empty()) {
      if (o.junit == o.out) throw OutputError("--junit and --out name the same file '" + o.out + "'");
      std::vector<std::string> others = inputs;
      if (!o.out.empty()) others.push_back(o.out);
      CheckWritable(o.junit, others, "--junit");
    }
  });
  TuneOptions options;
  options.simd = o.simd;
  options.threads = o.threads > 0 ? o.threads : DefaultThreads();
  options.distributor = CliDistributor();
  const SanitySummary summary = Sanity(config, options);
  // Every rank has the same checks but its own clock: rank 0's status is the job's (main.cc).
  if (!IsWriter()) return summary.passed() ? kExitOk : kExitFailure;
  if (!o.out.empty()) WriteFileAtomic(o.out, SanityReportJson(summary).dump(2) + "\n");
  if (!o.junit.empty()) {
    WriteFileAtomic(o.junit, SanityJunitXml(summary, "ringtune.sanity." + config.name));
  }
  std::fputs(FrontTable(summary.tune, o.digits).c_str(), stdout);
  for (const std::string& w : summary.tune.warnings) {
    std::fprintf(stderr, "sanity: warning: %s\n", w.c_str());
  }
  for (const std::string& w : summary.warnings) {
    std::fprintf(stderr, "sanity: warning: %s\n", w.c_str());
  }
  for (const SanityCheck& c : summary.checks) {
    const std::string margin =
        std::isfinite(c.margin) ? fmt::format(", margin {:.6g}{}{}", c.margin,
                                              c.unit.empty() ? "" : " ", c.unit)
                                : "";
    std::fputs(fmt::format("sanity: {:<4} {}{}: {}\n",
                           c.passed    ? "ok"
                           : c.skipped ? "SKIP"
                           : c.warning ? "WARN"
                                       : "FAIL",
                           c.name, margin, c.detail)
                   .c_str(),
               stdout);
  }
  if (summary.point >= 0) {
    const FrontPoint& p = summary.tune.front[static_cast<size_t>(summary.point)];
    std::fputs(fmt::format("sanity: {} point: pareto[{}], evaluation {}, --gains {}\n",
                           summary.passed() ? "passing" : "closest", summary.point, p.record.id,
                           GainsListText(p.record.gains))
                   .c_str(),
               stdout);
  }
  if (summary.passed()) {
    std::printf("sanity: PASS (%ld evaluations, %.1f s, %zu front points, hypervolume %.6g)\n",
                summary.tune.evaluations, summary.tune.wall_time_s, summary.tune.front.size(),
                summary.tune.hypervolume);
    std::fflush(stdout);
    return kExitOk;
  }
  // The verdict goes to stdout, as PASS does, naming the failed checks; stderr repeats each
  // failure in full.
  std::string failed;
  long skipped = 0;
  for (const SanityCheck& c : summary.checks) {
    if (!c.passed && !c.warning && !c.skipped) failed += (failed.empty() ? "" : ", ") + c.name;
    skipped += c.skipped ? 1 : 0;
  }
  std::fputs(fmt::format("sanity: FAIL (failed: {}{}; {} evaluations, {:.1f} s)\n",
                         failed.empty() ? std::string("-") : failed,
                         skipped > 0 ? fmt::format("; {} checks not run", skipped) : "",
                         summary.tune.evaluations, summary.tune.wall_time_s)
                 .c_str(),
             stdout);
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
  AddSimdOption(cmd, &o->simd);
  cmd->add_option("CONFIG", o->config, "Config file, or builtin:NAME (default builtin:ci_sanity)");
  AddSetOption(cmd, &o->sets);
  cmd->add_option("--out", o->out, "Also write the Pareto report, with its \"sanity\" block, here");
  cmd->add_option("--junit", o->junit, "Also write JUnit XML here: one testcase per check");
  cmd->add_option("--threads", o->threads, "OpenMP threads")->check(CLI::Range(1, kMaxThreads));
  AddDigitsOption(cmd, &o->digits);
  AddRanksPerRunOption(cmd, &o->ranks_per_run);
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
