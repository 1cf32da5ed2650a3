// ringtune-mpi against ringtune: the same reports at R = 1, 2 and 3 ranks (oversubscribed on
// this machine), journal and resume across rank counts, a killed rank, SIGINT under mpirun,
// and bad input stopping every rank with one message. Each test sets OpenMPI's permission to
// run as root in its own command (CI runs as root), never globally.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.h"

namespace {

using ringtune_test::CommandResult;
using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::WaitForJournal;

// Five scenarios of 20 s: enough budget for the drivers' every stage (design, NLopt, Ceres,
// refine).
const std::string kSmall =
    "builtin:paper_tune --set sim.T=20 --set scenarios.generators.0.count=3 "
    "--set tuner.ceres.max_iterations=2 --threads 1";

const std::string kMpiEnv =
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 ";

std::string MpiCommand(int ranks, const std::string& args) {
  return kMpiEnv + RINGTUNE_MPIEXEC + " --oversubscribe -n " + std::to_string(ranks) + " " +
         RINGTUNE_MPI_BIN + " " + args;
}

/// Runs `mpirun -n R ringtune-mpi ARGS` (shell text), capturing stdout and stderr.
CommandResult RunMpi(int ranks, const std::string& args, const std::string& stdin_text = "") {
  static int counter = 0;
  const std::string dir = ScratchDir("mpi" + std::to_string(counter++));
  ringtune_test::WriteText(dir + "/in", stdin_text);
  const std::string cmd = MpiCommand(ranks, args) + " <" + dir + "/in >" + dir + "/out 2>" +
                          dir + "/err";
  const int raw = std::system(cmd.c_str());
  CommandResult r;
  r.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  r.out = ReadAll(dir + "/out");
  r.err = ReadAll(dir + "/err");
  return r;
}

/// The report's text without its "wall_time_s" and "ranks" lines (the two allowed
/// differences); *ranks gets the "ranks" value (0 if absent).
std::string WithoutAllowedLines(const std::string& text, int* ranks) {
  std::istringstream in(text);
  std::string line, out;
  *ranks = 0;
  while (std::getline(in, line)) {
    const size_t r = line.find("\"ranks\": ");
    if (r != std::string::npos) {
      *ranks = std::stoi(line.substr(r + 9));
      continue;
    }
    if (line.find("\"wall_time_s\": ") != std::string::npos) continue;
    out += line + "\n";
  }
  return out;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

/// Expects report `mpi` (of R ranks) to be `single`'s bytes but for the two allowed lines.
void ExpectSameReport(const std::string& single, const std::string& mpi, int ranks) {
  int single_ranks = -1, mpi_ranks = -1;
  const std::string a = WithoutAllowedLines(ReadAll(single), &single_ranks);
  const std::string b = WithoutAllowedLines(ReadAll(mpi), &mpi_ranks);
  ASSERT_GT(a.size(), 100u) << single;
  EXPECT_EQ(single_ranks, 0) << "ringtune's own report has no \"ranks\"";
  EXPECT_EQ(mpi_ranks, ranks);
  EXPECT_TRUE(a == b) << single << " and " << mpi << " differ beyond wall_time_s and ranks";
}

class MpiIdentity : public ::testing::TestWithParam<int> {};

TEST_P(MpiIdentity, TuneReportIsRingtunesButForWallTimeAndRanks) {
  const int ranks = GetParam();
  const std::string dir = ScratchDir("mpi-tune");
  const std::string args = "tune " + kSmall + " --budget 90";
  const auto single = RunRingtune(args + " --out " + dir + "/one.json");
  ASSERT_EQ(single.status, 0) << single.err;
  const auto mpi = RunMpi(ranks, args + " --out " + dir + "/mpi.json");
  ASSERT_EQ(mpi.status, 0) << mpi.err;
  ExpectSameReport(dir + "/one.json", dir + "/mpi.json", ranks);
  // The journals are the same records (the header's build id names the binary).
  const std::string j1 = ReadAll(dir + "/one.json.journal"), j2 = ReadAll(dir + "/mpi.json.journal");
  EXPECT_EQ(j1.substr(j1.find('\n')), j2.substr(j2.find('\n')));
  EXPECT_NE(mpi.err.find("on each of " + std::to_string(ranks) + " ranks"), std::string::npos)
      << mpi.err;
  EXPECT_EQ(Count(mpi.out, "report "), 1u) << "only rank 0 prints:\n" << mpi.out;
  EXPECT_EQ(ringtune_test::ValidateJson(dir + "/mpi.json"), 0);
}

TEST_P(MpiIdentity, CompareReportIsRingtunesButForRanks) {
  const int ranks = GetParam();
  const std::string dir = ScratchDir("mpi-compare");
  const std::string args = "compare " + kSmall + " --budget 40";
  const auto single = RunRingtune(args + " --out " + dir + "/one.json");
  ASSERT_EQ(single.status, 0) << single.err;
  const auto mpi = RunMpi(ranks, args + " --out " + dir + "/mpi.json");
  ASSERT_EQ(mpi.status, 0) << mpi.err;
  ExpectSameReport(dir + "/one.json", dir + "/mpi.json", ranks);
  EXPECT_EQ(single.out.substr(0, single.out.rfind("report ")),
            mpi.out.substr(0, mpi.out.rfind("report ")));
  EXPECT_EQ(ringtune_test::ValidateJson(dir + "/mpi.json"), 0);
  // Rank 0 writes each family's journal, with ringtune's records (the header names the
  // binary's build); an MPI --resume from the first family's whole journal and 10 records of
  // the second's ends with the same report.
  auto records = [](const std::string& text) { return text.substr(text.find('\n') + 1); };
  const nlohmann::json report = nlohmann::json::parse(ReadAll(dir + "/one.json"));
  std::vector<std::string> names;
  for (const auto& f : report.at("families")) names.push_back(f.at("name"));
  ASSERT_EQ(names.size(), 2u);
  for (const std::string& n : names) {
    EXPECT_EQ(records(ReadAll(dir + "/mpi.json." + n + ".journal")),
              records(ReadAll(dir + "/one.json." + n + ".journal")))
        << n;
  }
  ringtune_test::WriteText(dir + "/cut.json." + names[0] + ".journal",
                           ReadAll(dir + "/mpi.json." + names[0] + ".journal"));
  std::istringstream second(ReadAll(dir + "/mpi.json." + names[1] + ".journal"));
  std::string head, line;
  for (int i = 0; i < 11 && std::getline(second, line); ++i) head += line + "\n";
  ringtune_test::WriteText(dir + "/cut.json." + names[1] + ".journal", head);
  const auto resumed = RunMpi(ranks, args + " --out " + dir + "/cut.json --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  ExpectSameReport(dir + "/one.json", dir + "/cut.json", ranks);
  EXPECT_NE(resumed.err.find("compare: " + names[1] + ": resuming 10 journaled evaluations"),
            std::string::npos)
      << resumed.err;
  EXPECT_EQ(ReadAll(dir + "/cut.json." + names[1] + ".journal"),
            ReadAll(dir + "/mpi.json." + names[1] + ".journal"));
}

TEST_P(MpiIdentity, EvaluateReportAndStdinLinesAreRingtunes) {
  const int ranks = GetParam();
  const std::string dir = ScratchDir("mpi-evaluate");
  const std::string args = "evaluate builtin:paper_tune --threads 1 --gains mu1=1,k=0.3";
  const auto single = RunRingtune(args + " --json " + dir + "/one.json");
  ASSERT_EQ(single.status, 0) << single.err;
  const auto mpi = RunMpi(ranks, args + " --json " + dir + "/mpi.json");
  ASSERT_EQ(mpi.status, 0) << mpi.err;
  ExpectSameReport(dir + "/one.json", dir + "/mpi.json", ranks);
  EXPECT_EQ(single.out, mpi.out);
  EXPECT_EQ(ringtune_test::ValidateJson(dir + "/mpi.json"), 0);

  // --stdin: rank 0 reads, every rank evaluates; blank, bad and good lines alike.
  const std::string lines = "{\"mu1\": 1}\n\n{\"k\": 0.3, \"mu2\": 0}\nnot json\n{\"k3\": 2}\n";
  const auto s1 = RunRingtune("evaluate " + kSmall + " --stdin", lines);
  const auto s2 = RunMpi(ranks, "evaluate " + kSmall + " --stdin", lines);
  ASSERT_EQ(s1.status, 0) << s1.err;
  ASSERT_EQ(s2.status, 0) << s2.err;
  EXPECT_EQ(Count(s1.out, "\n"), 5u) << s1.out;  // one answer a line, the blank one's an error
  EXPECT_EQ(s1.out, s2.out);
}

TEST_P(MpiIdentity, SanityReportIsRingtunesButForItsClock) {
  const int ranks = GetParam();
  const std::string dir = ScratchDir("mpi-sanity");
  const std::string args = "sanity builtin:ci_sanity --set tuner.budget=60 --threads 1";
  const auto single = RunRingtune(args + " --out " + dir + "/one.json");
  const auto mpi = RunMpi(ranks, args + " --out " + dir + "/mpi.json");
  EXPECT_EQ(single.status, mpi.status) << mpi.err;
  auto a = nlohmann::json::parse(ReadAll(dir + "/one.json"));
  auto b = nlohmann::json::parse(ReadAll(dir + "/mpi.json"));
  EXPECT_FALSE(a.contains("ranks"));
  EXPECT_EQ(b.at("ranks"), ranks);
  // The clock's fields: wall_time_s and the wall-time check's detail and margin.
  for (nlohmann::json* r : {&a, &b}) {
    r->erase("ranks");
    r->erase("wall_time_s");
    for (auto& c : r->at("sanity").at("checks")) {
      if (c.at("name") == "wall_time") {
        c.erase("detail");
        c.erase("margin");
      }
    }
  }
  EXPECT_EQ(a.dump(), b.dump());
}

INSTANTIATE_TEST_SUITE_P(Ranks, MpiIdentity, ::testing::Values(1, 2, 3),
                         [](const auto& info) { return "R" + std::to_string(info.param); });

// Rank-count determinism at every SIMD width the CPU has (a width it lacks is skipped with a
// message): ringtune-mpi at 2 ranks and --simd W gives the report of ringtune at the default
// width, but for the allowed lines.
class MpiWidths : public ringtune_test::SimdWidthTest {};

TEST_P(MpiWidths, EvaluateReportIsRingtunesAtEveryWidth) {
  const std::string dir = ScratchDir("mpi-widths");
  const std::string args = "evaluate " + kSmall + " --gains mu1=1,k=0.3";
  const auto single = RunRingtune(args + " --json " + dir + "/one.json");
  ASSERT_EQ(single.status, 0) << single.err;
  const auto mpi = RunMpi(2, args + SimdFlag() + " --json " + dir + "/mpi.json");
  ASSERT_EQ(mpi.status, 0) << mpi.err;
  ExpectSameReport(dir + "/one.json", dir + "/mpi.json", 2);
  EXPECT_EQ(single.out, mpi.out) << "--simd " << Width();
}

INSTANTIATE_TEST_SUITE_P(Widths, MpiWidths, ::testing::Values("scalar", "avx2", "avx512"),
                         ringtune_test::SimdWidthParamName);

TEST(MpiRanksPerRun, GroupSizesChangeNothing) {
  const std::string dir = ScratchDir("mpi-rpr");
  const std::string compare = "compare " + kSmall + " --budget 40 --out " + dir;
  const std::string tune = "tune " + kSmall + " --budget 60 --out " + dir;
  ASSERT_EQ(RunRingtune(compare + "/c.json").status, 0);
  ASSERT_EQ(RunRingtune(tune + "/t.json").status, 0);
  for (int k : {1, 2, 3}) {
    const std::string tag = std::to_string(k);
    const auto c = RunMpi(3, compare + "/c" + tag + ".json --ranks-per-run " + tag);
    ASSERT_EQ(c.status, 0) << c.err;
    ExpectSameReport(dir + "/c.json", dir + "/c" + tag + ".json", 3);
    const auto t = RunMpi(3, tune + "/t" + tag + ".json --ranks-per-run " + tag);
    ASSERT_EQ(t.status, 0) << t.err;
    ExpectSameReport(dir + "/t.json", dir + "/t" + tag + ".json", 3);
  }
  // ringtune itself has no such option.
  EXPECT_EQ(RunRingtune(tune + "/x.json --ranks-per-run 2").status, 2);
}

/// The journal's lines (the header first).
std::vector<std::string> JournalLines(const std::string& path) {
  std::istringstream in(ReadAll(path));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

TEST(MpiJournal, SigintGivesAPartialReportAndAResumeWithOtherRanksFinishesIt) {
  const std::string dir = ScratchDir("mpi-sigint");
  const std::string args = "tune " + kSmall + " --budget 100 --out " + dir + "/r.json";
  // mpirun turns SIGINT into SIGTERM for the ranks; they agree to stop at one evaluation.
  // Rank 0 holds after 11 evaluations (RINGTUNE_TEST_HOLD_AFTER), the other waiting for it,
  // until the signal lands, however fast the machine.
  const std::string cmd = "(RINGTUNE_TEST_HOLD_AFTER=11 " + MpiCommand(2, args) + " >" + dir +
                          "/out 2>" + dir + "/err & p=$!; " +
                          WaitForJournal(dir + "/r.json.journal", 12) + "kill -INT $p; wait $p)";
  ASSERT_NE(std::system(cmd.c_str()), -1);
  const auto partial = nlohmann::json::parse(ReadAll(dir + "/r.json"));
  ASSERT_TRUE(partial.at("partial").get<bool>()) << "the run ended before the signal";
  const long done = partial.at("evaluations").get<long>();
  EXPECT_GT(done, 0);
  EXPECT_LT(done, 100);
  EXPECT_EQ(static_cast<long>(JournalLines(dir + "/r.json.journal").size()), done + 1);
  EXPECT_NE(ReadAll(dir + "/out").find("PARTIAL"), std::string::npos);

  const auto resumed = RunMpi(3, args + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming " + std::to_string(done) + " journaled evaluations"),
            std::string::npos)
      << resumed.err;
  ASSERT_EQ(RunRingtune("tune " + kSmall + " --budget 100 --out " + dir + "/one.json").status, 0);
  ExpectSameReport(dir + "/one.json", dir + "/r.json", 3);
}

TEST(MpiFaults, AKilledRankAbortsTheJobTheJournalKeepsItsRecordsAndResumes) {
  const std::string dir = ScratchDir("mpi-kill");
  const std::string args = "tune " + kSmall + " --budget 400 --out " + dir + "/r.json";
  // SIGKILL to rank 1 (found by OpenMPI's OMPI_COMM_WORLD_RANK in its environment) once 11
  // evaluations are journaled. Only this job's ranks: their command line holds `dir`.
  const std::string kill_rank_1 =
      "for q in $(pgrep -f 'ringtune-mpi.*" + dir + "'); do if tr '\\0' '\\n' < /proc/$q/environ 2>/dev/null "
      "| grep -qx OMPI_COMM_WORLD_RANK=1; then kill -9 $q; fi; done";
  const std::string cmd = "(" + MpiCommand(3, args) + " >" + dir + "/out 2>" + dir +
                          "/err & p=$!; " + WaitForJournal(dir + "/r.json.journal", 12) +
                          kill_rank_1 + "; wait $p; echo $? >" + dir + "/status)";
  ASSERT_NE(std::system(cmd.c_str()), -1);
  EXPECT_NE(ReadAll(dir + "/status"), "0\n") << "the job must fail";
  const std::string err = ReadAll(dir + "/err");
  EXPECT_NE(err.find("rank 1"), std::string::npos) << err;
  EXPECT_NE(err.find("signal 9"), std::string::npos) << err;
  struct stat st {};
  EXPECT_NE(::stat((dir + "/r.json").c_str(), &st), 0) << "no report from an aborted job";
  // Every journal line but a torn last one is a whole record.
  const std::vector<std::string> lines = JournalLines(dir + "/r.json.journal");
  ASSERT_GE(lines.size(), 3u) << "the run was killed before it journaled anything";
  for (size_t i = 1; i + 1 < lines.size(); ++i) {
    EXPECT_EQ(nlohmann::json::parse(lines[i]).at("id").get<size_t>(), i - 1);
  }
  // One rank finishes it, exactly as an uninterrupted run.
  const auto resumed = RunMpi(1, args + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  ASSERT_EQ(RunRingtune("tune " + kSmall + " --budget 400 --out " + dir + "/one.json").status, 0);
  ExpectSameReport(dir + "/one.json", dir + "/r.json", 1);
}

TEST(MpiCli, ABadConfigStopsEveryRankWithOneMessage) {
  const auto r = RunMpi(3, "tune " + kSmall + " --set tuner.bounds.mu1.min=5 --set "
                                             "tuner.bounds.mu1.max=1 --out /tmp/never.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Count(r.err, "tuner.bounds.mu1: min 5 > max 1"), 1u) << r.err;
}

TEST(MpiCli, AnOutputRefusedOnRankZeroStopsEveryRank) {
  const std::string dir = ScratchDir("mpi-out");
  // --out names a directory: rank 0 refuses it, the others stop with its status.
  const auto r = RunMpi(3, "tune " + kSmall + " --budget 10 --out " + dir);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(Count(r.err, "ringtune-mpi: "), 1u) << r.err;
  const auto e = RunMpi(2, "evaluate " + kSmall + " --gains mu1=1 --json " + dir);
  EXPECT_EQ(e.status, 2) << e.err;
}

TEST(MpiCli, HasOnlyTheBatchCommands) {
  const auto r = RunMpi(2, "simulate");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("ringtune-mpi"), std::string::npos) << r.err;
}

}  // namespace
