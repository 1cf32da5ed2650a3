// ringtune compare CONFIG [--budget N] [--out FILE] [--threads N] [--seed S] [--set k=v ...]
//
// The families of compare.families (default: the gradient family, mu2 = 0 with its v_ref cap,
// against the damped family, mu2 searched, no cap; damped_ff and gradient_ff add the
// feed-forward of the ring's motion), on the same batch: first at their configured gains
// (compare.gradient and compare.damped), then each tuned with the same budget and seed. All
// fronts are normalised by the same scales (tuner.baseline's objectives on the batch, with the
// paper's reference), so their hypervolumes are comparable. Report schema "ringtune.compare/1".
#include <fmt/format.h>

#include <memory>

#include "ringtune/report/report.h"
#include "ringtune/tune/compare.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"

namespace ringtune {

namespace {

int Run(const SearchRunOptions& o) {
  ApplyRanksPerRun(o.ranks_per_run);
  const Config config = LoadSearchConfig(o);
  const std::string out =
      o.out.empty() ? "results/" + SafeStem(config.name) + "-compare.json" : o.out;
  OnWriter([&] {
    if (o.out.empty()) EnsureResultsDirectory();
    CheckWritable(out, InputsOf(o.config), "--out");
  });
  TuneOptions options;
  options.simd = o.simd;
  options.threads = ThreadsOf(o);
  options.distributor = CliDistributor();
  // Under MPI, rank 0 tells of the families it tunes itself (the others are replayed).
  const CompareSummary summary =
      Compare(config, options, [](const Config& fc, const char* family) {
        std::fprintf(stderr, "compare: tuning the %s family (budget %ld, seed %ld)...\n", family,
                     fc.tuner.budget, fc.tuner.seed);
      });
  if (!IsWriter()) return kExitOk;
  for (const FamilySummary& f : summary.families) {
    std::fprintf(stderr, "compare: %s: %ld evaluations, %zu front points, HV %.6g\n",
                 f.name.c_str(), f.tuned.evaluations, f.tuned.front.size(),
                 f.tuned.hypervolume);
  }
  WriteFileAtomic(out, CompareReportJson(summary).dump(2) + "\n");
  std::fputs((CompareTable(summary) + fmt::format("report {}\n", out)).c_str(), stdout);
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace

void AddCompareCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<SearchRunOptions>();
  CLI::App* cmd = app->add_subcommand(
      "compare",
      "Reference families (compare.families; default gradient, mu2 = 0, vs damped): "
      "configured, then each tuned");
  AddSearchRunOptions(cmd, o.get(), "Report path (default results/<config>-compare.json)",
                      "Evaluations per family (overrides tuner.budget)");
  AddSimdOption(cmd, &o->simd);
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
