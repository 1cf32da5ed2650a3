// The `ringtune` command line. main() is RunCli(argc, argv).
//
// Exit status: 0 success; 1 a run-time failure (an output that cannot be written, a failed
// sanity check); 2 a usage, config or output-path error (message on stderr, nothing written);
// 130, 143 or 129 a tune stopped by SIGINT, SIGTERM or SIGHUP (a partial report was written,
// the journal kept).
#pragma once

#include <functional>

namespace ringtune {

class Distributor;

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

}  // namespace ringtune
