// The `ringtune` command line. main() is RunCli(argc, argv).
//
// Exit status: 0 success; 1 a run-time failure (an output that cannot be written, a failed
// sanity check); 2 a usage, config or output-path error (message on stderr, nothing written);
// 130, 143 or 129 a tune stopped by SIGINT, SIGTERM or SIGHUP (a partial report was written,
// the journal kept) or a compare stopped by one (no report, the journals kept).
#pragma once

#include <csignal>
#include <atomic>
#include <chrono>
#include <functional>
#include <string>

namespace ringtune {

class Distributor;
class TuningProblem;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInterrupted = 130;  ///< tune stopped by SIGINT (128 + the signal in general)

/// What ringtune-mpi (tuner/mpi/main.cc) hands the command line: the world's ranks. Then
/// evaluate, tune, compare and sanity run in lockstep on every rank, rank 0 alone reads stdin
/// and writes files, and --ranks-per-run is accepted.
struct CliRuntime {
  Distributor* distributor = nullptr;            ///< null: ringtune, one process
  std::function<void(int)> set_ranks_per_run;    ///< --ranks-per-run K (0: automatic)
  const char* program = "ringtune";              ///< the name in messages
};

int RunCli(int argc, char** argv, const CliRuntime& runtime = {});

/// The flag the stop-signal handler sets (StopSignals); a StopToken over it ends a search.
std::atomic<bool>& StopFlag();

/// Installs a handler for SIGINT, SIGTERM and SIGHUP that sets StopFlag() (and records the
/// signal), and restores the previous handlers when destroyed. tune and compare hold one for
/// their run: a signal ends the search at the next evaluation, the journal kept.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// The signal that set the flag (0: none).
  static int Signal();
  /// "SIGINT", "SIGTERM", "SIGHUP" or "a signal".
  static const char* SignalName();
  /// 128 + the signal that stopped the run (130 SIGINT, 143 SIGTERM, 129 SIGHUP).
  static int ExitStatus();

 private:
  struct sigaction previous_[3];
};

/// The test hook RINGTUNE_TEST_HOLD_AFTER=N: once N evaluations are journaled (N = 0: once the
/// batch is built and the baseline simulated, before evaluation 0; compare counts the
/// evaluations of every family so far), the run holds, for at most 120 s, until a stop signal
/// arrives. A test can then interrupt or kill it at a known point whatever the machine's
/// speed. Unset or not a number >= 0: -1, off.
long TestHoldAfter();
/// Waits (at most 120 s) until StopFlag() is set.
void HoldForASignal();

/// The first free report path `base`.json, `base`-2.json, ...: one whose report and journal
/// (the path + `journal_suffix`) are both absent, the journal reserved with O_EXCL so that two
/// runs started together get different names. Creates results/ (EnsureResultsDirectory).
std::string FreeReportPath(const std::string& base, const std::string& journal_suffix);

/// Progress of a search on stderr: one redrawn line on a TTY, a plain line every `every`
/// seconds otherwise (tuner.progress_every): evaluations, the best value of each objective
/// over the baseline's, the front, its hypervolume, the rate and the ETA. A run of several
/// searches (compare) names each with Stage(): the ETA then covers the searches still to come.
class Progress {
 public:
  /// `prefix` starts every line ("tune: ").
  explicit Progress(double every, std::string prefix = "tune: ");
  /// The next search starts: its lines start with `prefix`, and `later` evaluations of the
  /// searches after it count in the ETA.
  void Stage(const std::string& prefix, long later);
  /// After an evaluation of `p`: a line when one is due (always once the budget is spent).
  void Update(const TuningProblem& p);
  /// Ends the redrawn line (on a TTY, when one was drawn).
  void Finish();

 private:
  bool tty_;
  double every_;
  std::string prefix_;
  long later_ = 0;
  long fresh_before_ = 0;  ///< fresh evaluations of the finished stages
  long fresh_ = 0;         ///< fresh evaluations of this stage so far
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace ringtune
