// Inputs a hostile user can type, end to end (the real binary). Each test pins one way such an
// input could go wrong (a crash, a wrong status, a value out of nowhere, or an unbounded
// resource); the command that reproduces it is in the test.
#include <gtest/gtest.h>

#include <sched.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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
