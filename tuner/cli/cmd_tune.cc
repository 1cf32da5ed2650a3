// ringtune tune CONFIG [--out FILE] [--threads N] [--budget N] [--seed S] [--resume|--force]
//               [--set k=v]
#include <fmt/format.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <thread>

#include "ringtune/config/io.h"
#include "ringtune/config/json.h"
#include "ringtune/eval/batch.h"
#include "ringtune/eval/distributor.h"
#include "ringtune/report/report.h"
#include "ringtune/tune/tune.h"
#include "tuner/cli/cli.h"
#include "tuner/cli/commands.h"

namespace ringtune {

namespace {

struct TuneCommandOptions : SearchRunOptions {
  int digits = kCompact;
  bool resume = false;
  bool force = false;
};

/// The default report path results/<stem>-<UTC time>[-N].json (FreeReportPath).
std::string DefaultReportPath(const Config& config, const std::string& stamp) {
  return FreeReportPath("results/" + SafeStem(config.name) + "-" + stamp, ".journal");
}

std::string UtcStamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%dT%H%M%SZ", &tm);
  return buf;
}

int Run(const TuneCommandOptions& o) {
  ApplyRanksPerRun(o.ranks_per_run);
  const Config config = LoadSearchConfig(o);
  if (o.resume && o.out.empty()) {
    throw UsageError("--resume needs --out FILE (the journal FILE.journal is next to it)");
  }
  // Signals stop the run from here on: before the journal and before any simulation.
  StopSignals signals;
  const std::vector<std::string> inputs = InputsOf(o.config);
  Distributor* distributor = CliDistributor();
  std::string out;
  const int threads = ThreadsOf(o);

  // The journal header pins what a resume must match. It is locked until the run ends. Under
  // MPI rank 0 holds the file and the other ranks an in-memory copy of its records.
  std::unique_ptr<Journal> journal;
  OnWriter([&] {
    if (!o.out.empty()) CheckOutputPath(o.out, inputs, "--out");
    out = o.out.empty() ? DefaultReportPath(config, UtcStamp()) : o.out;
    CheckWritable(out, inputs, "--out");  // before any work
    CheckOutputPath(out + ".journal", inputs, kJournalOutput);
    journal = std::make_unique<Journal>(out + ".journal", JournalHeader(config), o.resume, o.force);
    if (!journal->warning().empty()) {
      std::fprintf(stderr, "tune: warning: %s\n", journal->warning().c_str());
    }
    // --force starts over: the report of the run it replaces would stand beside the new
    // journal, claiming a finished run, until this one writes its own. It goes now.
    if (o.force && ::unlink(out.c_str()) != 0 && errno != ENOENT) {
      throw IoError("cannot remove the earlier report '" + out + "' (--force starts over): " +
                    std::strerror(errno));
    }
  });
  if (distributor != nullptr) {
    out = FromWriter(out);
    std::string records;
    if (IsWriter()) {
      for (const Evaluation& e : journal->replay()) records += JournalRecordJson(e).dump() + "\n";
    }
    records = FromWriter(records);
    if (!IsWriter()) {
      journal = std::make_unique<Journal>(
          out + ".journal", ParseJournalRecords(records, JournalHeader(config), out + ".journal"));
    }
  }

  Progress progress(config.tuner.progress_every);
  TuneOptions options;
  options.simd = o.simd;
  options.threads = threads;
  options.journal = journal.get();
  options.stop = StopToken(&StopFlag());
  options.distributor = distributor;
  const long hold_after = TestHoldAfter();
  if (IsWriter()) {
    options.on_evaluation = [&](const TuningProblem& p, const ScoredEvaluation& r) {
      (void)r;
      progress.Update(p);
      if (hold_after > 0 && p.evaluations() == hold_after) HoldForASignal();
    };
  }
  options.on_start = [&](const TuningProblem& p, size_t scenarios) {
    std::string objectives;
    for (const std::string& n : config.tuner.objectives) {
      objectives += (objectives.empty() ? "" : "/") + n;
    }
    const std::string resuming =
        o.resume ? fmt::format(", resuming {} journaled evaluations", journal->replay().size())
                 : "";
    const std::string ranks =
        distributor != nullptr ? fmt::format(" on each of {} ranks", distributor->size()) : "";
    std::fprintf(stderr,
                 "tune: %s, %zu scenarios, %d free gains, budget %ld, %d threads%s%s\n"
                 "tune: best/baseline = each objective's best front value over the baseline's "
                 "(%s)\n",
                 Printable(config.name).c_str(), scenarios, p.space().dim(), p.budget(), threads,
                 ranks.c_str(), resuming.c_str(), objectives.c_str());
    if (hold_after == 0 && IsWriter()) HoldForASignal();
  };

  const TuneSummary summary = Tune(config, options);
  progress.Finish();
  const int status = summary.partial ? StopSignals::ExitStatus() : kExitOk;
  if (!IsWriter()) return status;

  WriteFileAtomic(out, TuneReportJson(summary).dump(2) + "\n");
  std::fputs(FrontTable(summary, o.digits).c_str(), stdout);
  std::fputs(fmt::format("{} evaluations in {:.1f} s; hypervolume {:.6g}; report {}{}\n",
                         summary.evaluations, summary.wall_time_s, summary.hypervolume, out,
                         summary.partial ? " (PARTIAL: interrupted; --resume continues it)" : "")
                 .c_str(),
             stdout);
  std::fflush(stdout);
  for (const std::string& w : summary.warnings) std::fprintf(stderr, "tune: warning: %s\n", w.c_str());
  return status;
}

}  // namespace

void AddSearchRunOptions(CLI::App* cmd, SearchRunOptions* o, const std::string& out_help,
                         const std::string& budget_help) {
  cmd->add_option("CONFIG", o->config, "Config file, or builtin:NAME (default builtin:paper_tune)");
  AddSetOption(cmd, &o->sets);
  cmd->add_option("--out", o->out, out_help);
  cmd->add_option("--threads", o->threads, "Threads (default: the number of cores; OMP_NUM_THREADS is not used)")
      ->check(CLI::Range(1, kMaxThreads));
  cmd->add_option("--budget", o->budget, budget_help)->check(CLI::Range(1L, 1000000000L));
  cmd->add_option("--seed", o->seed, "Seed (overrides tuner.seed)")
      ->check(CLI::Range(0L, 9007199254740992L));
  AddRanksPerRunOption(cmd, &o->ranks_per_run);
}

Config LoadSearchConfig(const SearchRunOptions& o) {
  Config config = LoadConfig(o.config, o.sets);
  if (o.budget > 0 || o.seed >= 0) {
    if (o.budget > 0) config.tuner.budget = o.budget;
    if (o.seed >= 0) config.tuner.seed = o.seed;
    Resolve(&config);
  }
  return config;
}

int ThreadsOf(const SearchRunOptions& o) { return o.threads > 0 ? o.threads : DefaultThreads(); }

void AddTuneCommand(CLI::App* app, int* status) {
  auto o = std::make_shared<TuneCommandOptions>();
  CLI::App* cmd = app->add_subcommand("tune", "Search the gains and write a Pareto report");
  AddSearchRunOptions(cmd, o.get(), "Report path (default results/<config>-<UTC time>.json)",
                      "Total evaluations (overrides tuner.budget)");
  AddDigitsOption(cmd, &o->digits);
  AddSimdOption(cmd, &o->simd);
  cmd->add_flag("--resume", o->resume, "Replay FILE.journal and continue an interrupted run");
  cmd->add_flag("--force", o->force,
                "Start over even if FILE.journal holds an earlier run (it is replaced)");
  cmd->get_option("--resume")->excludes(cmd->get_option("--force"));
  cmd->callback([o, status]() { *status = Run(*o); });
}

}  // namespace ringtune
