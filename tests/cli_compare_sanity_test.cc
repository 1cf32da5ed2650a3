// `ringtune compare` and `ringtune sanity`, run as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;

// The paper's claim on its own example: at the paper's gains the damped reference (case 2)
// beats the capped gradient one (case 1) on overshoot, saturation and f2 oscillation.
TEST(CliCompare, ConfiguredVerdictOnThePapersExampleIsDamped) {
  const std::string dir = ScratchDir("cmp");
  const auto r = RunRingtune(
      "compare builtin:paper_case2_damped --budget 20 --threads 2 --set sim.T=30 "
      "--set 'tuner.drivers=[\"nlopt\"]' --set tuner.scalarization.divisions=1 --out " +
      dir + "/c.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/c.json"));
  EXPECT_EQ(j.at("schema"), "ringtune.compare/1");
  const auto& v = j.at("configured").at("verdict");
  EXPECT_EQ(v.at("overshoot"), "damped");
  EXPECT_EQ(v.at("saturation_duration"), "damped");
  EXPECT_EQ(v.at("f2_oscillation_energy"), "damped");
  // The configured gains are the paper's two cases.
  const auto& g = j.at("configured").at("gradient").at("gains");
  EXPECT_EQ(g.at("mu2"), 0.0);
  EXPECT_EQ(g.at("vref_max"), 20.0);
  EXPECT_TRUE(j.at("configured").at("damped").at("gains").at("vref_max").is_null());
  EXPECT_EQ(j.at("configured").at("damped").at("gains").at("mu2"), 2.0);
  // Case 2 has no f2 oscillation; case 1 has.
  EXPECT_EQ(j.at("configured").at("damped").at("objectives").at("f2_oscillation_energy"), 0.0);
  EXPECT_GT(j.at("configured").at("gradient").at("objectives").at("f2_oscillation_energy").get<double>(), 0.0);
  // Both families were tuned with the same budget; the gradient family kept mu2 = 0.
  ASSERT_EQ(j.at("families").size(), 2u);
  EXPECT_EQ(j.at("families")[0].at("name"), "gradient");
  EXPECT_EQ(j.at("families")[1].at("name"), "damped");
  for (const auto& p : j.at("families")[0].at("pareto")) EXPECT_EQ(p.at("gains").at("mu2"), 0.0);
  for (const auto& p : j.at("families")[1].at("pareto")) EXPECT_TRUE(p.at("gains").at("vref_max").is_null());
  EXPECT_LE(j.at("families")[0].at("evaluations").get<long>(), 20);
  // One normalisation for both hypervolumes.
  EXPECT_EQ(j.at("families")[0].at("hypervolume").at("normalization"),
            j.at("families")[1].at("hypervolume").at("normalization"));
  EXPECT_NE(r.out.find("configured gains"), std::string::npos) << r.out;
}

// compare.families with three families, end to end on the S-turn (where the feed-forward
// matters), at a small budget: the report, the verdicts and the table hold every family, one
// normalisation for all, and the damped_ff family really flies with the feed-forward.
TEST(CliCompare, ThreeFamiliesFromTheConfig) {
  const std::string dir = ScratchDir("cmp3");
  const auto r = RunRingtune(
      "compare builtin:paper_sturn --budget 8 --threads 2 --set sim.T=24 "
      "--set 'tuner.drivers=[\"nlopt\"]' --set tuner.scalarization.divisions=1 "
      "--set 'compare.families=[\"gradient\",\"damped\",\"damped_ff\"]' --out " +
      dir + "/c.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/c.json"));
  const std::vector<std::string> names = {"gradient", "damped", "damped_ff"};
  ASSERT_EQ(j.at("families").size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(j.at("families")[k].at("name"), names[k]);
    EXPECT_TRUE(j.at("configured").contains(names[k]));
    EXPECT_TRUE(j.at("hypervolume_verdict").contains(names[k]));
    EXPECT_EQ(j.at("families")[k].at("evaluations").get<long>(), 8);
    EXPECT_EQ(j.at("families")[k].at("hypervolume").at("normalization"), j.at("normalization"));
  }
  EXPECT_EQ(j.at("config").at("compare").at("families"), names);
  // The damped_ff family's configured point is the damped gains with the feed-forward: the
  // same gains, other objectives.
  const auto& d = j.at("configured").at("damped");
  const auto& ff = j.at("configured").at("damped_ff");
  EXPECT_EQ(d.at("gains"), ff.at("gains"));
  EXPECT_NE(d.at("objectives"), ff.at("objectives"));
  for (const auto& p : j.at("families")[2].at("pareto")) EXPECT_TRUE(p.at("gains").at("vref_max").is_null());
  // Every verdict names a family of the three, a tie or none.
  auto valid = [&](const nlohmann::json& v) {
    const std::string s = v.get<std::string>();
    return s == "tie" || s == "none feasible" || std::find(names.begin(), names.end(), s) != names.end();
  };
  for (const char* block : {"tuned_verdict"}) {
    for (const auto& [k, v] : j.at(block).items()) EXPECT_TRUE(valid(v)) << k << " " << v;
  }
  for (const auto& [k, v] : j.at("configured").at("verdict").items()) EXPECT_TRUE(valid(v)) << k;
  EXPECT_TRUE(valid(j.at("hypervolume_verdict").at("winner")));
  // The table: one column per family, the front point of every best value, one overall line.
  for (const std::string& n : names) EXPECT_NE(r.out.find(" " + n), std::string::npos) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(\(id [0-9]+\))"))) << r.out;
  size_t overall = 0;
  for (size_t at = r.out.find("\noverall: "); at != std::string::npos;
       at = r.out.find("\noverall: ", at + 1))
    ++overall;
  EXPECT_EQ(overall, 1u) << r.out;
}

/// The report without the fields that depend on the machine (threads, wall times).
nlohmann::json WithoutMachineFields(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("threads");
    j.erase("wall_time_s");
    for (auto& [k, v] : j.items()) v = WithoutMachineFields(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = WithoutMachineFields(v);
  }
  return j;
}

// All four families (the most a comparison takes) at 1 and 2 threads: the same report, bit
// for bit, apart from the thread count and the wall times; and plot draws all four fronts. At
// every SIMD width the CPU has (a width it lacks is skipped with a message), 2 threads at that
// width against 1 thread at the default width (auto); the plot is drawn once, at scalar.
class CliCompareWidths : public ringtune_test::SimdWidthTest {};

const std::string kCompare4 =
    "compare builtin:ci_sanity --budget 5 --set sim.T=15 "
    "--set 'tuner.drivers=[\"nlopt\"]' --set tuner.scalarization.divisions=1 "
    "--set 'compare.families=[\"damped_ff\",\"gradient\",\"gradient_ff\",\"damped\"]'";

/// The compare run of kCompare4 + extra, writing `path`: its stdout before the report's path.
std::string Compare4(const std::string& extra, const std::string& path) {
  const auto r = RunRingtune(kCompare4 + extra + " --out " + path);
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out.substr(0, r.out.rfind("report "));  // the path differs
}

TEST_P(CliCompareWidths, FourFamiliesAreDeterministicAndPlotted) {
  static const std::string dir = ScratchDir("cmp4");
  static const std::string out1 = Compare4(" --threads 1", dir + "/c1.json");
  const std::string c2 = dir + "/c2-" + Width() + ".json";
  const std::string out2 = Compare4(" --threads 2" + SimdFlag(), c2);
  const auto a = nlohmann::json::parse(ReadAll(dir + "/c1.json"));
  const auto b = nlohmann::json::parse(ReadAll(c2));
  ASSERT_EQ(a.at("families").size(), 4u);
  ASSERT_GT(a.at("config").at("scenarios").at("generators").size(), 0u);  // a real batch
  EXPECT_EQ(a.at("families")[0].at("name"), "damped_ff");
  EXPECT_EQ(a.at("families")[2].at("name"), "gradient_ff");
  for (const auto& p : a.at("families")[2].at("pareto")) EXPECT_EQ(p.at("gains").at("mu2"), 0.0);
  EXPECT_TRUE(WithoutMachineFields(a) == WithoutMachineFields(b)) << "--simd " << Width();
  EXPECT_EQ(out1, out2) << "--simd " << Width();
  EXPECT_NE(out1.find("\noverall: "), std::string::npos) << out1;
  if (Width() != "scalar") return;
  const auto plot = RunRingtune("plot " + dir + "/c1.json --out " + dir + "/figs");
  ASSERT_EQ(plot.status, 0) << plot.err;
  EXPECT_GT(ReadAll(dir + "/figs/compare_fronts.png").size(), 10000u);
}

INSTANTIATE_TEST_SUITE_P(Widths, CliCompareWidths, ::testing::Values("scalar", "avx2", "avx512"),
                         ringtune_test::SimdWidthParamName);

// The default families keep the resolved config (and so the report) as it was before
// compare.families and reference.feedforward existed: neither key is written.
TEST(CliCompare, DefaultFamiliesWriteNoNewConfigKeys) {
  const std::string dir = ScratchDir("cmp2");
  const auto r = RunRingtune(
      "compare builtin:paper_case2_damped --budget 4 --threads 2 --set sim.T=10 "
      "--set 'tuner.drivers=[\"nlopt\"]' --set tuner.scalarization.divisions=1 --out " +
      dir + "/c.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/c.json"));
  EXPECT_FALSE(j.at("config").at("compare").contains("families"));
  EXPECT_FALSE(j.at("config").contains("reference"));
  ASSERT_EQ(j.at("families").size(), 2u);
  // The best tuned values are labelled with the evaluation id of a point of their family's
  // front: in each row, the k-th label is a point of the k-th family.
  std::vector<std::vector<long>> ids(2);
  for (size_t k = 0; k < 2; ++k)
    for (const auto& p : j.at("families")[k].at("pareto")) ids[k].push_back(p.at("id").get<long>());
  long rows = 0;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    size_t k = 0;
    const std::regex label(R"(\(id ([0-9]+)\))");
    for (auto it = std::sregex_iterator(line.begin(), line.end(), label);
         it != std::sregex_iterator(); ++it, ++k) {
      ASSERT_LT(k, 2u) << line;
      const long id = std::stol((*it)[1].str());
      EXPECT_NE(std::find(ids[k].begin(), ids[k].end(), id), ids[k].end()) << line;
    }
    rows += k == 2 ? 1 : 0;
  }
  EXPECT_EQ(rows, static_cast<long>(j.at("objectives").size())) << r.out;
  EXPECT_NE(r.out.find("\noverall: "), std::string::npos) << r.out;
}

// --- compare as a run: journals, resume, refusal, signals --------------------------------

const std::string kSmallCompare =
    "compare builtin:ci_sanity --set sim.T=15 --set 'tuner.drivers=[\"nlopt\"]' "
    "--set tuner.scalarization.divisions=1 --budget 30 --threads 1";

long JournalLines(const std::string& path) {
  std::istringstream in(ReadAll(path));
  long n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

// Stopped by SIGTERM in the second family (held there by RINGTUNE_TEST_HOLD_AFTER until the
// signal), the compare says so, exits 143, writes no report and keeps both journals; --resume
// then ends with the report and the table of an uninterrupted compare.
TEST(CliCompare, InterruptedThenResumedEqualsAnUninterruptedCompare) {
  const std::string dir = ScratchDir("cmp-resume");
  const std::string full = dir + "/full.json", cut = dir + "/cut.json";
  const auto uninterrupted = RunRingtune(kSmallCompare + " --out " + full);
  ASSERT_EQ(uninterrupted.status, 0) << uninterrupted.err;
  // One journal per family, each a header and one line per evaluation.
  const nlohmann::json report = nlohmann::json::parse(ReadAll(full));
  ASSERT_EQ(report.at("families").size(), 2u);
  const std::string first = report.at("families")[0].at("name"),
                    second = report.at("families")[1].at("name");
  const long first_evals = report.at("families")[0].at("evaluations").get<long>();
  EXPECT_EQ(JournalLines(full + "." + first + ".journal"), first_evals + 1);
  EXPECT_EQ(JournalLines(full + "." + second + ".journal"),
            report.at("families")[1].at("evaluations").get<long>() + 1);

  // tune's progress line, per family, with the family's place in the compare.
  EXPECT_NE(uninterrupted.err.find("compare: " + first + " (1 of 2): " +
                                   std::to_string(first_evals) + "/30 evals (0 replayed), "
                                   "best/baseline "),
            std::string::npos)
      << uninterrupted.err;
  EXPECT_NE(uninterrupted.err.find("compare: " + second + " (2 of 2): "), std::string::npos)
      << uninterrupted.err;
  EXPECT_NE(uninterrupted.err.find(" dominate the baseline), HV "), std::string::npos);
  EXPECT_NE(uninterrupted.err.find(" evals/s, ETA "), std::string::npos);

  const long hold = first_evals + 10;  // 10 evaluations into the second family
  const std::string second_journal = cut + "." + second + ".journal";
  const std::string cmd = "(RINGTUNE_TEST_HOLD_AFTER=" + std::to_string(hold) + " " +
                          std::string(RINGTUNE_BIN) + " " + kSmallCompare + " --out " + cut +
                          " >" + dir + "/out 2>" + dir + "/err & p=$!; " +
                          ringtune_test::WaitForJournal(second_journal, 11) +
                          "kill -TERM $p; wait $p; echo $? >" + dir + "/status)";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(ReadAll(dir + "/status"), "143\n");
  const std::string err = ReadAll(dir + "/err");
  EXPECT_NE(err.find("compare: stopped by SIGTERM while tuning the " + second + " family (2 of 2, "),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;
  EXPECT_FALSE(Exists(cut)) << "an interrupted compare writes no report";
  EXPECT_EQ(JournalLines(cut + "." + first + ".journal"), first_evals + 1);
  EXPECT_EQ(JournalLines(second_journal), 11);

  const auto resumed = RunRingtune(kSmallCompare + " --out " + cut + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("compare: " + first + " (1 of 2): " + std::to_string(first_evals) +
                             "/30 evals (" + std::to_string(first_evals) + " replayed)"),
            std::string::npos)
      << resumed.err;
  EXPECT_NE(resumed.err.find("compare: " + first + ": resuming " + std::to_string(first_evals) +
                             " journaled evaluations"),
            std::string::npos)
      << resumed.err;
  EXPECT_NE(resumed.err.find("compare: " + second + ": resuming 10 journaled evaluations"),
            std::string::npos)
      << resumed.err;
  EXPECT_TRUE(WithoutMachineFields(nlohmann::json::parse(ReadAll(cut))) ==
              WithoutMachineFields(report));
  EXPECT_EQ(resumed.out.substr(0, resumed.out.rfind("report ")),
            uninterrupted.out.substr(0, uninterrupted.out.rfind("report ")));
  EXPECT_EQ(ReadAll(cut + "." + second + ".journal"), ReadAll(full + "." + second + ".journal"));
}

// On a terminal (run under script(1)) the progress is one redrawn line per family, ended
// before the next family's start line.
TEST(CliCompare, ProgressOnATerminalIsOneRedrawnLinePerFamily) {
  if (!Exists("/usr/bin/script")) GTEST_SKIP() << "no /usr/bin/script to give compare a terminal";
  const std::string dir = ScratchDir("cmp-tty");
  const std::string cmd = "/usr/bin/script -qec \"" + std::string(RINGTUNE_BIN) +
                          " compare builtin:ci_sanity --set sim.T=10 --budget 6 --threads 1 "
                          "--out " + dir + "/t.json\" /dev/null >" + dir + "/tty 2>&1 </dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string tty = ReadAll(dir + "/tty");
  const size_t first = tty.find("\r\033[Kcompare: gradient (1 of 2): 6/6 evals (0 replayed)");
  const size_t next = tty.find("compare: tuning the damped family (2 of 2");
  ASSERT_NE(first, std::string::npos) << tty;
  ASSERT_NE(next, std::string::npos) << tty;
  EXPECT_LT(first, next);
  EXPECT_EQ(tty.substr(0, next).find('\n', first) != std::string::npos, true) << tty;
  EXPECT_NE(tty.find("\r\033[Kcompare: damped (2 of 2): 6/6 evals"), std::string::npos) << tty;
}

// A second compare to the same --out is refused and the first report kept; --force starts
// over; --resume needs --out.
TEST(CliCompare, ASecondCompareToTheSameOutIsRefused) {
  const std::string dir = ScratchDir("cmp-again");
  const std::string out = dir + "/c.json";
  const std::string args =
      "compare builtin:ci_sanity --set sim.T=10 --set 'tuner.drivers=[\"nlopt\"]' "
      "--set tuner.scalarization.divisions=1 --threads 1 --out " + out;
  ASSERT_EQ(RunRingtune(args + " --budget 6").status, 0);
  const std::string first = ReadAll(out);
  const auto again = RunRingtune(args + " --budget 4");
  EXPECT_EQ(again.status, 2);
  EXPECT_EQ(again.err, "ringtune: report '" + out + "' already exists (an earlier compare); "
                       "--resume continues that run, --force starts over\n");
  EXPECT_EQ(ReadAll(out), first);
  // The journals alone refuse as well.
  ASSERT_EQ(std::remove(out.c_str()), 0);
  const auto journals = RunRingtune(args + " --budget 4");
  EXPECT_EQ(journals.status, 2);
  EXPECT_NE(journals.err.find("already exists"), std::string::npos) << journals.err;
  EXPECT_NE(journals.err.find("--resume continues that run, --force starts over"),
            std::string::npos)
      << journals.err;
  const auto forced = RunRingtune(args + " --budget 4 --force");
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_EQ(nlohmann::json::parse(ReadAll(out)).at("budget"), 4);
  const auto resume = RunRingtune(
      "compare builtin:ci_sanity --budget 4 --resume");
  EXPECT_EQ(resume.status, 2);
  EXPECT_NE(resume.err.find("--resume needs --out FILE"), std::string::npos) << resume.err;
}

/// "  settled [scenarios]   k/N   k/N": the settled row of the configured gains, as the table
/// prints it.
std::string fmt_settled(const nlohmann::json& j, const std::string& block, long scenarios) {
  char buf[64];
  std::string row = "  settled [scenarios]";
  row += std::string(34 - row.size(), ' ');
  for (const auto& f : j.at("families")) {
    const std::string cell =
        std::to_string(j.at(block).at(f.at("name").get<std::string>()).at("settled").get<long>()) +
        "/" + std::to_string(scenarios);
    std::snprintf(buf, sizeof buf, " %22s", cell.c_str());
    row += buf;
  }
  return row + "\n";
}

// The bound warnings of each family (tune's BoundWarnings, the gradient family's vref_max box
// named as compare.gradient_vref_max) on stderr and in the report; the knees and the
// hypervolumes compared side by side, checked against the families' own fronts; the
// configured gains' settled counts; the verdicts on stdout.
TEST(CliCompare, KneesHypervolumesWarningsAndSettledCounts) {
  const std::string dir = ScratchDir("cmp-knees");
  // The gradient family's front piles up at the minimum of the vref_max box (5).
  const auto r = RunRingtune(
      "compare builtin:ci_sanity --budget 30 --threads 2 --set sim.T=20 "
      "--set tuner.bounds.mu1.min=1 --set tuner.bounds.k2.max=10 "
      "--set 'tuner.drivers=[\"nlopt\"]' --set tuner.scalarization.divisions=1 --out " + dir +
      "/c.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/c.json"));
  EXPECT_EQ(ringtune_test::ValidateJson(dir + "/c.json"), 0);
  const auto& families = j.at("families");
  const std::vector<std::string> names = j.at("objectives");
  const long scenarios = j.at("scenarios").get<long>();
  ASSERT_GT(scenarios, 0);

  // Warnings: each family's, on stderr prefixed with its name, and all of them at the top.
  std::vector<std::string> all;
  for (const auto& f : families) {
    const std::string name = f.at("name");
    for (const auto& w : f.at("warnings")) {
      const std::string text = w.get<std::string>();
      EXPECT_NE(r.err.find("compare: " + name + ": warning: " + text + "\n"), std::string::npos)
          << r.err;
      EXPECT_EQ(text.find("tuner.bounds.vref_max"), std::string::npos) << text;
      all.push_back(name + ": " + text);
    }
  }
  EXPECT_EQ(j.at("warnings"), all);
  bool vref = false;
  for (const auto& w : families[0].at("warnings")) {
    vref = vref || w.get<std::string>().find("vref_max at its minimum: widen "
                                             "compare.gradient_vref_max.min (5)") !=
                       std::string::npos;
  }
  EXPECT_TRUE(vref) << families[0].at("warnings").dump() << "\n" << r.err;

  // The knees side by side: the families' own knees, the lowest value winning.
  const auto& kc = j.at("knee_comparison");
  std::map<std::string, long> wins;
  for (size_t i = 0; i < names.size(); ++i) {
    double best = 1e300;
    std::string winner = "none feasible";
    for (const auto& f : families) {
      const std::string name = f.at("name");
      const auto& knee = f.at("knee");
      ASSERT_FALSE(knee.is_null());
      const auto& point = f.at("pareto")[knee.at("index").get<size_t>()];
      EXPECT_EQ(kc.at("families").at(name).at("id"), point.at("id"));
      EXPECT_EQ(kc.at("families").at(name).at("objectives"), point.at("objectives"));
      EXPECT_EQ(kc.at("families").at(name).at("settled"), point.at("settled"));
      const double v = point.at("objectives").at(names[i]).get<double>();
      if (v == best) winner = "tie";
      if (v < best) best = v, winner = name;
    }
    EXPECT_EQ(kc.at("verdict").at(names[i]), winner) << names[i];
    ++wins[winner];
  }
  for (const auto& f : families)
    EXPECT_EQ(kc.at("wins").at(f.at("name").get<std::string>()), wins[f.at("name")]);
  // The hypervolumes, one normalisation: the largest wins.
  const auto& hc = j.at("hypervolume_comparison");
  const double hv0 = families[0].at("hypervolume").at("value").get<double>();
  const double hv1 = families[1].at("hypervolume").at("value").get<double>();
  EXPECT_EQ(hc.at("families").at("gradient").get<double>(), hv0);
  EXPECT_EQ(hc.at("families").at("damped").get<double>(), hv1);
  EXPECT_EQ(hc.at("winner"), hv0 > hv1 ? "gradient" : "damped");

  // The table, on stdout: the configured gains' settled counts, the knees, and each verdict
  // on its own line.
  EXPECT_NE(r.out.find(fmt_settled(j, "configured", scenarios)), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("-- tuned knees, one front point per family: gradient id " +
                       kc.at("families").at("gradient").at("id").dump() + ", damped id " +
                       kc.at("families").at("damped").at("id").dump()),
            std::string::npos)
      << r.out;
  const std::string hv_winner = hc.at("winner");
  EXPECT_NE(r.out.find("\nverdict, hypervolume of the fronts (one normalisation): " + hv_winner +
                       " is largest"),
            std::string::npos)
      << r.out;
  std::string knee_line = "\nverdict, knees (one point per family): ";
  bool first_family = true;
  for (const auto& f : families) {
    const std::string name = f.at("name");
    if (wins[name] == 0) continue;
    knee_line += (first_family ? "" : "; ") + name + " on " + std::to_string(wins[name]) + " of " +
                 std::to_string(names.size());
    first_family = false;
    break;
  }
  EXPECT_NE(r.out.find(knee_line), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nverdict, best values (from different front points): "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\noverall: " + hv_winner + " has the largest front hypervolume"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.err.find("verdict"), std::string::npos) << r.err;
}

TEST(CliSanity, PassesOnTheShippedConfig) {
  const std::string dir = ScratchDir("san");
  const auto r2 = RunRingtune(std::string("sanity ") + RINGTUNE_SOURCE_DIR +
                              "/configs/ci_sanity.json --threads 2 --out " + dir + "/s.json");
  ASSERT_EQ(r2.status, 0) << r2.err;
  EXPECT_NE(r2.out.find("sanity: PASS"), std::string::npos) << r2.out;
  const auto j = nlohmann::json::parse(ReadAll(dir + "/s.json"));
  EXPECT_EQ(j.at("schema"), "ringtune.pareto/1");
  EXPECT_LT(j.at("wall_time_s").get<double>(), 60.0);
  // The gate passed through a point the search found, not through the baseline's gains, and
  // by a margin; the report says which point and validates against its schema.
  const auto& s = j.at("sanity");
  EXPECT_TRUE(s.at("passed").get<bool>());
  EXPECT_FALSE(s.at("point").at("is_baseline_gains").get<bool>());
  EXPECT_NE(s.at("point").at("id"), 0);
  bool improved = false;
  for (const auto& c : s.at("checks")) {
    EXPECT_TRUE(c.at("passed").get<bool>()) << c.dump();
    if (c.at("name") == "improves_on_baseline") improved = c.at("margin").get<double>() > 0;
  }
  EXPECT_TRUE(improved) << s.dump();
  EXPECT_NE(r2.out.find("sanity: passing point: pareto["), std::string::npos) << r2.out;
  EXPECT_EQ(ringtune_test::ValidateJson(dir + "/s.json"), 0);
}

TEST(CliSanity, ImpossibleThresholdFailsAndSaysByHowMuch) {
  const auto r = RunRingtune(
      "sanity builtin:ci_sanity --threads 2 --set tuner.budget=30 "
      "--set 'sanity.thresholds=[{\"metric\": \"settling_time\", \"max\": 0.5}]'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("sanity: FAIL: thresholds: no front point meets them all; the closest, "
                       "pareto["),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("settling_time = "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("> 0.5 (over by "), std::string::npos) << r.err;
}

TEST(CliSanity, WallTimeLimitIsChecked) {
  const auto r = RunRingtune("sanity builtin:ci_sanity --threads 2 --set tuner.budget=10 "
                             "--set sanity.max_wall_time_s=1e-9");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("sanity: FAIL: wall time: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("> max 0.0 s (over by "), std::string::npos) << r.err;
}

TEST(CliSanity, ThresholdOnAMetricThatIsNotAnObjectiveIsAConfigError) {
  const auto r = RunRingtune(
      "sanity builtin:ci_sanity --set 'sanity.thresholds=[{\"metric\": \"peak_xi\", \"max\": 1}]'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "ringtune: config error: sanity.thresholds[0].metric: \"peak_xi\" is not one of "
            "tuner.objectives (settling_time, overshoot, saturation_duration, "
            "f2_oscillation_energy)\n");
}

}  // namespace
