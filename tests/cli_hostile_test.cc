// Inputs a hostile user can type, end to end (the real binary). Each test pins one way such an
// input could go wrong (a crash, a wrong status, a value out of nowhere, or an unbounded
// resource); the command that reproduces it is in the test.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"

extern char** environ;

namespace {

using ringtune_test::CommandResult;
using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::WriteText;

const std::string kSmall =
    "builtin:paper_tune --set sim.T=20 --set scenarios.generators.0.count=3 "
    "--set tuner.ceres.max_iterations=2";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string JoinLines(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

/// Runs `ringtune ARGS` with stdout to /dev/full.
int RunToFull(const std::string& args, std::string* err, const std::string& stdin_text = "") {
  const std::string dir = ScratchDir("full");
  WriteText(dir + "/in", stdin_text);
  const std::string cmd = std::string(RINGTUNE_BIN) + " " + args + " <" + dir + "/in >/dev/full 2>" +
                          dir + "/err";
  const int raw = std::system(cmd.c_str());
  *err = ReadAll(dir + "/err");
  return raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

// --- 6. journal records of the wrong shape ---------------------------------------------------

class HostileJournal : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ScratchDir("hjournal");
    out_ = dir_ + "/r.json";
    args_ = "tune " + kSmall + " --budget 10 --out " + out_;
    const auto r = RunRingtune(args_);
    ASSERT_EQ(r.status, 0) << r.err;
    lines_ = Lines(ReadAll(out_ + ".journal"));
    ASSERT_GE(lines_.size(), 3u);
  }
  /// Replaces record 1 (line 2) and resumes.
  CommandResult ResumeWith(const std::function<void(nlohmann::json*)>& edit) {
    std::vector<std::string> lines = lines_;
    nlohmann::json rec = nlohmann::json::parse(lines[1]);
    edit(&rec);
    lines[1] = rec.dump();
    WriteText(out_ + ".journal", JoinLines(lines));
    return RunRingtune(args_ + " --resume");
  }
  std::string dir_, out_, args_;
  std::vector<std::string> lines_;
};

TEST_F(HostileJournal, AnEmptyAggregateIsAnErrorNamingTheLine) {
  const auto r = ResumeWith([](nlohmann::json* j) { (*j)["aggregate"] = nlohmann::json::array(); });
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("line 2: aggregate: [] must be an array of"), std::string::npos) << r.err;
}

TEST_F(HostileJournal, AShortAggregateIsAnErrorNotATinyNumber) {
  const auto r = ResumeWith([](nlohmann::json* j) { (*j)["aggregate"] = {1.0}; });
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("line 2: aggregate: [1.0] must be an array of"), std::string::npos)
      << r.err;
}

TEST_F(HostileJournal, ARecordWithoutGainsIsAnErrorNotAnInternalError) {
  const auto r = ResumeWith([](nlohmann::json* j) { j->erase("gains"); });
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("line 2: gains: missing"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

TEST_F(HostileJournal, WrongTypesAndUnknownKeysAreErrors) {
  auto r = ResumeWith([](nlohmann::json* j) { (*j)["settled"] = "many"; });
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("line 2: settled: \"many\" must be a count"), std::string::npos) << r.err;
  r = ResumeWith([](nlohmann::json* j) { (*j)["id"] = 5; });
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("line 2: id: 5 must be 0"), std::string::npos) << r.err;
  r = ResumeWith([](nlohmann::json* j) { (*j)["extra"] = 1; });
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("line 2: extra: unknown key"), std::string::npos) << r.err;
}

TEST_F(HostileJournal, ADeepOrDuplicatedRecordIsAnErrorNotACrash) {
  std::vector<std::string> lines = lines_;
  lines[1] = std::string(100000, '[') + std::string(100000, ']');
  WriteText(out_ + ".journal", JoinLines(lines));
  auto r = RunRingtune(args_ + " --resume");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("nested deeper than 64 levels"), std::string::npos) << r.err;
  lines[1] = R"({"id": 0, "id": 0})";
  WriteText(out_ + ".journal", JoinLines(lines));
  r = RunRingtune(args_ + " --resume");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("line 2: duplicate key \"id\""), std::string::npos) << r.err;
}

// --- 7, 17, 18. evaluate --stdin --------------------------------------------------------------

TEST(Hostile, StdinLinesAreReadByTheConfigRules) {
  const std::string input = std::string(100000, '[') + "\n" +  // 7: was SIGSEGV
                            "{\"mu1\": 1e400}\n" +                // 17: was "not valid JSON"
                            "{\"mu1\": 2, \"mu1\": 3}\n" +        // 18: was accepted
                            "{\"mu1\": 4}\n";
  const auto r = RunRingtune("evaluate builtin:ci_sanity --stdin --threads 1", input);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> out = Lines(r.out);
  ASSERT_EQ(out.size(), 4u) << r.out;  // every line answered, none lost
  const auto e1 = nlohmann::json::parse(out[0]), e2 = nlohmann::json::parse(out[1]),
             e3 = nlohmann::json::parse(out[2]), ok = nlohmann::json::parse(out[3]);
  EXPECT_NE(e1.at("error").get<std::string>().find("stdin line 1: "), std::string::npos);
  EXPECT_NE(e1.at("error").get<std::string>().find("nested deeper than 64 levels"),
            std::string::npos);
  EXPECT_LT(e1.at("error").get<std::string>().size(), 200u);
  EXPECT_EQ(e2.at("error"), "stdin line 2: mu1: 1e400 must be a finite number (too large for a double)");
  EXPECT_EQ(e3.at("error"),
            "stdin line 3: duplicate key \"mu1\" in the top-level object (a key may appear only "
            "once in an object)");
  EXPECT_EQ(ok.at("gains").at("mu1"), 4);
  EXPECT_FALSE(ok.contains("error"));
}

// --- 8. OMP_NUM_THREADS ---------------------------------------------------------------------

TEST(Hostile, OmpNumThreadsDoesNotChooseTheThreadCount) {
  // The cores ringtune may use: its affinity mask, as omp_get_num_procs() counts them.
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(sched_getaffinity(0, sizeof set, &set), 0);
  const long cores = CPU_COUNT(&set);
  const auto r = RunRingtune("--version >/dev/null; OMP_NUM_THREADS=100000 " +
                             std::string(RINGTUNE_BIN) + " evaluate builtin:ci_sanity --gains mu1=5");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(" + std::to_string(cores) + " threads)"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("100000 threads"), std::string::npos) << r.out;
}

// --- 9. the scenario total ------------------------------------------------------------------

TEST(Hostile, TheScenarioTotalIsCappedBeforeAnythingIsBuilt) {
  const std::string dir = ScratchDir("cap");
  nlohmann::json gens = nlohmann::json::array();
  for (int i = 0; i < 50; ++i) gens.push_back({{"count", 100000}});
  WriteText(dir + "/c.json", nlohmann::json{{"scenarios", {{"generators", gens}}}}.dump());
  const auto r = RunRingtune("scenarios " + dir + "/c.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err, "ringtune: config error: scenarios: 5000001 scenarios in total, more than the "
                   "limit of 100000\n");
}

// --- 10. simulate --csv streams -------------------------------------------------------------

TEST(Hostile, SimulateCsvDoesNotHoldTheSeriesInMemory) {
  const std::string dir = ScratchDir("csvrss");
  // 1e5 steps: a 40 MB CSV, which the buffering build held twice in memory.
  const std::string cmd = "exec " + std::string(RINGTUNE_BIN) +
                          " simulate builtin:paper_case2_damped --set sim.T=1000 --csv " + dir +
                          "/s.csv >/dev/null";
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  int status = 0;
  struct rusage usage {};
  ASSERT_EQ(wait4(pid, &status, 0, &usage), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  struct stat st {};
  ASSERT_EQ(stat((dir + "/s.csv").c_str(), &st), 0);
  EXPECT_GT(st.st_size, 30 << 20);
  std::printf("[measured] simulate --csv of %lld bytes: max RSS %ld KiB\n",
              static_cast<long long>(st.st_size), usage.ru_maxrss);
  EXPECT_LT(usage.ru_maxrss, 30L << 10) << "KiB";  // far below the file's size
  EXPECT_EQ(Lines(ReadAll(dir + "/s.csv")).size(), 100002u);  // header + 1e5 + 1 samples
}

// --- 11. stdout failures --------------------------------------------------------------------

TEST(Hostile, AFailedWriteToStdoutIsAFailure) {
  std::string err;
  for (const std::string& cmd : {std::string("simulate --set sim.T=1"), "scenarios " + kSmall,
                                 "tune " + kSmall + " --budget 6 --out " + ScratchDir("full") +
                                     "/r.json"}) {
    SCOPED_TRACE(cmd);
    EXPECT_EQ(RunToFull(cmd, &err), 1) << err;
    EXPECT_NE(err.find("cannot write to stdout"), std::string::npos) << err;
  }
  EXPECT_EQ(RunToFull("evaluate builtin:ci_sanity --stdin", &err, "{}\n{}\n"), 1) << err;
  EXPECT_NE(err.find("cannot write to stdout"), std::string::npos) << err;
}

// --- 13. an existing directory as --out -----------------------------------------------------

TEST(Hostile, ADirectoryAsOutIsRefusedBeforeTheSearch) {
  const std::string dir = ScratchDir("outdir");
  for (const std::string& out : {dir, dir + "/"}) {
    const auto r = RunRingtune("tune " + kSmall + " --budget 400 --out " + out);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
    EXPECT_EQ(Lines(r.err).size(), 1u) << "the search started: " << r.err;
  }
  struct stat st {};
  EXPECT_NE(stat((dir + "/.journal").c_str(), &st), 0) << "a journal appeared in the directory";
}

// --- 14. plot -------------------------------------------------------------------------------

TEST(Hostile, PlotRefusesWhatCannotBePlottedAndChecksItsOutput) {
  const std::string dir = ScratchDir("hplot");
  auto sim = RunRingtune("simulate --set sim.T=2 --every 10 --csv " + dir + "/s.csv");
  ASSERT_EQ(sim.status, 0) << sim.err;

  auto r = RunRingtune("plot " + dir + "/s.csv --out " + dir + "/o1");  // a control run
  const bool have_matplotlib = r.status == 0;

  // A "python" that exits 0 and draws nothing.
  const std::string true_cmd = "RINGTUNE_PYTHON=/bin/true " + std::string(RINGTUNE_BIN) +
                               " plot " + dir + "/s.csv --out " + dir + "/o3";
  r = RunRingtune("--version >/dev/null; " + true_cmd);
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("exited 0 but wrote no PNG"), std::string::npos) << r.err;

  // A directory as the interpreter.
  r = RunRingtune("--version >/dev/null; RINGTUNE_PYTHON=" + dir + " " +
                  std::string(RINGTUNE_BIN) + " plot " + dir + "/s.csv --out " + dir + "/o4");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("is a directory, not a python3 interpreter"), std::string::npos) << r.err;

  // A front of numbers.
  WriteText(dir + "/p.json", R"({"schema": "ringtune.pareto/1", "objectives": ["overshoot"],
                                 "pareto": [1, 2, 3]})");
  r = RunRingtune("plot " + dir + "/p.json --out " + dir + "/o5");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("pareto[0] is not a front point"), std::string::npos) << r.err;

  // Malformed CSV rows.
  const std::vector<std::string> csv = Lines(ReadAll(dir + "/s.csv"));
  WriteText(dir + "/bad.csv", csv[0] + "\n" + csv[1] + "\n1,2,3\n");
  r = RunRingtune("plot " + dir + "/bad.csv --out " + dir + "/o6");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bad.csv' line 3: 3 fields, expected 31"), std::string::npos) << r.err;
  WriteText(dir + "/bad2.csv", csv[0] + "\n" + csv[1].substr(0, csv[1].rfind(',')) + ",x\n");
  r = RunRingtune("plot " + dir + "/bad2.csv --out " + dir + "/o7");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("line 2: field 31 'x' is not a number"), std::string::npos) << r.err;

  // An --out starting with '-' reaches the script as a directory, not an option.
  ASSERT_TRUE(have_matplotlib) << "python3-matplotlib is part of the deps (.ci/deps.sh)";
  const std::string cmd = "cd " + dir + " && " + std::string(RINGTUNE_BIN) + " plot s.csv --out -odd";
  r = RunRingtune("--version >/dev/null; " + cmd);
  EXPECT_EQ(r.status, 0) << r.err;
  struct stat st {};
  EXPECT_EQ(stat((dir + "/-odd/fig3_paths.png").c_str(), &st), 0);
}

// --- 15. resume identity --------------------------------------------------------------------

TEST(Hostile, AResumeByAnotherBuildIsRefused) {
  const std::string dir = ScratchDir("build");
  const std::string out = dir + "/r.json";
  const auto first = RunRingtune("tune " + kSmall + " --budget 10 --out " + out);
  ASSERT_EQ(first.status, 0) << first.err;
  const nlohmann::json header = nlohmann::json::parse(Lines(ReadAll(out + ".journal"))[0]);
  ASSERT_TRUE(header.contains("build")) << header.dump();
  const std::string id = header.at("build").get<std::string>();
  ASSERT_EQ(id.size(), 40u) << id;  // a GNU build-id (SHA-1)

  // The same binary with another build id (what a rebuild from a changed, dirty tree gives
  // while the git hash stays the same): flip one byte of the id in a copy.
  std::string bin = ReadAll(RINGTUNE_BIN);
  std::string raw;
  for (size_t i = 0; i < id.size(); i += 2) raw.push_back(static_cast<char>(std::stoi(id.substr(i, 2), nullptr, 16)));
  const size_t at = bin.find(raw);
  ASSERT_NE(at, std::string::npos);
  bin[at] = static_cast<char>(bin[at] ^ 0x01);
  const std::string copy = dir + "/ringtune-rebuilt";
  WriteText(copy, bin);
  ASSERT_EQ(chmod(copy.c_str(), 0755), 0);
  const std::string cmd = copy + " tune " + kSmall + " --budget 10 --out " + out + " --resume";
  const auto r = RunRingtune("--version >/dev/null; " + cmd);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("different config, seed, budget or ringtune build"), std::string::npos)
      << r.err;
}

// --- 16, 17, 18. messages and inputs refused elsewhere --------------------------------------

TEST(Hostile, MessagesQuoteAtMost80BytesOfAValue) {
  const std::string dir = ScratchDir("long");
  WriteText(dir + "/c.json", "{\"" + std::string(1 << 20, 'k') + "\": 1}");
  auto r = RunRingtune("simulate " + dir + "/c.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(r.err.size(), 300u) << r.err.size();
  r = RunRingtune("simulate --set sim." + std::string(10000, 'a') + "=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(r.err.size(), 300u) << r.err.size();
  r = RunRingtune("simulate --set sim.T=1.7e308");
  EXPECT_EQ(r.status, 2);
  EXPECT_LT(r.err.size(), 200u) << r.err;
}

TEST(Hostile, GainsListsFollowTheJsonRules) {
  auto r = RunRingtune("evaluate builtin:ci_sanity --gains mu1=1e-400");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --gains: mu1=1e-400: 1e-400 is too small for a double (it would be "
                   "read as 0)\n");
  r = RunRingtune("evaluate builtin:ci_sanity --gains mu1=1,mu1=2");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --gains: mu1 is given twice\n");
  r = RunRingtune("evaluate builtin:ci_sanity --gains mu1=0x10");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --gains: mu1=0x10: '0x10' is not a number\n");
}

TEST(Hostile, BytesAfterANulAreNotIgnored) {
  const std::string dir = ScratchDir("nul");
  WriteText(dir + "/c.json", std::string("{\"name\": \"x\"}\0{\"sim\": {\"dt\": -1}}", 34));
  const auto r = RunRingtune("simulate " + dir + "/c.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: config error: " + dir +
                       "/c.json: contains a NUL byte at offset 13 (JSON text has none)\n");
}

// --- 19. Ceres' glog ------------------------------------------------------------------------

TEST(Hostile, ATuneWritesNoGlogLines) {
  const auto r = RunRingtune("tune " + kSmall + " --budget 120 --out " + ScratchDir("glog") +
                             "/r.json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("InitGoogleLogging"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("Terminating:"), std::string::npos) << r.err;
  for (const std::string& line : Lines(r.err)) EXPECT_EQ(line.rfind("tune: ", 0), 0u) << line;
}

// --- 20. the README's --set leader.kind=sturn -----------------------------------------------

TEST(Hostile, LeaderKindSturnWorksOnEveryBuiltin) {
  for (const char* name : {"paper_case1_gradient", "paper_case2_damped", "paper_sturn",
                           "paper_sturn_ff", "paper_tune", "ci_sanity"}) {
    SCOPED_TRACE(name);
    const auto r = RunRingtune(std::string("simulate builtin:") + name +
                               " --set leader.kind=sturn --set sim.T=1");
    EXPECT_EQ(r.status, 0) << r.err;
  }
}

}  // namespace

// --- bounded readers --------------------------------------------------------------------------

namespace {

/// Runs `ringtune ARGS` with its address space capped at 500 MB (ulimit -v): a reader that
/// takes a file whole before checking its size fails there (std::bad_alloc) instead of refusing
/// it. The exit status; stderr in *err.
int RunLimited(const std::string& args, std::string* err) {
  const auto r = RunRingtune("--version >/dev/null; ulimit -v 500000; exec " +
                             std::string(RINGTUNE_BIN) + " " + args);
  *err = r.err;
  return r.status;
}

}  // namespace

TEST(HostileReaders, ASparseFileIsRefusedFromItsSizeBeforeAByteIsRead) {
  const std::string dir = ScratchDir("sparse");
  const std::string big = dir + "/big.json";
  ASSERT_EQ(::truncate((WriteText(big, ""), big).c_str(), off_t{1} << 30), 0);
  for (const std::string& args : {"pick " + big, "evaluate --from-report " + big,
                                  "simulate " + big, "plot " + big + " --out " + dir + "/o"}) {
    SCOPED_TRACE(args);
    std::string err;
    EXPECT_EQ(RunLimited(args, &err), 2) << err;
    EXPECT_NE(err.find("'" + big + "'"), std::string::npos) << err;  // names the path
    EXPECT_NE(err.find("larger than the limit of "), std::string::npos) << err;
  }
}

TEST(HostileReaders, DevZeroAndAFifoThatNeverEndsAreReadUpToTheLimitOnly) {
  const std::string dir = ScratchDir("zero");
  for (const std::string& args : {std::string("pick /dev/zero"), std::string("simulate /dev/zero"),
                                  std::string("evaluate --from-report /dev/zero --point knee"),
                                  std::string("config show /dev/zero")}) {
    SCOPED_TRACE(args);
    std::string err;
    EXPECT_EQ(RunLimited(args, &err), 2) << err;
    EXPECT_NE(err.find("'/dev/zero'"), std::string::npos) << err;
    EXPECT_NE(err.find("larger than the limit of 64 MiB"), std::string::npos) << err;
  }
  // A FIFO whose writer never stops.
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const auto r = RunRingtune("--version >/dev/null; (yes '[1,' >" + fifo + " 2>/dev/null &); " +
                             "ulimit -v 500000; " + std::string(RINGTUNE_BIN) + " pick " + fifo);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("report '" + fifo + "': cannot read it: larger than the limit of 64 MiB"),
            std::string::npos)
      << r.err;
}

TEST(HostileReaders, ASparseJournalIsRefusedFromItsSize) {
  const std::string dir = ScratchDir("sparsej");
  const std::string out = dir + "/r.json";
  ASSERT_EQ(RunRingtune("tune " + kSmall + " --budget 4 --out " + out).status, 0);
  ASSERT_EQ(::truncate((out + ".journal").c_str(), off_t{5} << 30), 0);
  std::string err;
  EXPECT_EQ(RunLimited("tune " + kSmall + " --budget 4 --out " + out + " --resume", &err), 2) << err;
  EXPECT_NE(err.find("journal '" + out + ".journal' is 5368709120 bytes, larger than the limit "
                     "of 4096 MiB"),
            std::string::npos)
      << err;
  struct stat st {};
  ASSERT_EQ(stat((out + ".journal").c_str(), &st), 0);
  EXPECT_EQ(st.st_size, off_t{5} << 30) << "the journal was changed";
}

// --- damaged journals ---------------------------------------------------------------------------

TEST_F(HostileJournal, ADamagedLineBeforeTheLastIsRefusedAndNothingIsDeleted) {
  ASSERT_GE(lines_.size(), 6u);
  struct Damage {
    const char* what;
    std::function<std::string(const std::string&)> edit;
  };
  const Damage damages[] = {
      {"a blank line", [](const std::string&) { return std::string(); }},
      {"a cut byte", [](const std::string& l) { return l.substr(0, l.size() - 1); }},
      {"bad UTF-8", [](const std::string& l) { return l.substr(0, 8) + "\xff\xfe" + l.substr(8); }},
  };
  for (const Damage& d : damages) {
    SCOPED_TRACE(d.what);
    std::vector<std::string> lines = lines_;
    lines[3] = d.edit(lines[3]);  // line 4 of the journal, valid records after it
    const std::string text = JoinLines(lines);
    WriteText(out_ + ".journal", text);
    const auto r = RunRingtune(args_ + " --resume");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("journal '" + out_ + ".journal' line 4"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("the journal is left as it is"), std::string::npos) << r.err;
    EXPECT_EQ(ReadAll(out_ + ".journal"), text) << "records were deleted";
  }
}

TEST_F(HostileJournal, OnlyATornLastLineIsDroppedWithAWarning) {
  std::vector<std::string> lines = lines_;
  const std::string torn = lines.back().substr(0, lines.back().size() / 2);
  lines.pop_back();
  WriteText(out_ + ".journal", JoinLines(lines) + torn);
  const auto r = RunRingtune(args_ + " --resume");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("tune: warning: journal '" + out_ + ".journal' line " +
                       std::to_string(lines_.size()) + ": a torn last line"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(ReadAll(out_ + ".journal"), JoinLines(lines_)) << "the resumed run differs";
  EXPECT_EQ(ringtune_test::ValidateJson(out_), 0);
}

TEST_F(HostileJournal, ImpossibleMetricsAreRefusedNamingTheField) {
  struct Case {
    std::function<void(nlohmann::json*)> edit;
    std::string err;
  };
  const Case cases[] = {
      {[](nlohmann::json* j) { (*j)["aggregate"] = std::vector<double>(9, -1.0); },
       "line 2: aggregate[0] (settling_time): -1.0 must be >= 0 (no metric is negative)"},
      {[](nlohmann::json* j) { (*j)["aggregate"][1] = -1e300; },
       "line 2: aggregate[1] (overshoot): -1e+300 must be >= 0"},
      {[](nlohmann::json* j) { (*j)["aggregate"][0] = -1e308; },
       "line 2: aggregate[0] (settling_time): -1e+308 must be >= 0"},
      {[](nlohmann::json* j) { (*j)["aggregate"][4] = 1e300; },
       "line 2: aggregate.saturation_duration: 1e+300 must be <= 20.0 (sim.T, the horizon"},
      {[](nlohmann::json* j) { (*j)["aggregate"][8] = 1e300; },
       "line 2: aggregate.peak_xi: 1e+300 must be <= 1000000000.0 (sim.max_internal"},
      {[](nlohmann::json* j) { (*j)["aggregate"][1] = 1.7e308; },
       "line 2: aggregate.overshoot: 1.7e+308 must be finite once divided by the baseline's"},
      {[](nlohmann::json* j) { (*j)["settled"] = 99; },
       "line 2: settled 99 and diverged"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.err);
    const auto r = ResumeWith(c.edit);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("journal '" + out_ + ".journal' " + c.err), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  }
}

// --- reports read back --------------------------------------------------------------------------

class HostileReport : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(ScratchDir("hreport"));
    const auto r = RunRingtune("tune " + kSmall + " --budget 12 --out " + *dir_ + "/r.json");
    ASSERT_EQ(r.status, 0) << r.err;
    report_ = new nlohmann::json(nlohmann::json::parse(ReadAll(*dir_ + "/r.json")));
    ASSERT_FALSE(report_->at("pareto").empty());
  }
  static void TearDownTestSuite() {
    delete report_;
    delete dir_;
  }
  /// A copy of the report edited by `edit`, written to a new file; its path.
  static std::string Edited(const std::function<void(nlohmann::json*)>& edit) {
    static int n = 0;
    nlohmann::json doc = *report_;
    edit(&doc);
    const std::string path = *dir_ + "/edited" + std::to_string(n++) + ".json";
    WriteText(path, doc.dump(2));
    return path;
  }
  static std::string* dir_;
  static nlohmann::json* report_;
};
std::string* HostileReport::dir_ = nullptr;
nlohmann::json* HostileReport::report_ = nullptr;

TEST_F(HostileReport, AMissingGainIsRefusedByEveryReader) {
  const std::string path = Edited([](nlohmann::json* d) { d->at("pareto")[0].at("gains").erase("k2"); });
  const std::string id = report_->at("pareto")[0].at("id").dump();
  for (const std::string& args : {"pick " + path + " --point " + id,
                                  "pick " + path + " --point " + id + " --format config",
                                  "evaluate --from-report " + path + " --point " + id,
                                  "simulate --from-report " + path + " --point " + id,
                                  "pick " + path + " --all"}) {
    SCOPED_TRACE(args);
    const auto r = RunRingtune(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err, "ringtune: report '" + path + "': pareto[0].gains.k2: missing (a report's "
                     "point names every gain)\n");
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST_F(HostileReport, ANullConfigIsRefusedNotReplacedByTheDefaults) {
  const std::string path = Edited([](nlohmann::json* d) { (*d)["config"] = nullptr; });
  for (const std::string& args : {"evaluate --from-report " + path, "simulate --from-report " + path,
                                  "pick " + path + " --format config"}) {
    SCOPED_TRACE(args);
    const auto r = RunRingtune(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(r.err, "ringtune: report '" + path + "': config: null must be an object (the run's "
                     "resolved config)\n");
  }
}

TEST_F(HostileReport, EveryFieldReadBackIsWhatRingtuneCouldHaveWritten) {
  struct Case {
    std::function<void(nlohmann::json*)> edit;
    std::string err;
  };
  const Case cases[] = {
      {[](nlohmann::json* d) { d->at("pareto")[0]["id"] = 18446744073709551615ULL; },
       "pareto[0].id: 18446744073709551615 must be an evaluation id (an integer from 0 to "
       "999999999)"},
      {[](nlohmann::json* d) { d->at("pareto")[0]["id"] = 3.9; },
       "pareto[0].id: 3.9 must be an evaluation id"},
      {[](nlohmann::json* d) { d->at("pareto")[0]["id"] = -1; },
       "pareto[0].id: -1 must be an evaluation id"},
      {[](nlohmann::json* d) { d->at("pareto")[0]["settled"] = 2.9; },
       "pareto[0].settled: 2.9 must be a count of settled scenarios"},
      {[](nlohmann::json* d) { d->at("pareto")[0]["settled"] = 1000; },
       "pareto[0].settled: 1000 must be a count of settled scenarios (an integer from 0 to the "
       "report's 5 scenarios)"},
      {[](nlohmann::json* d) { d->at("pareto")[0]["dominates_baseline"] = "false"; },
       "pareto[0].dominates_baseline: \"false\" must be true or false"},
      {[](nlohmann::json* d) { d->at("baseline")["feasible"] = 1; },
       "baseline.feasible: 1 must be true or false"},
      {[](nlohmann::json* d) { d->at("pareto")[0]["flags"] = {1}; },
       "pareto[0].flags[0]: 1 must be a name"},
      {[](nlohmann::json* d) {
         auto& o = d->at("pareto")[0].at("objectives");
         o[o.begin().key()] = -1;
       },
       "must be a number >= 0"},
      {[](nlohmann::json* d) {
         auto& o = d->at("pareto")[0].at("objectives");
         o.erase(o.begin());
       },
       ": missing"},
      {[](nlohmann::json* d) { d->at("pareto")[0].at("gains")["mu1"] = -1; },
       "pareto[0].gains.mu1: -1 must be > 0"},
      {[](nlohmann::json* d) { (*d)["scenarios"] = 0; },
       "scenarios: 0 must be a scenario count (an integer from 1 to 100000)"},
      {[](nlohmann::json* d) { (*d)["knee"] = {{"index", 10000}}; },
       "knee.index: 10000 must be an index into pareto"},
      {[](nlohmann::json* d) { (*d)["objectives"] = {"overshoot", "charm"}; },
       "objectives: \"charm\" is not a tuner objective"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.err);
    const std::string path = Edited(c.edit);
    const auto r = RunRingtune("pick " + path + " --all");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("ringtune: report '" + path + "': "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.err), std::string::npos) << r.err;
  }
}

TEST_F(HostileReport, EditedGainsAreEvaluatedWithAWarningThatTheObjectivesDiffer) {
  const std::string id = report_->at("pareto")[0].at("id").dump();
  const auto same = RunRingtune("evaluate --from-report " + *dir_ + "/r.json --point " + id);
  ASSERT_EQ(same.status, 0) << same.err;
  EXPECT_EQ(same.err.find("warning"), std::string::npos) << same.err;
  const std::string path = Edited([](nlohmann::json* d) {
    auto& g = d->at("pareto")[0].at("gains");
    g["k"] = g.at("k").get<double>() * 1.5;
  });
  const auto r = RunRingtune("evaluate --from-report " + path + " --point " + id);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("evaluate: warning: pareto[0] (evaluation " + id), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(") of " + path + ": "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("differ from the report's"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("edited"), std::string::npos) << r.err;
}

TEST(HostileReportRoundTrip, AMaximisedObjectiveEvaluatedAgainEqualsTheReportsValue) {
  // settled_fraction is minimised as 1 - v and reported as 1 - (1 - v), which is not always v
  // (0.2 is reported 0.19999999999999996). Every reader that evaluates a report's point again
  // compares the report's value with the same transformation, so no edit is seen.
  const std::string dir = ScratchDir("hroundtrip");
  const std::string report = dir + "/r.json";
  const auto r = RunRingtune("tune " + kSmall +
                             " --set 'tuner.objectives=[\"saturation_duration\","
                             "\"settled_fraction\"]' --budget 30 --out " + report);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(ReadAll(report));
  // The batch-level objective has no scenario aggregation: the report names it a fraction.
  EXPECT_EQ(doc.at("aggregation").at("settled_fraction"), "fraction");
  EXPECT_EQ(ringtune_test::ValidateJson(report), 0);
  long inexact = 0;
  for (const auto& p : doc.at("pareto")) {
    const double reported = p.at("objectives").at("settled_fraction").get<double>();
    const double fraction = static_cast<double>(p.at("settled").get<long>()) /
                            static_cast<double>(doc.at("scenarios").get<long>());
    if (reported != fraction) ++inexact;
    SCOPED_TRACE(p.at("id").dump());
    const auto e = RunRingtune("evaluate --from-report " + report + " --point " + p.at("id").dump());
    EXPECT_EQ(e.status, 0) << e.err;
    EXPECT_EQ(e.err.find("warning"), std::string::npos) << e.err;
    const auto k = RunRingtune("pick " + report + " --point " + p.at("id").dump() + " --round 17");
    EXPECT_EQ(k.status, 0) << k.err;
    EXPECT_NE(k.err.find("settled_fraction"), std::string::npos) << k.err;
    EXPECT_EQ(k.err.find("e-14 %"), std::string::npos) << "a change on an unchanged objective: "
                                                       << k.err;
  }
  EXPECT_GT(inexact, 0) << "no front point whose reported settled_fraction differs from its "
                           "fraction: the case this test is about did not occur";
  const auto h = RunRingtune("html " + report + " --out " + dir + "/r.html");
  EXPECT_EQ(h.status, 0) << h.err;
  EXPECT_EQ(h.err.find("other objective values"), std::string::npos) << h.err;
}

TEST_F(HostileReport, HtmlReadsItsReportOnceBoundedAndRefusesBadFieldsAsUsageErrors) {
  const std::string report = *dir_ + "/r.json";
  // Through a pipe: the report is read once, so the page has every front point.
  const std::string page = *dir_ + "/piped.html", err = *dir_ + "/piped.err";
  const int raw = std::system(("cat " + report + " | " + RINGTUNE_BIN + " html /dev/stdin --out " +
                               page + " 2>" + err).c_str());
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << ReadAll(err);
  EXPECT_NE(ReadAll(err).find(std::to_string(report_->at("pareto").size()) + " front points"),
            std::string::npos) << ReadAll(err);
  // A device with no end is refused at the bound, not read until memory runs out.
  auto r = RunRingtune("html /dev/zero --out " + *dir_ + "/zero.html");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("html: cannot read REPORT '/dev/zero': larger than the limit of 64 MiB"),
            std::string::npos) << r.err;
  // A field of another type is a usage error naming it, not an internal error.
  r = RunRingtune("html " + Edited([](nlohmann::json* d) { (*d)["schema"] = 1; }) + " --out " +
                  *dir_ + "/s.html");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("schema is ''"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  // Text that would change how the HTML parser reads the data element is escaped: the data
  // holds no '<' at all, and the page's own script still follows it.
  const std::string hostile = Edited([](nlohmann::json* d) {
    (*d)["config"]["name"] = "<!--<script> </script> <b>";
  });
  const std::string out = *dir_ + "/hostile.html";
  r = RunRingtune("html " + hostile + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = ReadAll(out);
  const std::string open = "<script type=\"application/json\" id=\"ringtune-data\">";
  const size_t a = html.find(open);
  ASSERT_NE(a, std::string::npos);
  const size_t b = html.find("</script>", a);
  ASSERT_NE(b, std::string::npos);
  const std::string data = html.substr(a + open.size(), b - a - open.size());
  EXPECT_EQ(data.find('<'), std::string::npos);
  EXPECT_NE(data.find("\\u003c!--\\u003cscript>"), std::string::npos);
  EXPECT_EQ(nlohmann::json::parse(data).at("report").get<std::string>(), hostile);
}

TEST(HostileHtml, ACompareReportsPointOfAnotherTypeIsAUsageError) {
  const std::string dir = ScratchDir("hhtml");
  const auto c = RunRingtune("compare " + kSmall + " --budget 8 --out " + dir + "/c.json");
  ASSERT_EQ(c.status, 0) << c.err;
  nlohmann::json doc = nlohmann::json::parse(ReadAll(dir + "/c.json"));
  ASSERT_FALSE(doc.at("families")[0].at("pareto").empty());
  doc["families"][0]["pareto"][0]["feasible"] = "yes";
  WriteText(dir + "/bad.json", doc.dump());
  const auto r = RunRingtune("html " + dir + "/bad.json --out " + dir + "/bad.html");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("feasible: \"yes\" must be true or false"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

// --- output paths -------------------------------------------------------------------------------

TEST(HostileOutputs, AJournalNameIsNeverAReportAndALockedFileIsNeverReplaced) {
  const std::string dir = ScratchDir("hlock");
  // --out naming a journal: another run's, or any.
  auto r = RunRingtune("tune " + kSmall + " --budget 4 --out " + dir + "/r.json.journal");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--out '" + dir + "/r.json.journal' is a journal's name"), std::string::npos)
      << r.err;
  struct stat st {};
  EXPECT_NE(stat((dir + "/r.json.journal").c_str(), &st), 0) << "it was written";
  // A file another process holds a flock on (what a running tune holds on its journal).
  const std::string locked = dir + "/locked.json";
  WriteText(locked, "kept\n");
  const int fd = ::open(locked.c_str(), O_RDONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  for (const std::string& args :
       {"tune " + kSmall + " --budget 4 --out " + locked, "simulate --set sim.T=1 --json " + locked,
        "evaluate builtin:ci_sanity --gains mu1=5 --json " + locked,
        "pick " + dir + "/none.json --out " + locked}) {
    SCOPED_TRACE(args);
    r = RunRingtune(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("'" + locked + "' is in use by another ringtune run (pid " +
                         std::to_string(::getpid()) + ")"),
              std::string::npos)
        << r.err;
  }
  ::close(fd);
  EXPECT_EQ(ReadAll(locked), "kept\n");
}

TEST(HostileOutputs, AFileWithAnotherHardLinkIsNeverWritten) {
  const std::string dir = ScratchDir("hlink");
  const std::string other = dir + "/other.json";
  WriteText(other, "precious\n");
  // A journal that is another name of other.json.
  ASSERT_EQ(::link(other.c_str(), (dir + "/s.json.journal").c_str()), 0);
  auto r = RunRingtune("tune " + kSmall + " --budget 4 --out " + dir + "/s.json --force");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("journal '" + dir + "/s.json.journal' has 2 hard links"), std::string::npos)
      << r.err;
  // Outputs that are another name of other.json.
  ASSERT_EQ(::link(other.c_str(), (dir + "/out.json").c_str()), 0);
  const std::string out = dir + "/out.json";
  for (const std::string& args :
       {"tune " + kSmall + " --budget 4 --out " + out, "simulate --set sim.T=1 --json " + out,
        "simulate --set sim.T=1 --csv " + out, "evaluate builtin:ci_sanity --gains mu1=5 --json " + out,
        "scenarios " + kSmall + " --json " + out}) {
    SCOPED_TRACE(args);
    r = RunRingtune(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("'" + out + "' has 3 hard links"), std::string::npos) << r.err;
  }
  EXPECT_EQ(ReadAll(other), "precious\n");
}

TEST(HostileOutputs, AnEmptyPathIsRefused) {
  for (const std::string& args :
       {"tune " + kSmall + " --budget 4 --out ''", std::string("simulate --json ''"),
        std::string("simulate --csv ''"), std::string("evaluate builtin:ci_sanity --gains mu1=5 --json ''"),
        std::string("evaluate --from-report ''"), std::string("sanity builtin:ci_sanity --out ''")}) {
    SCOPED_TRACE(args);
    const auto r = RunRingtune(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(": an empty path (name a file)"), std::string::npos) << r.err;
  }
}

TEST(HostileOutputs, ForceRemovesTheReportOfTheRunItReplaces) {
  const std::string dir = ScratchDir("hforce");
  const std::string out = dir + "/r.json";
  ASSERT_EQ(RunRingtune("tune " + kSmall + " --budget 6 --out " + out).status, 0);
  struct stat st {};
  ASSERT_EQ(stat(out.c_str(), &st), 0);
  // The --force run holds before its first evaluation (RINGTUNE_TEST_HOLD_AFTER=0) and is
  // killed there once its new journal holds only its header and the old report is gone, or
  // after 60 s: a run that keeps the old report fails below.
  const std::string journal = out + ".journal";
  const std::string cmd =
      "--version >/dev/null; (RINGTUNE_TEST_HOLD_AFTER=0 " + std::string(RINGTUNE_BIN) + " tune " +
      kSmall + " --budget 6 --out " + out + " --force >/dev/null 2>&1 & pid=$!; " +
      "i=0; while { [ \"$(wc -l <" + journal + ")\" -ne 1 ] || [ -e " + out + " ]; } && " +
      "[ $i -lt 3000 ]; do sleep 0.02; i=$((i+1)); done; kill -9 $pid; wait $pid)";
  RunRingtune(cmd);
  ASSERT_EQ(Lines(ReadAll(journal)).size(), 1u) << ReadAll(journal);
  EXPECT_NE(stat(out.c_str(), &st), 0) << "the finished report of the replaced run is still there";
}

// --- SIGPIPE ------------------------------------------------------------------------------------

namespace {

/// Runs `ringtune ARGV` with stdout a pipe whose reading end is already closed, SIGPIPE at its
/// default action, stderr to `err_path`; the exit status, or -(signal) if killed by one.
int RunIntoClosedPipe(const std::vector<std::string>& args, const std::string& err_path,
                      const std::string& stdin_path = "/dev/null") {
  int fds[2];
  if (::pipe(fds) != 0) return -1000;
  ::close(fds[0]);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, stdin_path.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 1);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t def;
  sigemptyset(&def);
  sigaddset(&def, SIGPIPE);
  posix_spawnattr_setsigdefault(&attr, &def);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGDEF);
  std::vector<std::string> all = {RINGTUNE_BIN};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, RINGTUNE_BIN, &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(fds[1]);
  if (rc != 0) return -1000;
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return -1000;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

std::vector<std::string> Words(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

TEST(HostileSigpipe, AClosedStdoutIsAFailedWriteNotADeath) {
  const std::string dir = ScratchDir("hpipe");
  const std::string report = dir + "/r.json";
  ASSERT_EQ(RunRingtune("tune " + kSmall + " --budget 4 --out " + report).status, 0);
  WriteText(dir + "/in", "{}\n{\"mu1\": 3}\n");
  const std::vector<std::vector<std::string>> commands = {
      Words("simulate --set sim.T=20"),
      Words("config show builtin:paper_tune"),
      Words("pick " + report + " --all"),
      Words("scenarios " + kSmall),
      Words("evaluate builtin:ci_sanity --stdin"),
      Words("tune " + kSmall + " --budget 4 --out " + report + " --resume"),
  };
  for (const std::vector<std::string>& args : commands) {
    SCOPED_TRACE(args[0] + " " + args[1]);
    const std::string err = dir + "/err";
    const int status = RunIntoClosedPipe(args, err, dir + "/in");
    EXPECT_EQ(status, 1) << "status " << status << ": " << ReadAll(err);
    EXPECT_NE(ReadAll(err).find("ringtune: cannot write to stdout"), std::string::npos)
        << ReadAll(err);
  }
}

TEST(HostileSigpipe, ATuneWhoseStderrIsClosedStillWritesItsReport) {
  const std::string dir = ScratchDir("hhead");
  const std::string out = dir + "/r.json";
  // `tune ... 2>&1 | head -2`: the progress lines meet a closed pipe after two lines.
  const auto r = RunRingtune("--version >/dev/null; { (" + std::string(RINGTUNE_BIN) + " tune " +
                             kSmall + " --budget 40 --out " + out + " 2>&1; echo $? >" + dir +
                             "/status) | head -2; }");
  EXPECT_EQ(Lines(r.out).size(), 2u) << r.out;
  const std::string status = ReadAll(dir + "/status");
  EXPECT_TRUE(status == "0\n" || status == "1\n") << "status " << status;  // never 141
  ASSERT_EQ(ringtune_test::ValidateJson(out), 0);
  const nlohmann::json report = nlohmann::json::parse(ReadAll(out));
  EXPECT_EQ(report.at("partial"), false);
  EXPECT_EQ(report.at("evaluations"), 40);
}

// --- simulate of a run that diverges at once ------------------------------------------------------

TEST(HostileSimulate, ARunThatDivergesAtTheStartGivesAValidReportAndNoInfinities) {
  const std::string dir = ScratchDir("hdiv");
  for (const std::string& set :
       {std::string("--set follower.position=[200000,0,0]"), std::string("--set ring.radius=1e308")}) {
    SCOPED_TRACE(set);
    const std::string json = dir + "/s.json";
    const auto r = RunRingtune("simulate " + set + " --json " + json);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("diverged               true"), std::string::npos) << r.out;
    EXPECT_EQ(ringtune_test::ValidateJson(json), 0) << ReadAll(json);
    const nlohmann::json doc = nlohmann::json::parse(ReadAll(json));
    EXPECT_EQ(doc.at("metrics").at("diverged"), true);
    for (const auto& item : doc.at("extremes").items()) {
      for (const auto& x : item.value()) EXPECT_TRUE(x.is_number()) << item.key() << ": " << x;
    }
    // The batch's evaluation of the same run: finite penalties, a valid report.
    const std::string eval = dir + "/e.json";
    const auto e = RunRingtune("evaluate builtin:paper_case2_damped " + set + " --gains mu1=5 --json " + eval);
    ASSERT_EQ(e.status, 0) << e.err;
    EXPECT_EQ(e.out.find("inf"), std::string::npos) << e.out;
    EXPECT_EQ(ringtune_test::ValidateJson(eval), 0) << ReadAll(eval);
  }
}

// --- messages -----------------------------------------------------------------------------------

TEST(HostileMessages, ASeedBeyondTwoToThe53IsRefusedNotRounded) {
  const std::string dir = ScratchDir("hseed");
  WriteText(dir + "/c.json", R"({"tuner": {"seed": 9007199254740993}})");
  auto r = RunRingtune("simulate " + dir + "/c.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err, "ringtune: config error: tuner.seed: 9007199254740993 must be in [0, "
                   "9007199254740992]\n");
  r = RunRingtune("scenarios builtin:paper_tune --set scenarios.generators=[{\\\"count\\\":2,\\\"seed\\\":9007199254740993}]");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("seed: 9007199254740993 must be in [0, 9007199254740992]"), std::string::npos)
      << r.err;
  r = RunRingtune("simulate --set tuner.seed=9007199254740992");  // 2^53 itself is exact
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(HostileMessages, ControlCharactersOfAConfigNameAreEscapedWhenShown) {
  const std::string dir = ScratchDir("hname");
  WriteText(dir + "/c.json", R"({"name": "a\u001b[2Jb\u0007\u009b", "sim": {"T": 1},
    "scenarios": {"explicit": [{"name": "s\u001b]0;x\u0007"}]}})");
  for (const std::string cmd : {"simulate ", "scenarios ", "evaluate --gains mu1=5 "}) {
    SCOPED_TRACE(cmd);
    const auto r = RunRingtune(cmd + dir + "/c.json");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("a\\u001b[2Jb\\u0007\\u009b"), std::string::npos) << r.out;
    for (char c : r.out) {
      EXPECT_FALSE((static_cast<unsigned char>(c) < 0x20 && c != '\n') || c == 0x7f)
          << "a raw control character " << static_cast<int>(c);
    }
    EXPECT_EQ(r.out.find("\xc2\x9b"), std::string::npos);
  }
  // The JSON keeps the name as written, and validates.
  const auto j = RunRingtune("scenarios " + dir + "/c.json --json " + dir + "/s.json");
  ASSERT_EQ(j.status, 0) << j.err;
  EXPECT_EQ(nlohmann::json::parse(ReadAll(dir + "/s.json")).at("config"), "a\x1b[2Jb\x07\xc2\x9b");
  EXPECT_EQ(ringtune_test::ValidateJson(dir + "/s.json"), 0);
}

TEST(HostileMessages, EveryStdinLineGetsAnAnswerLineBlankOnesToo) {
  const auto r = RunRingtune("evaluate builtin:ci_sanity --stdin --threads 1", "\n{\"mu1\": 4}\n  \n");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> out = Lines(r.out);
  ASSERT_EQ(out.size(), 3u) << r.out;
  EXPECT_EQ(nlohmann::json::parse(out[0]),
            nlohmann::json::parse(R"J({"line": 1, "error": "stdin line 1: a blank line (one JSON object of gains per line)"})J"));
  EXPECT_TRUE(nlohmann::json::parse(out[1]).contains("aggregate"));
  EXPECT_EQ(nlohmann::json::parse(out[2]).at("line"), 3);
  EXPECT_TRUE(nlohmann::json::parse(out[2]).contains("error"));
}
