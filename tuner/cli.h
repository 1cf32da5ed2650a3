// The `ringtune` command line. main() is RunCli(argc, argv).
//
// Exit status: 0 success; 1 a run-time failure (an output that cannot be written, a failed
// sanity check); 2 a usage or config error (message on stderr, nothing written).
#pragma once

namespace ringtune {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

int RunCli(int argc, char** argv);

}  // namespace ringtune
