// The `ringtune` command line. main() is RunCli(argc, argv).
//
// Exit status: 0 success; 1 a run-time failure (an output that cannot be written, a failed
// sanity check); 2 a usage or config error (message on stderr, nothing written); 130 a tune
// interrupted by SIGINT (a partial report was written, the journal kept).
#pragma once

namespace ringtune {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInterrupted = 130;  ///< tune stopped by SIGINT; a partial report was written

int RunCli(int argc, char** argv);

}  // namespace ringtune
