// What a new user trips on, through the real binary: evaluate's worst scenarios, --out into
// a missing directory, the default tune table's width, the shipped CI gate without warnings,
// the sanity verdict on stdout and every check in the JUnit file, simulate naming its
// scenario, and a mistake answered by ringtune's own message alone.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::ValidateJson;
using ringtune_test::WriteText;

const char* kSmall =
    "builtin:paper_tune --set sim.T=20 --set scenarios.generators.0.count=3 "
    "--set tuner.ceres.max_iterations=2";

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> Words(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

size_t Count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

bool IsFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

/// Significant digits of a number token ("2.09681e-06" has 6).
int SignificantDigits(std::string t) {
  const size_t e = t.find_first_of("eE");
  if (e != std::string::npos) t = t.substr(0, e);
  std::string d;
  for (char c : t) {
    if (c >= '0' && c <= '9') d += c;
  }
  const size_t first = d.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  d = d.substr(first);
  if (t.find('.') == std::string::npos) {
    const size_t last = d.find_last_not_of('0');
    d = d.substr(0, last + 1);
  }
  return static_cast<int>(d.size());
}

bool IsNumber(const std::string& t) {
  char* end = nullptr;
  std::strtod(t.c_str(), &end);
  return !t.empty() && end == t.c_str() + t.size();
}

// evaluate's text names, for each metric, the scenario where it is worst (the largest value:
// every metric is minimised) and that value; the lines it printed before are unchanged.
TEST(CliEvaluateWorst, TheTextNamesEachMetricsWorstScenario) {
  const std::string dir = ScratchDir("ux-worst");
  const auto r = RunRingtune("evaluate builtin:paper_tune --set sim.T=20 --gains mu1=3,k=0.7 "
                             "--threads 2 --json " + dir + "/e.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/e.json"));
  const auto& per = j.at("per_scenario");
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_GE(lines.size(), 12u) << r.out;
  EXPECT_EQ(lines[2].rfind("  metric                 over batch          value  unit", 0), 0u) << r.out;
  size_t at = 0;
  while (at < lines.size() && lines[at].rfind("worst scenario per metric", 0) != 0) ++at;
  ASSERT_LT(at, lines.size()) << r.out;
  EXPECT_EQ(at, 3u + j.at("aggregate").size()) << "the aggregate table comes first\n" << r.out;
  EXPECT_EQ(lines[at], "worst scenario per metric (of " + std::to_string(per.size()) + "):");
  size_t checked = 0;
  for (const auto& [name, value] : j.at("aggregate").items()) {
    size_t worst = 0;
    for (size_t k = 1; k < per.size(); ++k) {
      if (per[k].at(name).get<double>() > per[worst].at(name).get<double>()) worst = k;
    }
    bool found = false;
    for (size_t i = at + 2; i < lines.size(); ++i) {
      const std::vector<std::string> w = Words(lines[i]);
      if (w.empty() || w[0] != name) continue;
      found = true;
      ASSERT_GE(w.size(), 5u) << lines[i];
      char expected[64];
      std::snprintf(expected, sizeof expected, "%.6g", per[worst].at(name).get<double>());
      EXPECT_EQ(w[1], expected) << lines[i];
      // The scenario column starts after the unit's (units may hold a space: "m^4 s").
      const std::vector<std::string> sc = Words(lines[i].substr(lines[at + 1].find("scenario")));
      ASSERT_GE(sc.size(), 2u) << lines[i];
      EXPECT_EQ(sc[0], std::to_string(worst)) << lines[i];
      EXPECT_EQ(sc[1], per[worst].at("name").get<std::string>()) << lines[i];
    }
    EXPECT_TRUE(found) << name << "\n" << r.out;
    ++checked;
  }
  EXPECT_EQ(checked, 9u);
}

// --out FILE in a directory that does not exist yet creates it, for every command that writes
// a file; a directory that cannot be made is a clear error, and the path rules still hold.
TEST(CliOutPaths, MissingDirectoriesAreCreated) {
  const std::string dir = ScratchDir("ux-out");
  const auto t = RunRingtune(std::string("tune ") + kSmall + " --budget 3 --threads 2 --out " +
                             dir + "/results/a/r.json");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_TRUE(IsFile(dir + "/results/a/r.json"));
  EXPECT_TRUE(IsFile(dir + "/results/a/r.json.journal"));
  const std::string report = dir + "/results/a/r.json";

  auto e = RunRingtune("evaluate " + std::string(kSmall) + " --gains mu1=3 --json " + dir +
                       "/e/f/e.json");
  EXPECT_EQ(e.status, 0) << e.err;
  EXPECT_TRUE(IsFile(dir + "/e/f/e.json"));
  e = RunRingtune("sanity builtin:ci_sanity --set tuner.budget=1 --set sanity.min_improvement=0 "
                  "--out " + dir + "/s/s.json --junit " + dir + "/j/k/s.xml");
  EXPECT_EQ(e.status, 0) << e.err;
  EXPECT_TRUE(IsFile(dir + "/s/s.json"));
  EXPECT_TRUE(IsFile(dir + "/j/k/s.xml"));
  e = RunRingtune("pick " + report + " --format config --out " + dir + "/p/q/c.json");
  EXPECT_EQ(e.status, 0) << e.err;
  EXPECT_TRUE(IsFile(dir + "/p/q/c.json"));
  e = RunRingtune("html " + report + " --out " + dir + "/h/page.html");
  EXPECT_EQ(e.status, 0) << e.err;
  EXPECT_TRUE(IsFile(dir + "/h/page.html"));
  e = RunRingtune("simulate " + std::string(kSmall) + " --csv " + dir + "/c/s.csv --every 500 "
                  "--json " + dir + "/c/d/s.json");
  EXPECT_EQ(e.status, 0) << e.err;
  EXPECT_TRUE(IsFile(dir + "/c/s.csv"));
  EXPECT_TRUE(IsFile(dir + "/c/d/s.json"));

  // A component that is a file: refused before the run, naming it.
  WriteText(dir + "/plain", "x");
  const auto bad = RunRingtune(std::string("tune ") + kSmall + " --budget 3 --out " + dir +
                               "/plain/sub/r.json");
  EXPECT_EQ(bad.status, 1) << bad.err;
  EXPECT_EQ(bad.err, "ringtune: cannot create the directory '" + dir + "/plain/sub' for --out '" +
                         dir + "/plain/sub/r.json': '" + dir +
                         "/plain' exists and is not a directory\n");
  EXPECT_EQ(bad.out, "");
  // The output rules hold in a created directory as anywhere: a directory is not replaced.
  const auto dirout = RunRingtune("pick " + report + " --format config --out " + dir + "/p/q");
  EXPECT_EQ(dirout.status, 2) << dirout.err;
  EXPECT_NE(dirout.err.find("is a directory"), std::string::npos) << dirout.err;
}

// The default tune table fits 160 columns: gains and objectives with 6 significant digits, the
// units on a second header line. --digits N keeps the one-line header; the report keeps every
// digit.
TEST(CliTuneTable, TheDefaultTableFitsIn160Columns) {
  const std::string dir = ScratchDir("ux-table");
  const auto r = RunRingtune("tune builtin:paper_tune --budget 40 --threads 2 --out " + dir + "/r.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_GE(lines.size(), 5u) << r.out;
  for (const std::string& l : lines) EXPECT_LE(l.size(), 160u) << l;
  EXPECT_NE(lines[0].find("settling_time"), std::string::npos) << lines[0];
  EXPECT_EQ(lines[0].find("settling_time [s]"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("[s]"), std::string::npos) << lines[1];
  EXPECT_NE(lines[1].find("[m^4 s]"), std::string::npos) << lines[1];
  EXPECT_EQ(lines[2].rfind("base", 0), 0u) << lines[2];
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/r.json"));
  bool long_gain = false;
  for (const auto& p : j.at("pareto")) {
    for (const char* g : {"mu1", "mu2", "k", "k2", "k3"}) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.17g", p.at("gains").at(g).get<double>());
      long_gain = long_gain || SignificantDigits(buf) > 6;
    }
  }
  EXPECT_TRUE(long_gain) << "the report keeps every digit";
  for (size_t i = 2; i < lines.size(); ++i) {
    if (lines[i].rfind("(", 0) == 0) continue;  // the notes under the table
    for (const std::string& w : Words(lines[i])) {
      if (IsNumber(w)) {
        EXPECT_LE(SignificantDigits(w), 6) << w << "\n" << lines[i];
      }
    }
  }
  const auto wide = RunRingtune("tune builtin:paper_tune --budget 40 --threads 2 --digits 17 "
                                "--force --out " + dir + "/r.json");
  ASSERT_EQ(wide.status, 0) << wide.err;
  const std::vector<std::string> w = Lines(wide.out);
  ASSERT_GE(w.size(), 3u);
  EXPECT_NE(w[0].find("settling_time [s]"), std::string::npos) << w[0];
  EXPECT_EQ(w[1].rfind("base", 0), 0u) << w[1];
}

// The shipped CI gate passes with no warning, as a file and as the builtin.
TEST(CliSanityShipped, CiSanityPassesWithoutWarnings) {
  for (const std::string& config :
       {std::string("builtin:ci_sanity"), std::string(RINGTUNE_SOURCE_DIR) + "/configs/ci_sanity.json"}) {
    SCOPED_TRACE(config);
    const auto r = RunRingtune("sanity " + config + " --threads 2");
    EXPECT_EQ(r.status, 0) << r.out << r.err;
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("sanity: PASS"), std::string::npos) << r.out;
  }
}

// A failing gate prints its verdict on stdout, naming the failed checks (stderr still has
// each failure in full).
TEST(CliSanityVerdict, AFailingGatePrintsItsVerdictOnStdout) {
  const auto r = RunRingtune("sanity builtin:ci_sanity --threads 2 --set tuner.budget=1");
  EXPECT_EQ(r.status, 1) << r.err;
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.back().rfind("sanity: FAIL (failed: improves_on_baseline; 1 evaluations, ", 0), 0u)
      << r.out;
  EXPECT_NE(r.err.find("sanity: FAIL: thresholds: no front point meets them all"), std::string::npos)
      << r.err;
}

// After a wall-time failure every configured check is still a testcase of the JUnit file:
// the ones not run are <skipped/>, and the report marks them too.
TEST(CliSanityJunit, EveryConfiguredCheckIsATestcaseAfterAWallTimeFailure) {
  const std::string dir = ScratchDir("ux-junit");
  const auto r = RunRingtune("sanity builtin:ci_sanity --threads 2 --set tuner.budget=4 "
                             "--set sanity.max_wall_time_s=1e-9 --out " + dir + "/s.json --junit " +
                             dir + "/s.xml");
  EXPECT_EQ(r.status, 1) << r.err;
  const std::string xml = ReadAll(dir + "/s.xml");
  // finite, non_dominated, hypervolume, wall_time; feasible_point,
  // threshold:saturation_duration, no_worse_than_baseline, improves_on_baseline.
  EXPECT_EQ(Count(xml, "<testcase "), 8u) << xml;
  EXPECT_EQ(Count(xml, "<failure "), 1u) << xml;
  EXPECT_EQ(Count(xml, "<skipped message=\"not run: the run failed wall_time\"/>"), 4u) << xml;
  EXPECT_NE(xml.find("tests=\"8\" failures=\"1\" errors=\"0\" skipped=\"4\""), std::string::npos) << xml;
  for (const char* name : {"feasible_point", "threshold:saturation_duration",
                           "no_worse_than_baseline", "improves_on_baseline"}) {
    EXPECT_NE(xml.find(std::string("name=\"") + name + "\" time=\"0\">\n      <skipped "),
              std::string::npos)
        << name << "\n" << xml;
    EXPECT_NE(r.out.find(std::string("sanity: SKIP ") + name + ": not run"), std::string::npos)
        << name << "\n" << r.out;
  }
  EXPECT_EQ(ValidateJson(dir + "/s.json"), 0);
  const nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/s.json"));
  const auto& checks = j.at("sanity").at("checks");
  ASSERT_EQ(checks.size(), 8u);
  for (size_t i = 0; i < checks.size(); ++i) {
    EXPECT_EQ(checks[i].at("skipped").get<bool>(), i >= 4) << checks[i].dump();
    if (i >= 4) {
      EXPECT_FALSE(checks[i].at("passed").get<bool>());
    }
  }
  EXPECT_EQ(j.at("sanity").at("failures").size(), 1u);
  EXPECT_NE(r.out.find("; 4 checks not run;"), std::string::npos) << r.out;
}

// simulate says which scenario of the batch it ran, and that evaluate and tune show
// aggregates over the whole batch.
TEST(CliSimulateScenario, TheSummaryNamesTheScenarioItRan) {
  auto r = RunRingtune("simulate builtin:paper_tune --set sim.T=5");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n  scenario               base: scenario 0 of the batch's 16 (evaluate "
                       "and tune's table give aggregates over all 16; --scenario I simulates "
                       "another)\n"),
            std::string::npos)
      << r.out;
  r = RunRingtune("simulate builtin:paper_tune --set sim.T=5 --scenario 3");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n  scenario               mc-1: scenario 3 of the batch's 16 "), std::string::npos)
      << r.out;
  r = RunRingtune("simulate builtin:paper_tune --set sim.T=5 --scenario mc-1");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n  scenario               mc-1: scenario 3 of the batch's 16 "), std::string::npos)
      << r.out;
  r = RunRingtune("simulate builtin:paper_tune --set sim.T=5 --set scenarios.include_base=false");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\n  scenario               base: the config's own scenario, not in its "
                       "batch of 15 (scenarios.include_base is false"),
            std::string::npos)
      << r.out;
}

// A mistake gets ringtune's message alone, without CLI11's text after it; a library error is
// its own line. The exit status stays 2.
TEST(CliMessages, AMistakeGetsOnlyItsOwnMessage) {
  auto r = RunRingtune("tnue");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "ringtune: 'tnue' is not a ringtune command; did you mean 'tune'? (commands: simulate, "
            "evaluate, scenarios, tune, plot, html, compare, sanity, pick, sensitivity, verify, "
            "config)\n"
            "Run 'ringtune --help' for usage.\n");
  r = RunRingtune("tune --budgte 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: unknown option '--budgte'; did you mean '--budget'?\n"
                   "Run 'ringtune --help' for usage.\n");
  r = RunRingtune("config validat x");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.find("A subcommand is required"), std::string::npos) << r.err;
  EXPECT_EQ(Lines(r.err).size(), 2u) << r.err;
  r = RunRingtune("tune nonexistent-config.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: config error: cannot read config 'nonexistent-config.json': No such "
                   "file or directory\n");
  r = RunRingtune("tune builtin:paper_tune --set foo=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: config error: foo: unknown key\n");
  r = RunRingtune("evaluate builtin:paper_tune --gains mu1=x");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --gains: mu1=x: 'x' is not a number\n");
}

}  // namespace
