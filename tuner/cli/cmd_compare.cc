// ringtune compare CONFIG [--budget N] [--out FILE] [--threads N] [--seed S] [--resume|--force]
//                 [--set k=v ...]
//
// The families of compare.families (default: the gradient family, mu2 = 0 with its v_ref cap,
// against the damped family, mu2 searched, no cap; damped_ff and gradient_ff add the
// feed-forward of the ring's motion), on the same batch: first at their configured gains
// (compare.gradient and compare.damped), then each tuned with the same budget and seed. All
// fronts are normalised by the same scales (tuner.baseline's objectives on the batch, with the
// paper's reference), so their hypervolumes are comparable. Report schema "ringtune.compare/1".
//
// Each family's evaluations are journaled in FILE.<family>.journal next to the report (FILE
// the --out path): --resume replays them and continues an interrupted compare to the report an
// uninterrupted one writes; --force starts over. An existing report is refused without either.
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <vector>

#include "ringtune/config/io.h"
#include "ringtune/report/report.h"
#include "ringtune/tune/compare.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"

namespace ringtune {

namespace {

struct CompareCommandOptions : SearchRunOptions {
  bool resume = false;
  bool force = false;
};

/// FILE.<family>.journal: family `family`'s journal next to report `out`.
std::string FamilyJournalPath(const std::string& out, CompareFamily family) {
  return out + "." + CompareFamilyName(family) + ".journal";
}

int Run(const CompareCommandOptions& o) {
  ApplyRanksPerRun(o.ranks_per_run);
  const Config config = LoadSearchConfig(o);
  if (o.resume && o.out.empty()) {
    throw UsageError("--resume needs --out FILE (the journals FILE.<family>.journal are next "
                     "to it)");
  }
  // Signals stop the run from here on: before the journals and before any simulation.
  StopSignals signals;
  const std::vector<std::string> inputs = InputsOf(o.config);
  const std::vector<CompareFamily>& families = config.compare.families;
  const size_t n = families.size();
  std::string out;
  // One journal per family, locked until the run ends; under MPI rank 0 holds them.
  std::vector<std::unique_ptr<Journal>> journals(n);
  OnWriter([&] {
    if (!o.out.empty()) CheckOutputPath(o.out, inputs, "--out");
    out = o.out.empty()
              ? FreeReportPath("results/" + SafeStem(config.name) + "-compare",
                               "." + std::string(CompareFamilyName(families[0])) + ".journal")
              : o.out;
    CheckWritable(out, inputs, "--out");  // before any work
    if (!o.resume && !o.force && ::access(out.c_str(), F_OK) == 0) {
      throw OutputError("report '" + out + "' already exists (an earlier compare); --resume "
                        "continues that run, --force starts over");
    }
    for (size_t k = 0; k < n; ++k) {
      const std::string path = FamilyJournalPath(out, families[k]);
      CheckOutputPath(path, inputs, kJournalOutput);
      // A resume needs the first family's journal; a later family's may not exist yet.
      const bool resume = o.resume && (k == 0 || ::access(path.c_str(), F_OK) == 0);
      journals[k] = std::make_unique<Journal>(path, FamilyJournalHeader(config, families[k]),
                                              resume, o.force);
      if (!journals[k]->warning().empty()) {
        std::fprintf(stderr, "compare: warning: %s\n", journals[k]->warning().c_str());
      }
      if (!journals[k]->replay().empty()) {
        std::fprintf(stderr, "compare: %s: resuming %zu journaled evaluations\n",
                     CompareFamilyName(families[k]), journals[k]->replay().size());
      }
    }
    // --force starts over: the report of the run it replaces goes now.
    if (o.force && ::unlink(out.c_str()) != 0 && errno != ENOENT) {
      throw IoError("cannot remove the earlier report '" + out + "' (--force starts over): " +
                    std::strerror(errno));
    }
  });
  Distributor* distributor = CliDistributor();
  if (distributor != nullptr) out = FromWriter(out);
  std::vector<Journal*> journal_views;
  for (const auto& j : journals) journal_views.push_back(j.get());

  TuneOptions options;
  options.simd = o.simd;
  options.threads = ThreadsOf(o);
  options.distributor = distributor;
  options.stop = StopToken(&StopFlag());
  // Progress over the whole compare: family i of n, the ETA counting the families to come.
  Progress progress(config.tuner.progress_every, "compare: ");
  const long hold_after = TestHoldAfter();
  long before = 0;   // evaluations of the families already tuned
  long current = 0;  // evaluations of the running family
  size_t index = 0;  // families started
  size_t running = 0;  // the running family's index into families
  if (IsWriter()) {
    options.on_evaluation = [&](const TuningProblem& p, const ScoredEvaluation&) {
      progress.Update(p);
      current = p.evaluations();
      if (hold_after > 0 && before + current == hold_after) HoldForASignal();
    };
  }
  options.on_start = [&](const TuningProblem& p, size_t scenarios) {
    (void)scenarios;
    (void)p;
    if (hold_after == 0 && running == 0 && IsWriter()) HoldForASignal();
  };
  // Under MPI, rank 0 tells of the families it tunes itself (the others are replayed).
  const CompareSummary summary = Compare(
      config, options,
      [&](const Config& fc, const char* family) {
        before += current;
        current = 0;
        ++index;
        for (size_t k = 0; k < n; ++k)
          if (std::string(CompareFamilyName(families[k])) == family) running = k;
        progress.Stage(fmt::format("compare: {} ({} of {}): ", family, index, n),
                       fc.tuner.budget * static_cast<long>(n - index));
        std::fprintf(stderr, "compare: tuning the %s family (%zu of %zu, budget %ld, seed %ld)...\n",
                     family, index, n, fc.tuner.budget, fc.tuner.seed);
      },
      journal_views);
  progress.Finish();
  if (!IsWriter()) return summary.partial ? StopSignals::ExitStatus() : kExitOk;
  if (summary.partial) {
    size_t k = 0;
    while (k + 1 < n && !summary.families[k].tuned.partial) ++k;
    std::fprintf(stderr,
                 "compare: stopped by %s while tuning the %s family (%zu of %zu, %ld of %ld "
                 "evaluations); no report written; the journals %s.<family>.journal are kept: "
                 "`ringtune compare ... --out %s --resume` continues the compare\n",
                 StopSignals::SignalName(), summary.families[k].name.c_str(), k + 1, n,
                 summary.families[k].tuned.evaluations, config.tuner.budget, out.c_str(),
                 out.c_str());
    return StopSignals::ExitStatus();
  }
  for (const FamilySummary& f : summary.families) {
    std::fprintf(stderr, "compare: %s: %ld evaluations, %zu front points, HV %.6g\n",
                 f.name.c_str(), f.tuned.evaluations, f.tuned.front.size(),
                 f.tuned.hypervolume);
  }
  WriteFileAtomic(out, CompareReportJson(summary).dump(2) + "\n");
  std::fputs((CompareTable(summary) + fmt::format("report {}\n", out)).c_str(), stdout);
  std::fflush(stdout);
  for (const FamilySummary& f : summary.families) {
    for (const std::string& w : f.warnings) {
      std::fprintf(stderr, "compare: %s: warning: %s\n", f.name.c_str(), w.c_str());
    }
  }
  return kExitOk;
}

}  // namespace

void AddCompareCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<CompareCommandOptions>();
  CLI::App* cmd = app->add_subcommand(
      "compare",
      "Reference families (compare.families; default gradient, mu2 = 0, vs damped): "
      "configured, then each tuned");
  AddSearchRunOptions(cmd, o.get(), "Report path (default results/<config>-compare[-N].json)",
                      "Evaluations per family (overrides tuner.budget)");
  AddSimdOption(cmd, &o->simd);
  cmd->add_flag("--resume", o->resume,
                "Replay the journals FILE.<family>.journal and continue an interrupted compare");
  cmd->add_flag("--force", o->force,
                "Start over even if the report or its journals hold an earlier run (replaced)");
  cmd->get_option("--resume")->excludes(cmd->get_option("--force"));
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
