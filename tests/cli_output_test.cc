// The output-path policy, the journal lock and stop signals, end to end (the real binary): a
// config's name cannot choose where its report goes; no output replaces a symlink, a FIFO, a
// device, a directory or an input of the run; two runs cannot share a journal; a re-run does
// not clobber an earlier run's journal without --force; SIGTERM and SIGHUP stop a tune like
// SIGINT does.
#include <gtest/gtest.h>

#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"

extern char** environ;

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::WriteText;

// 5 scenarios of 20 s: a tune of 10 evaluations.
const std::string kSmallSets =
    " --set sim.T=20 --set scenarios.generators.0.count=3 --set tuner.ceres.max_iterations=2";
const std::string kSmall = "builtin:paper_tune" + kSmallSets;

/// Runs `cd DIR && ringtune ARGS`, returning the exit status (-1 for a crash).
int RunIn(const std::string& dir, const std::string& args, std::string* err = nullptr) {
  const std::string errfile = dir + "/.stderr";
  const std::string cmd = "cd '" + dir + "' && " + std::string(RINGTUNE_BIN) + " " + args +
                          " >/dev/null 2>'" + errfile + "'";
  const int raw = std::system(cmd.c_str());
  if (err != nullptr) *err = ReadAll(errfile);
  return raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

std::vector<std::string> Files(const std::string& dir) {
  std::vector<std::string> names;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n != "." && n != "..") names.push_back(n);
    }
    closedir(d);
  }
  return names;
}

long CountLines(const std::string& path) {
  std::ifstream in(path);
  long n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

mode_t TypeOf(const std::string& path) {
  struct stat st;
  return ::lstat(path.c_str(), &st) == 0 ? (st.st_mode & S_IFMT) : 0;
}

/// Starts `ringtune ARGS` in the background; its stdout and stderr go to PREFIX.out/.err.
/// Starts `ringtune ARGS` (with `env`, e.g. "RINGTUNE_TEST_HOLD_AFTER=19", in its
/// environment), its output in PREFIX.out and PREFIX.err.
pid_t Spawn(const std::string& args, const std::string& prefix, const std::string& env = "") {
  const std::string cmd = "exec " + (env.empty() ? "" : "env " + env + " ") +
                          std::string(RINGTUNE_BIN) + " " + args + " >" + prefix + ".out 2>" +
                          prefix + ".err";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
    return -1;
  }
  return pid;
}

int Wait(pid_t pid) {
  int raw = 0;
  if (waitpid(pid, &raw, 0) != pid) return -2;
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

bool WaitForLines(const std::string& path, long lines, int seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
  while (CountLines(path) < lines) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

TEST(CliOutput, AConfigNameCannotChooseWhereTheReportGoes) {
  const std::string dir = ScratchDir("name");
  ASSERT_EQ(::mkdir((dir + "/work").c_str(), 0755), 0);
  ASSERT_EQ(::mkdir((dir + "/work/results").c_str(), 0755), 0);
  WriteText(dir + "/victim.txt", "precious\n");
  // "../../victim.txt" then a NUL: the unchecked name reached dir/victim.txt.
  WriteText(dir + "/work/cfg.json", R"({"name": "../../victim.txt\u0000"})");
  std::string err;
  ASSERT_EQ(RunIn(dir + "/work", "tune cfg.json --budget 10 --set sim.T=20", &err), 0) << err;
  EXPECT_EQ(ReadAll(dir + "/victim.txt"), "precious\n");
  const std::vector<std::string> reports = Files(dir + "/work/results");
  ASSERT_EQ(reports.size(), 2u) << "expected a report and its journal";
  for (const std::string& f : reports) {
    EXPECT_EQ(f.rfind("_.._victim.txt_-", 0), 0u) << f;
    EXPECT_EQ(f.find('/'), std::string::npos) << f;
  }
  EXPECT_EQ(Files(dir).size(), 2u);  // work/ and victim.txt: nothing else appeared
}

TEST(CliOutput, NoOutputReplacesWhatIsNotARegularFile) {
  const std::string dir = ScratchDir("kinds");
  WriteText(dir + "/target.txt", "target\n");
  ASSERT_EQ(::symlink((dir + "/target.txt").c_str(), (dir + "/link").c_str()), 0);
  ASSERT_EQ(::mkfifo((dir + "/fifo").c_str(), 0644), 0);
  ASSERT_EQ(::mkdir((dir + "/subdir").c_str(), 0755), 0);
  // A character device (the null device's numbers), made here rather than touching /dev.
  ASSERT_EQ(::mknod((dir + "/device").c_str(), S_IFCHR | 0644, makedev(1, 3)), 0)
      << "mknod needs root (CI runs as root)";
  const struct {
    const char* name;
    mode_t type;
    const char* what;
  } kCases[] = {{"link", S_IFLNK, "is a symlink"},
                {"fifo", S_IFIFO, "is a FIFO"},
                {"subdir", S_IFDIR, "is a directory"},
                {"device", S_IFCHR, "is a device"}};
  for (const auto& c : kCases) {
    const std::string path = dir + "/" + c.name;
    for (const std::string& cmd :
         {"evaluate " + kSmall + " --gains mu1=5 --json " + path,
          "simulate builtin:paper_case1_gradient --set sim.T=1 --csv " + path,
          "simulate builtin:paper_case1_gradient --set sim.T=1 --json " + path,
          "tune " + kSmall + " --budget 10 --out " + path,
          "sanity builtin:ci_sanity --out " + path, "scenarios " + kSmall + " --json " + path}) {
      SCOPED_TRACE(cmd);
      const auto r = RunRingtune(cmd);
      EXPECT_EQ(r.status, 2) << r.err;
      EXPECT_NE(r.err.find(c.what), std::string::npos) << r.err;
      EXPECT_NE(r.err.find("refusing"), std::string::npos) << r.err;
      EXPECT_EQ(TypeOf(path), c.type);
    }
  }
  EXPECT_EQ(ReadAll(dir + "/target.txt"), "target\n");
  EXPECT_EQ(TypeOf(dir + "/target.txt"), static_cast<mode_t>(S_IFREG));
}

TEST(CliOutput, AnOutputThatIsAnInputIsRefused) {
  const std::string dir = ScratchDir("input");
  const std::string config = R"({"name": "mine", "sim": {"T": 20},
    "scenarios": {"include_base": true}, "tuner": {"budget": 10}})";
  WriteText(dir + "/my.json", config);
  for (const std::string& cmd :
       {"tune " + dir + "/my.json --out " + dir + "/my.json",
        "tune " + dir + "/my.json --out " + dir + "/./my.json",  // another spelling
        "evaluate " + dir + "/my.json --gains mu1=5 --json " + dir + "/my.json",
        "simulate " + dir + "/my.json --csv " + dir + "/my.json",
        "sanity " + dir + "/my.json --out " + dir + "/my.json",
        "compare " + dir + "/my.json --budget 4 --out " + dir + "/my.json"}) {
    SCOPED_TRACE(cmd);
    const auto r = RunRingtune(cmd);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("is an input of this run"), std::string::npos) << r.err;
    EXPECT_EQ(ReadAll(dir + "/my.json"), config);
  }
  // The journal next to the report may not be the config either.
  WriteText(dir + "/r.json.journal", config);
  const auto r = RunRingtune("tune " + dir + "/r.json.journal --out " + dir + "/r.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(ReadAll(dir + "/r.json.journal"), config);
}

TEST(CliOutput, ASecondTuneOnTheSameOutIsRefusedAndTheFirstIsUnharmed) {
  const std::string dir = ScratchDir("lock");
  const std::string out = dir + "/r.json", journal = out + ".journal";
  const pid_t first = Spawn("tune " + kSmall + " --budget 400 --threads 1 --out " + out,
                            dir + "/first");
  ASSERT_GT(first, 0);
  ASSERT_TRUE(WaitForLines(journal, 3, 60)) << ReadAll(dir + "/first.err");
  const auto second = RunRingtune("tune " + kSmall + " --budget 400 --out " + out);
  EXPECT_EQ(second.status, 2) << second.err;
  EXPECT_NE(second.err.find("is in use by another ringtune run (pid " + std::to_string(first) +
                            ")"),
            std::string::npos)
      << second.err;
  const auto resume = RunRingtune("tune " + kSmall + " --budget 400 --out " + out + " --resume");
  EXPECT_EQ(resume.status, 2) << resume.err;
  EXPECT_NE(resume.err.find("is in use"), std::string::npos) << resume.err;
  ASSERT_EQ(Wait(first), 0) << ReadAll(dir + "/first.err");
  const auto report = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(report.at("partial"), false);
  // One header and one record per evaluation, every line valid JSON: nothing interleaved.
  std::ifstream in(journal);
  long lines = 0;
  for (std::string line; std::getline(in, line); ++lines) {
    EXPECT_NO_THROW(nlohmann::json::parse(line)) << "line " << lines + 1;
  }
  EXPECT_EQ(lines, report.at("evaluations").get<long>() + 1);
}

TEST(CliOutput, ARerunDoesNotClobberAnEarlierJournalWithoutForce) {
  const std::string dir = ScratchDir("clobber");
  const std::string out = dir + "/r.json", journal = out + ".journal";
  const std::string args = "tune " + kSmall + " --budget 10 --out " + out;
  ASSERT_EQ(RunRingtune(args).status, 0);
  const std::string before = ReadAll(journal);
  ASSERT_GT(CountLines(journal), 1);
  const auto again = RunRingtune(args);
  EXPECT_EQ(again.status, 2) << again.err;
  EXPECT_NE(again.err.find("already exists"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  EXPECT_EQ(ReadAll(journal), before);
  const auto forced = RunRingtune(args + " --force");
  EXPECT_EQ(forced.status, 0) << forced.err;
  EXPECT_EQ(ReadAll(journal), before);  // the same run again: the same journal
  EXPECT_EQ(RunRingtune(args + " --force --resume").status, 2);  // they exclude each other
}

TEST(CliOutput, DefaultNamesOfRunsStartedTogetherDiffer) {
  const std::string dir = ScratchDir("default");
  ASSERT_EQ(::mkdir((dir + "/results").c_str(), 0755), 0);
  const std::string cmd = "cd " + dir + " && " + std::string(RINGTUNE_BIN) + " tune " + kSmall +
                          " --budget 10 --threads 1 >/dev/null 2>&1";
  const std::string both = "(" + cmd + ") & (" + cmd + ") & wait";
  ASSERT_EQ(std::system(both.c_str()), 0);
  const std::vector<std::string> files = Files(dir + "/results");
  EXPECT_EQ(files.size(), 4u) << "two reports and two journals";
  for (const std::string& f : files) {
    if (f.size() > 5 && f.substr(f.size() - 5) == ".json") {
      const auto r = nlohmann::json::parse(ReadAll(dir + "/results/" + f));
      EXPECT_EQ(r.at("evaluations"), 10) << f;
    }
  }
}

class CliStopSignal : public ::testing::TestWithParam<int> {};

TEST_P(CliStopSignal, GivesAPartialReportAndKeepsTheJournal) {
  const int sig = GetParam();
  const std::string dir = ScratchDir("signal" + std::to_string(sig));
  const std::string out = dir + "/r.json", journal = out + ".journal";
  const std::string args = "tune " + kSmall + " --budget 60 --threads 1 --out " + out;
  // The run holds after 19 evaluations (RINGTUNE_TEST_HOLD_AFTER) until the signal arrives.
  const pid_t pid = Spawn(args, dir + "/run", "RINGTUNE_TEST_HOLD_AFTER=19");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitForLines(journal, 20, 60)) << ReadAll(dir + "/run.err");
  ASSERT_EQ(kill(pid, sig), 0);
  EXPECT_EQ(Wait(pid), 128 + sig) << ReadAll(dir + "/run.err");
  const auto partial = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(partial.at("partial"), true);
  EXPECT_EQ(partial.at("stop"), "interrupted");
  const long evals = partial.at("evaluations").get<long>();
  EXPECT_EQ(evals, 19);
  EXPECT_EQ(CountLines(journal), evals + 1);
  const auto resumed = RunRingtune(args + " --resume");
  EXPECT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_EQ(nlohmann::json::parse(ReadAll(out)).at("partial"), false);
}

INSTANTIATE_TEST_SUITE_P(TermAndHup, CliStopSignal, ::testing::Values(SIGTERM, SIGHUP));

TEST(CliStopSignalEarly, ASigintBeforeTheFirstEvaluationStillGivesAReport) {
  // The run holds once the batch is built and the baseline simulated, before evaluation 0
  // (RINGTUNE_TEST_HOLD_AFTER=0); the signal arrives there.
  const std::string dir = ScratchDir("early");
  const std::string out = dir + "/r.json", journal = out + ".journal";
  const pid_t pid = Spawn("tune " + kSmall + " --budget 50 --threads 2 --out " + out,
                          dir + "/run", "RINGTUNE_TEST_HOLD_AFTER=0");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(WaitForLines(journal, 1, 60)) << ReadAll(dir + "/run.err");
  ASSERT_EQ(kill(pid, SIGINT), 0);
  EXPECT_EQ(Wait(pid), 130) << ReadAll(dir + "/run.err");
  const auto partial = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(partial.at("partial"), true);
  EXPECT_EQ(partial.at("evaluations"), 0);
  EXPECT_EQ(CountLines(journal), 1);
}

}  // namespace
