// Faults during `ringtune tune`: SIGINT, a full disk. The run must end with a clear status,
// a valid (partial) report where one can be written, an intact journal, and a resume that
// gives the uninterrupted run's report.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli_util.h"

extern char** environ;

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;

const std::string kArgs =
    "tune builtin:paper_tune --threads 2 --budget 400 --set scenarios.generators.0.count=6";

long CountLines(const std::string& path) {
  std::ifstream in(path);
  long n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

nlohmann::json Comparable(nlohmann::json r) {
  r.erase("wall_time_s");
  r.erase("threads");
  return r;
}

/// Every complete line of a journal is valid JSON; returns their count.
long ValidJournalLines(const std::string& path) {
  const std::string text = ReadAll(path);
  long n = 0;
  size_t start = 0;
  while (true) {
    const size_t nl = text.find('\n', start);
    if (nl == std::string::npos) break;
    EXPECT_NO_THROW(nlohmann::json::parse(text.substr(start, nl - start))) << "line " << n;
    ++n;
    start = nl + 1;
  }
  return n;
}

nlohmann::json Uninterrupted() {
  static const nlohmann::json report = [] {
    const std::string dir = ScratchDir("ref");
    const auto r = RunRingtune(kArgs + " --out " + dir + "/ref.json");
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(ReadAll(dir + "/ref.json"));
  }();
  return report;
}

TEST(CliFaults, SigintWritesAPartialReportKeepsTheJournalAndResumes) {
  const std::string dir = ScratchDir("sigint");
  const std::string out = dir + "/r.json", journal = out + ".journal";
  const std::string cmd = std::string(RINGTUNE_BIN) + " " + kArgs + " --out " + out + " >" +
                          dir + "/stdout 2>" + dir + "/stderr";
  pid_t pid = 0;
  const char* argv[] = {"/bin/sh", "-c", nullptr, nullptr};
  // The run holds after 39 evaluations (RINGTUNE_TEST_HOLD_AFTER) until the signal arrives.
  const std::string exec_cmd = "exec env RINGTUNE_TEST_HOLD_AFTER=39 " + cmd;
  argv[2] = exec_cmd.c_str();
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  // Interrupt once some evaluations are journaled (the header is line 1).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (CountLines(journal) < 40 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GE(CountLines(journal), 40) << "the run did not start";
  ASSERT_EQ(kill(pid, SIGINT), 0);
  int raw = 0;
  ASSERT_EQ(waitpid(pid, &raw, 0), pid);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 130) << ReadAll(dir + "/stderr");

  const auto partial = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(partial.at("schema"), "ringtune.pareto/1");
  EXPECT_EQ(partial.at("partial"), true);
  EXPECT_EQ(partial.at("stop"), "interrupted");
  EXPECT_FALSE(partial.at("pareto").empty());
  const long evals = partial.at("evaluations").get<long>();
  EXPECT_EQ(evals, 39);
  EXPECT_EQ(ValidJournalLines(journal), evals + 1);  // header + one line per evaluation
  EXPECT_NE(ReadAll(dir + "/stdout").find("PARTIAL"), std::string::npos);

  const auto resumed = RunRingtune(kArgs + " --out " + out + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming " + std::to_string(evals) + " journaled evaluations"),
            std::string::npos)
      << resumed.err;
  EXPECT_EQ(Comparable(nlohmann::json::parse(ReadAll(out))), Comparable(Uninterrupted()));
}

TEST(CliFaults, AFullDiskStopsAtTheFirstFailedWriteAndTheJournalStaysIntact) {
  const std::string dir = ScratchDir("full");
  const std::string out = dir + "/r.json", journal = out + ".journal";
  // A file-size limit of 64 KiB stands in for a full disk: write() fails with EFBIG once the
  // journal reaches it (SIGXFSZ ignored, so the process sees the error).
  const std::string cmd = "/bin/sh -c \"trap '' XFSZ; ulimit -f 128; exec " +
                          std::string(RINGTUNE_BIN) + " " + kArgs + " --out " + out + "\" >" +
                          dir + "/stdout 2>" + dir + "/stderr";
  const int raw = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_EQ(WEXITSTATUS(raw), 1);
  EXPECT_NE(ReadAll(dir + "/stderr").find("ringtune: cannot append to journal '" + journal +
                                          "': File too large"),
            std::string::npos)
      << ReadAll(dir + "/stderr");
  // No report was written, and the journal holds complete records only (a torn tail at most).
  EXPECT_FALSE(std::ifstream(out).good());
  const long complete = ValidJournalLines(journal);
  EXPECT_GT(complete, 10);
  EXPECT_LT(complete, 401);

  // With space again, a resume finishes the run exactly as if nothing had happened.
  const auto resumed = RunRingtune(kArgs + " --out " + out + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(Comparable(nlohmann::json::parse(ReadAll(out))), Comparable(Uninterrupted()));
}

}  // namespace
