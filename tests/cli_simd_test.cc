// --simd auto|scalar|avx2|avx512: the same report bytes at every width the CPU has (tune,
// evaluate, compare, sanity and simulate accept it), and clear usage errors for a bad or
// unsupported width. A width the CPU lacks is skipped with a message.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;

const std::string kSmall =
    "builtin:paper_tune --set sim.T=20 --set scenarios.generators.0.count=12 "
    "--set tuner.ceres.max_iterations=2";

/// Whether this CPU supports a width: only a lacking one is refused at parse time (the run
/// itself then stops for the missing --gains).
bool Supported(const std::string& width) {
  const auto r = RunRingtune("evaluate " + kSmall + " --simd " + width);
  return r.err.find("this CPU has no") == std::string::npos;
}

nlohmann::json WithoutTimes(nlohmann::json r) {
  r.erase("wall_time_s");
  r.erase("threads");
  return r;
}

TEST(CliSimd, EvaluateAndTuneReportsAreTheSameBytesAtEveryWidth) {
  const std::string dir = ScratchDir("simd");
  std::string eval_ref, tune_ref;
  int widths = 0;
  for (const std::string w : {"scalar", "avx2", "avx512", "auto"}) {
    if (!Supported(w)) {
      std::printf("  skipping --simd %s: not supported by this CPU\n", w.c_str());
      continue;
    }
    ++widths;
    const auto e = RunRingtune("evaluate " + kSmall + " --gains mu1=4,mu2=0.5,k=1.2,k2=1,k3=2 " +
                               "--threads 2 --simd " + w + " --json " + dir + "/e-" + w + ".json");
    ASSERT_EQ(e.status, 0) << e.err;
    const std::string eval = ReadAll(dir + "/e-" + w + ".json");
    const auto t = RunRingtune("tune " + kSmall + " --budget 24 --threads 2 --simd " + w +
                               " --out " + dir + "/t-" + w + ".json");
    ASSERT_EQ(t.status, 0) << t.err;
    const std::string tune =
        WithoutTimes(nlohmann::json::parse(ReadAll(dir + "/t-" + w + ".json"))).dump();
    if (eval_ref.empty()) {
      eval_ref = eval, tune_ref = tune;
      continue;
    }
    EXPECT_EQ(eval, eval_ref) << w;
    EXPECT_EQ(tune, tune_ref) << w;
    EXPECT_EQ(e.out.find(w), std::string::npos) << "the width is not part of the output";
  }
  EXPECT_GE(widths, 2);  // scalar and auto at least
}

TEST(CliSimd, EveryCommandThatSimulatesAcceptsTheFlag) {
  const std::string dir = ScratchDir("simd-cmds");
  for (const std::string& cmd :
       {"simulate " + kSmall + " --simd scalar --json " + dir + "/s.json",
        "compare " + kSmall + " --budget 6 --threads 1 --simd scalar --out " + dir + "/c.json"}) {
    const auto r = RunRingtune(cmd);
    EXPECT_EQ(r.status, 0) << cmd << "\n" << r.err;
  }
  for (const char* cmd : {"evaluate", "tune", "compare", "sanity", "simulate"}) {
    const auto r = RunRingtune(std::string(cmd) + " --help");
    EXPECT_NE(r.out.find("--simd"), std::string::npos) << cmd;
  }
}

TEST(CliSimd, BadAndUnsupportedWidthsAreUsageErrorsNamingTheFlag) {
  for (const std::string cmd : {"evaluate", "tune", "compare", "sanity", "simulate"}) {
    const auto r = RunRingtune(cmd + " " + kSmall + " --simd avx3");
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_NE(r.err.find("--simd: 'avx3' is not a SIMD width (auto, scalar, avx2, avx512)"),
              std::string::npos)
        << cmd << ": " << r.err;
  }
  bool lacked = false;
  for (const std::string w : {"avx2", "avx512"}) {
    if (Supported(w)) continue;
    lacked = true;
    const auto r = RunRingtune("evaluate " + kSmall + " --gains mu1=10 --simd " + w);
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--simd: this CPU has no " + w + " (it supports: scalar"),
              std::string::npos)
        << r.err;
  }
  if (!lacked) std::printf("  this CPU has every width: the unsupported-width message is not exercised\n");
}

}  // namespace
