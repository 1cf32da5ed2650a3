// Runs the real ringtune binary for command-line tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "scratch.h"

namespace ringtune_test {

struct CommandResult {
  int status = -1;  ///< exit status, or -1 if it did not exit normally (a crash)
  std::string out;
  std::string err;
};

inline std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Shell text that waits (at most 60 s) until `journal` holds `lines` lines: a signal sent
/// after it lands mid-run however fast the machine is.
inline std::string WaitForJournal(const std::string& journal, int lines) {
  return "i=0; while [ \"$(cat " + journal + " 2>/dev/null | wc -l)\" -lt " +
         std::to_string(lines) + " ] && [ $i -lt 3000 ]; do sleep 0.02; i=$((i+1)); done; ";
}

/// Runs `ringtune ARGS` (ARGS is shell text), capturing stdout and stderr.
inline CommandResult RunRingtune(const std::string& args, const std::string& stdin_text = "") {
  static int counter = 0;
  const std::string dir = ScratchDir("cmd" + std::to_string(counter++));
  const std::string out = dir + "/out", err = dir + "/err", in = dir + "/in";
  {
    std::ofstream f(in, std::ios::binary);
    f << stdin_text;
  }
  const std::string cmd = std::string(RINGTUNE_BIN) + " " + args + " <" + in + " >" + out +
                          " 2>" + err;
  const int raw = std::system(cmd.c_str());
  CommandResult r;
  r.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  r.out = ReadAll(out);
  r.err = ReadAll(err);
  return r;
}

/// The report of `ringtune tune ARGS --out DIR/r.json` (DIR = ScratchDir(name)), tuned once
/// per test binary and name and shared by the tests that read it; a failed tune fails the test
/// that asked first.
inline const std::string& TuneReportOnce(const std::string& name, const std::string& args) {
  static std::map<std::string, std::string> paths;
  const auto known = paths.find(name);
  if (known != paths.end()) return known->second;
  const std::string out = ScratchDir(name) + "/r.json";
  const CommandResult r = RunRingtune("tune " + args + " --out " + out);
  EXPECT_EQ(r.status, 0) << r.err;
  return paths.emplace(name, out).first->second;
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

}  // namespace ringtune_test

namespace ringtune_test {

/// Validates JSON files against schemas/ with Debian's python3-jsonschema
/// (tests/validate_json.py ARGS: files, optionally --schema NAME and --lines). The exit
/// status: 0 valid, 1 invalid, 2 the validator could not run (a failure, not a skip).
inline int ValidateJsonIn(const std::string& schema_dir, const std::string& args) {
  const std::string cmd = std::string("/usr/bin/python3 ") + RINGTUNE_SOURCE_DIR +
                          "/tests/validate_json.py " + schema_dir + " " + args + " >/dev/null";
  const int raw = std::system(cmd.c_str());
  return (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
}

inline int ValidateJson(const std::string& args) {
  return ValidateJsonIn(std::string(RINGTUNE_SOURCE_DIR) + "/schemas", args);
}

}  // namespace ringtune_test

namespace ringtune_test {

/// Whether the ringtune binary can run `--simd width` on this CPU (probed once per width: only
/// a width the CPU lacks is refused at parse time, with "this CPU has no"; the probe's run
/// itself then stops for the missing --gains).
inline bool BinarySupportsSimd(const std::string& width) {
  static std::map<std::string, bool> cache;
  const auto it = cache.find(width);
  if (it != cache.end()) return it->second;
  const CommandResult r = RunRingtune("evaluate builtin:paper_case2_damped --simd " + width);
  const bool ok = r.err.find("this CPU has no") == std::string::npos;
  cache[width] = ok;
  return ok;
}

/// A test parameterised over --simd widths: SetUp() skips, with a message, a width the CPU
/// lacks. GetParam() is the width's name. Instantiate with
///   INSTANTIATE_TEST_SUITE_P(Widths, Fixture, ::testing::Values("scalar", "avx2", "avx512"),
///                            ringtune_test::SimdWidthParamName);
class SimdWidthTest : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (!BinarySupportsSimd(GetParam()))
      GTEST_SKIP() << "this CPU has no " << GetParam() << ": --simd " << GetParam()
                   << " is not tested here";
  }
  std::string Width() const { return GetParam(); }
  /// " --simd WIDTH", to append to a command line.
  std::string SimdFlag() const { return std::string(" --simd ") + GetParam(); }
};

inline std::string SimdWidthParamName(const ::testing::TestParamInfo<const char*>& info) {
  return info.param;
}

}  // namespace ringtune_test
