// The `ringtune` command line. main() is RunCli(argc, argv).
//
// Exit status: 0 success; 1 a run-time failure (an output that cannot be written, a failed
// sanity check); 2 a usage, config or output-path error (message on stderr, nothing written);
// 130, 143 or 129 a tune stopped by SIGINT, SIGTERM or SIGHUP (a partial report was written,
// the journal kept).
#pragma once

namespace ringtune {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitInterrupted = 130;  ///< tune stopped by SIGINT (128 + the signal in general)

int RunCli(int argc, char** argv);

}  // namespace ringtune
