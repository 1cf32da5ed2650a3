// `ringtune tune` end to end (the real binary): the report's shape, determinism across thread
// counts, resume after SIGKILL, re-evaluation of every reported point, and the error exits.
// Small problems: 5 scenarios (base, the S-turn, 3 Monte Carlo) of 20 s, budgets of 60.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::WaitForJournal;
using ringtune_test::WriteText;

const char* kSmall =
    "builtin:paper_tune --set sim.T=20 --set scenarios.generators.0.count=3 "
    "--set tuner.ceres.max_iterations=2";

nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(ReadAll(path)); }

nlohmann::json Stripped(nlohmann::json r) {
  r.erase("wall_time_s");
  r.erase("threads");
  return r;
}

bool Dominates(const nlohmann::json& a, const nlohmann::json& b) {
  bool strictly = false;
  for (auto it = a.begin(); it != a.end(); ++it) {
    const double x = it.value().get<double>(), y = b.at(it.key()).get<double>();
    if (x > y) return false;
    if (x < y) strictly = true;
  }
  return strictly;
}

long LineCount(const std::string& path) {
  std::ifstream in(path);
  long n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

/// One shared run of the small problem (the shape, determinism and re-evaluation tests use it).
const nlohmann::json& SmallReport() {
  static const nlohmann::json report = [] {
    const std::string out = ScratchDir("tune-small") + "/r.json";
    const auto r = RunRingtune(std::string("tune ") + kSmall + " --budget 60 --threads 1 --out " + out);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.status == 0 ? ReadJson(out) : nlohmann::json::object();
  }();
  return report;
}

TEST(CliTune, ReportHasTheSchemaAndANonDominatedFront) {
  const nlohmann::json& r = SmallReport();
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r.at("schema"), "ringtune.pareto/1");
  const std::set<std::string> required = {
      "schema",     "tool",        "config",  "seed",   "threads",     "evaluations", "wall_time_s",
      "objectives", "aggregation", "baseline", "pareto", "knee", "hypervolume", "runs"};
  std::set<std::string> keys, extra;
  for (auto it = r.begin(); it != r.end(); ++it) keys.insert(it.key());
  for (const std::string& k : required) EXPECT_EQ(keys.count(k), 1u) << k;
  for (const std::string& k : keys) {
    if (required.count(k) == 0) extra.insert(k);
  }
  std::string extras;
  for (const std::string& k : extra) extras += k + " ";
  std::printf("[measured] extra report keys: %s\n", extras.c_str());
  EXPECT_EQ(extra, (std::set<std::string>{"constraints", "partial", "scenarios", "stop",
                                          "warnings"}));
  EXPECT_GT(r.at("evaluations").get<long>(), 0);
  EXPECT_LE(r.at("evaluations").get<long>(), 60);
  EXPECT_FALSE(r.at("partial").get<bool>());
  EXPECT_EQ(r.at("seed").get<long>(), 1);
  EXPECT_EQ(r.at("threads").get<long>(), 1);

  const auto objectives = r.at("objectives").get<std::vector<std::string>>();
  ASSERT_EQ(objectives.size(), 4u);
  const auto& front = r.at("pareto");
  ASSERT_FALSE(front.empty());
  for (const auto& e : front) {
    for (const char* g : {"mu1", "mu2", "k", "k2", "k3"}) {
      ASSERT_TRUE(e.at("gains").contains(g)) << g;
      EXPECT_TRUE(std::isfinite(e.at("gains").at(g).get<double>()));
    }
    ASSERT_TRUE(e.at("objectives").is_object());
    EXPECT_EQ(e.at("objectives").size(), objectives.size());
    for (const std::string& o : objectives) {
      EXPECT_TRUE(std::isfinite(e.at("objectives").at(o).get<double>())) << o;
      EXPECT_GE(e.at("objectives").at(o).get<double>(), 0.0) << o;
    }
    EXPECT_TRUE(e.at("feasible").is_boolean());
    EXPECT_TRUE(e.at("flags").is_array());
  }
  for (size_t i = 0; i < front.size(); ++i) {
    for (size_t j = 0; j < front.size(); ++j) {
      if (i == j) continue;
      if (front[i].at("feasible") != front[j].at("feasible")) continue;
      EXPECT_FALSE(Dominates(front[i].at("objectives"), front[j].at("objectives")))
          << "front point " << i << " dominates " << j;
    }
  }
  const double hv = r.at("hypervolume").at("value").get<double>();
  EXPECT_TRUE(std::isfinite(hv));
  EXPECT_GE(hv, 0.0);
  EXPECT_TRUE(std::isfinite(r.at("wall_time_s").get<double>()));
  ASSERT_FALSE(r.at("runs").empty());
  long evals = 0;
  for (const auto& run : r.at("runs")) evals += run.at("evaluations").get<long>();
  EXPECT_EQ(evals, r.at("evaluations").get<long>());
}

TEST(CliTune, TheReportSaysWhyItStoppedAndItsGainsStayInTheirBounds) {
  const nlohmann::json& r = SmallReport();
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r.at("stop"), "budget");
  // Evaluation 0 is the baseline's own gains, as the config gives them.
  const nlohmann::json& runs = r.at("runs");
  ASSERT_FALSE(runs.empty());
  EXPECT_EQ(runs.front().at("algorithm"), "baseline");
  EXPECT_EQ(runs.front().at("best_id"), 0);
  EXPECT_EQ(runs.front().at("best_gains"), r.at("baseline").at("gains"));
  const nlohmann::json& bounds = r.at("config").at("tuner").at("bounds");
  for (const auto& p : r.at("pareto")) {
    for (auto it = bounds.begin(); it != bounds.end(); ++it) {
      const double v = p.at("gains").at(it.key()).get<double>();
      EXPECT_GE(v, it.value().at("min").get<double>()) << it.key() << " of " << p.at("id");
      EXPECT_LE(v, it.value().at("max").get<double>()) << it.key() << " of " << p.at("id");
    }
  }
}

TEST(CliTune, ARunWithNoFeasiblePointSaysSoAndStillWritesItsReport) {
  const std::string out = ScratchDir("tune-infeasible") + "/r.json";
  const auto r = RunRingtune(
      std::string("tune ") + kSmall +
      " --budget 40 --threads 2 --set 'tuner.constraints=[{\"metric\": "
      "\"saturation_duration\", \"max\": 1e-6}, {\"metric\": \"settled_fraction\", "
      "\"min\": 1}]' --out " + out);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("tune: warning: no evaluated point meets every constraint (40 "
                       "evaluations): saturation_duration <= 1e-06 (best reached"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("settled_fraction >= 1 (best reached"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tune: warning: the point closest to feasibility is evaluation "),
            std::string::npos)
      << r.err;
  const nlohmann::json report = ReadJson(out);
  EXPECT_EQ(report.at("hypervolume").at("value"), 0.0);
  bool named = false;
  for (const auto& w : report.at("warnings")) {
    named = named || w.get<std::string>().find("no evaluated point meets every constraint") !=
                         std::string::npos;
  }
  EXPECT_TRUE(named) << report.at("warnings").dump();
}

// At every SIMD width the CPU has (a width it lacks is skipped with a message): 2 threads at
// that width give the report of 1 thread at the default width.
class CliTuneWidths : public ringtune_test::SimdWidthTest {};

TEST_P(CliTuneWidths, ThreadCountDoesNotChangeTheReport) {
  const std::string out = ScratchDir("tune-t2") + "/r.json";
  const auto r = RunRingtune(std::string("tune ") + kSmall + " --budget 60 --threads 2" +
                             SimdFlag() + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json two = ReadJson(out);
  EXPECT_EQ(two.at("threads").get<long>(), 2);
  ASSERT_FALSE(SmallReport().empty());
  EXPECT_EQ(Stripped(SmallReport()), Stripped(two)) << "--simd " << Width();
}

INSTANTIATE_TEST_SUITE_P(Widths, CliTuneWidths, ::testing::Values("scalar", "avx2", "avx512"),
                         ringtune_test::SimdWidthParamName);

TEST(CliTune, ResumeAfterSigkillGivesTheUninterruptedReport) {
  // Killed with SIGKILL once 30 evaluations are journaled: the run holds there
  // (RINGTUNE_TEST_HOLD_AFTER) until the kill, however fast the machine.
  const std::string args =
      std::string("tune builtin:paper_tune --set sim.T=60 --set scenarios.generators.0.count=3 "
                  "--set tuner.ceres.max_iterations=2 --budget 120 --threads 1");
  const std::string dir = ScratchDir("tune-kill");
  const std::string killed = dir + "/killed.json", full = dir + "/full.json";
  const auto uninterrupted = RunRingtune(args + " --out " + full);
  ASSERT_EQ(uninterrupted.status, 0) << uninterrupted.err;
  const long full_lines = LineCount(full + ".journal");

  const std::string journal = killed + ".journal";
  const std::string cmd = "(RINGTUNE_TEST_HOLD_AFTER=30 " + std::string(RINGTUNE_BIN) + " " +
                          args + " --out " + killed + " >/dev/null 2>&1 & p=$!; " +
                          WaitForJournal(journal, 31) + "kill -KILL $p; wait $p)";
  const int raw = std::system(cmd.c_str());
  (void)raw;
  const long lines = LineCount(killed + ".journal");
  std::printf("[measured] journal after SIGKILL: %ld of %ld lines (header + evaluations)\n",
              lines, full_lines);
  ASSERT_GE(lines, 2) << "the killed run journaled nothing";
  ASSERT_LT(lines, full_lines) << "the run finished before the kill: the hold did not hold";
  EXPECT_EQ(lines - 1, 30);
  std::ifstream probe(killed);
  EXPECT_FALSE(probe.good()) << "no report is written by a killed run";

  const auto resumed = RunRingtune(args + " --out " + killed + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  const long journaled = lines - 1;
  EXPECT_NE(resumed.err.find("resuming " + std::to_string(journaled) + " journaled evaluations"),
            std::string::npos)
      << resumed.err;
  EXPECT_EQ(Stripped(ReadJson(killed)), Stripped(ReadJson(full)));
  EXPECT_EQ(LineCount(killed + ".journal"), full_lines);
}

std::string GainsArg(const nlohmann::json& g) {
  std::string s;
  char buf[64];
  for (const char* name : {"mu1", "mu2", "k", "k2", "k3", "vref_max"}) {
    if (!g.contains(name) || g.at(name).is_null()) continue;
    std::snprintf(buf, sizeof buf, "%s%s=%.17g", s.empty() ? "" : ",", name,
                  g.at(name).get<double>());
    s += buf;
  }
  return s;
}

TEST(CliTune, EveryReportedPointReEvaluatesExactly) {
  const nlohmann::json& r = SmallReport();
  ASSERT_FALSE(r.empty());
  const std::string dir = ScratchDir("tune-reeval");
  const std::string config = dir + "/config.json";
  WriteText(config, r.at("config").dump(2));
  std::vector<nlohmann::json> points = {r.at("baseline")};
  for (const auto& e : r.at("pareto")) points.push_back(e);
  const auto objectives = r.at("objectives").get<std::vector<std::string>>();
  for (size_t i = 0; i < points.size(); ++i) {
    const std::string out = dir + "/e" + std::to_string(i) + ".json";
    const auto ev = RunRingtune("evaluate " + config + " --gains " +
                                GainsArg(points[i].at("gains")) + " --threads 1 --json " + out);
    ASSERT_EQ(ev.status, 0) << ev.err;
    const nlohmann::json e = ReadJson(out);
    for (const std::string& o : objectives) {
      EXPECT_EQ(e.at("aggregate").at(o).get<double>(),
                points[i].at("objectives").at(o).get<double>())
          << (i == 0 ? "baseline" : "pareto[" + std::to_string(i - 1) + "]") << " " << o;
    }
  }
}

TEST(CliTune, ResumeWithoutOutIsAUsageError) {
  const auto r = RunRingtune(std::string("tune ") + kSmall + " --budget 10 --resume");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("--resume needs --out"), std::string::npos) << r.err;
}

TEST(CliTune, UnwritableOutFailsBeforeRunning) {
  const auto r = RunRingtune(std::string("tune ") + kSmall + " --budget 10 --out /dev/null/x.json");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("/dev/null/x.json"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("tune: paper_tune"), std::string::npos) << "it started running: " << r.err;
}

TEST(CliTune, UnknownNloptAlgorithmSuggestsTheNearestName) {
  const auto r = RunRingtune(std::string("tune ") + kSmall +
                             " --budget 10 --set tuner.nlopt.algorithm=LN_BOBYQ --out " +
                             ScratchDir("tune-bad") + "/r.json");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("LN_BOBYQ"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("did you mean \"LN_BOBYQA\"?"), std::string::npos) << r.err;
}

}  // namespace
