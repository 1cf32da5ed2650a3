// From a report to the gains you fly, through the real binary: `ringtune pick`, the
// --from-report/--point options of evaluate and simulate, simulate --scenario, evaluate
// --gains as JSON, the tables (full names, units, full-precision gains, --digits), the
// did-you-mean hints, `config show`, and results/ created before the search. Every JSON file
// these tests write is validated against schemas/.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <algorithm>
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

// ci_sanity at a 20 s horizon and 30 evaluations: 6 scenarios.
const std::string kConfig = "builtin:ci_sanity --set sim.T=20";

/// One small tune shared by the tests of this file (written once per test binary run).
const std::string& Report() {
  return ringtune_test::TuneReportOnce("pick", kConfig + " --budget 30 --threads 2");
}

nlohmann::json ReportJson() { return nlohmann::json::parse(ReadAll(Report())); }

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

/// `evaluate ARGS --json FILE`, the report parsed (and validated against its schema).
nlohmann::json EvaluateJson(const std::string& args) {
  const std::string out = ScratchDir("pick-eval") + "/e.json";
  const auto r = RunRingtune("evaluate " + args + " --threads 2 --json " + out);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  EXPECT_EQ(ValidateJson(out), 0) << out;
  return nlohmann::json::parse(ReadAll(out));
}

/// Every objective of `point` (a report's pareto entry or knee) equals the aggregate of an
/// evaluation of its gains, bit for bit.
void ExpectSameObjectives(const nlohmann::json& report, const nlohmann::json& point,
                          const nlohmann::json& evaluation) {
  for (const auto& name : report.at("objectives")) {
    const std::string n = name.get<std::string>();
    EXPECT_EQ(point.at("objectives").at(n).get<double>(), evaluation.at("aggregate").at(n).get<double>())
        << n;
  }
}

const nlohmann::json& FrontPointWithId(const nlohmann::json& report, long id) {
  for (const auto& p : report.at("pareto")) {
    if (p.at("id").get<long>() == id) return p;
  }
  ADD_FAILURE() << "no front point with id " << id;
  return report.at("pareto").at(0);
}

TEST(CliPick, TheReportValidatesAgainstItsSchema) {
  EXPECT_EQ(ValidateJson(Report()), 0);
  // The validator really validates: a report without its front fails.
  nlohmann::json broken = ReportJson();
  broken.erase("pareto");
  const std::string bad = ScratchDir("pick-bad") + "/bad.json";
  WriteText(bad, broken.dump());
  EXPECT_EQ(ValidateJson(bad), 1);
}

// pick's gains text, JSON and config each reproduce the knee's objectives exactly.
TEST(CliPick, KneeGainsRoundTripThroughEvaluateBitForBit) {
  const nlohmann::json report = ReportJson();
  ASSERT_FALSE(report.at("knee").is_null());

  const auto text = RunRingtune("pick " + Report());
  ASSERT_EQ(text.status, 0) << text.err;
  EXPECT_NE(text.err.find("the knee"), std::string::npos) << text.err;
  const std::string gains = Trimmed(text.out);
  EXPECT_EQ(gains.rfind("mu1=", 0), 0u) << gains;
  EXPECT_EQ(Lines(text.out).size(), 1u) << text.out;
  const nlohmann::json e1 = EvaluateJson(kConfig + " --gains '" + gains + "'");
  EXPECT_EQ(e1.at("gains"), report.at("knee").at("gains"));
  ExpectSameObjectives(report, report.at("knee"), e1);

  const auto json = RunRingtune("pick " + Report() + " --format json");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out), report.at("knee").at("gains"));
  const std::string gfile = ScratchDir("pick-g") + "/g.json";
  WriteText(gfile, json.out);
  EXPECT_EQ(ValidateJson("--schema gains.schema.json " + gfile), 0);
  const nlohmann::json e2 = EvaluateJson(kConfig + " --gains '" + Trimmed(json.out) + "'");
  ExpectSameObjectives(report, report.at("knee"), e2);

  const std::string cfg = ScratchDir("pick-c") + "/picked.json";
  const auto config = RunRingtune("pick " + Report() + " --format config --out " + cfg);
  ASSERT_EQ(config.status, 0) << config.err;
  EXPECT_EQ(config.out, "");
  EXPECT_EQ(ValidateJson("--schema config.schema.json " + cfg), 0);
  const nlohmann::json picked = nlohmann::json::parse(ReadAll(cfg));
  EXPECT_EQ(picked.at("gains"), report.at("knee").at("gains"));
  EXPECT_EQ(picked.at("sim").at("T"), 20.0);  // the report's config, --set included
  const nlohmann::json e3 = EvaluateJson(cfg + " --gains '{}'");  // {}: the config's gains
  ExpectSameObjectives(report, report.at("knee"), e3);
}

TEST(CliPick, FromReportOnEvaluateReproducesAnyPoint) {
  const nlohmann::json report = ReportJson();
  const nlohmann::json& last = report.at("pareto").back();
  const long id = last.at("id").get<long>();
  const nlohmann::json e =
      EvaluateJson("--from-report " + Report() + " --point " + std::to_string(id));
  EXPECT_EQ(e.at("gains"), last.at("gains"));
  ExpectSameObjectives(report, last, e);
  EXPECT_EQ(e.at("settled"), last.at("settled"));
  // --point baseline gives the baseline's numbers.
  const nlohmann::json b = EvaluateJson("--from-report " + Report() + " --point baseline");
  EXPECT_EQ(b.at("gains"), report.at("baseline").at("gains"));
  EXPECT_EQ(b.at("aggregate"), report.at("baseline").at("aggregate"));
}

TEST(CliPick, WhereAndMinimiseSelectByObjectivesGainsAndSettled) {
  const nlohmann::json report = ReportJson();
  // The expected answer, computed here from the report.
  double best = 1e300;
  long best_id = -1;
  long matches = 0;
  for (const auto& p : report.at("pareto")) {
    if (p.at("objectives").at("overshoot").get<double>() < 1.0 && p.at("gains").at("mu1").get<double>() <= 2.0) {
      ++matches;
      const double s = p.at("objectives").at("settling_time").get<double>();
      if (s < best) best = s, best_id = p.at("id").get<long>();
    }
  }
  ASSERT_GE(matches, 2) << "the fixture front should have several matches";
  const std::string where = " --where 'overshoot<1, mu1<=2'";
  const auto r = RunRingtune("pick " + Report() + where + " --minimise settling_time --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out), FrontPointWithId(report, best_id).at("gains"));

  // Several matches without --minimise: an error that counts them and names the ways out.
  const auto many = RunRingtune("pick " + Report() + where);
  EXPECT_EQ(many.status, 2);
  EXPECT_NE(many.err.find(std::to_string(matches) + " front points match"), std::string::npos) << many.err;
  EXPECT_NE(many.err.find("--minimise NAME or --point ID, or list them with --all"), std::string::npos)
      << many.err;
  // --all lists them: a header and one row each, with the settled column.
  const auto all = RunRingtune("pick " + Report() + where + " --all");
  ASSERT_EQ(all.status, 0) << all.err;
  const auto rows = Lines(all.out);
  ASSERT_EQ(static_cast<long>(rows.size()), matches + 1) << all.out;
  EXPECT_NE(rows[0].find("overshoot [m]"), std::string::npos) << rows[0];
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_NE(rows[i].find("/" + std::to_string(report.at("scenarios").get<long>())), std::string::npos)
        << rows[i];
  }

  // settled==all: only points that settle in every scenario (the fixture has none).
  long all_settled = 0;
  for (const auto& p : report.at("pareto")) all_settled += p.at("settled") == report.at("scenarios");
  const auto settled = RunRingtune("pick " + Report() + " --where 'settled==all' --all");
  if (all_settled == 0) {
    EXPECT_EQ(settled.status, 2);
    EXPECT_NE(settled.err.find("none of the"), std::string::npos) << settled.err;
  } else {
    EXPECT_EQ(static_cast<long>(Lines(settled.out).size()), all_settled + 1) << settled.out;
  }
  // settled>=N counts scenarios.
  long at_least_3 = 0;
  for (const auto& p : report.at("pareto")) at_least_3 += p.at("settled").get<long>() >= 3;
  const auto three = RunRingtune("pick " + Report() + " --where 'settled>=3' --all");
  if (at_least_3 > 0) {
    ASSERT_EQ(three.status, 0) << three.err;
    EXPECT_EQ(static_cast<long>(Lines(three.out).size()), at_least_3 + 1) << three.out;
  }
}

TEST(CliPick, PointBaselineAndIdAndTheirErrors) {
  const nlohmann::json report = ReportJson();
  auto r = RunRingtune("pick " + Report() + " --point baseline --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out), report.at("baseline").at("gains"));
  const long id = report.at("pareto")[0].at("id").get<long>();
  r = RunRingtune("pick " + Report() + " --point " + std::to_string(id) + " --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out), report.at("pareto")[0].at("gains"));

  r = RunRingtune("pick " + Report() + " --point 999");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("ringtune: --point 999: no front point has evaluation id 999; the front has " +
                       std::to_string(report.at("pareto").size()) + " points, ids "),
            std::string::npos)
      << r.err;
  r = RunRingtune("pick " + Report() + " --point nearest");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --point: 'nearest' is not knee, baseline or an evaluation id\n");
  r = RunRingtune("pick " + Report() + " --point knee --where 'k<1'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --point names one point; it excludes --where and --minimise\n");
}

TEST(CliPick, WhereErrorsNameTheValueAndTheValidNames) {
  auto r = RunRingtune("pick " + Report() + " --where 'overshot<0.5'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "ringtune: --where: unknown name 'overshot'; valid names: settling_time, overshoot, "
            "saturation_duration, f2_oscillation_energy, mu1, mu2, k, k2, k3, vref_max, settled, "
            "settled_fraction, feasible, dominates_baseline, id\n");
  r = RunRingtune("pick " + Report() + " --where 'peak_xi<1'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'peak_xi' is a metric but not an objective of this report"), std::string::npos)
      << r.err;
  r = RunRingtune("pick " + Report() + " --where 'overshoot=0.5'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'=' is not an operator"), std::string::npos) << r.err;
  r = RunRingtune("pick " + Report() + " --where 'overshoot<abc'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --where: 'overshoot<abc': 'abc' is not a number\n");
  r = RunRingtune("pick " + Report() + " --where 'overshoot'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("must be NAME OP VALUE"), std::string::npos) << r.err;
  r = RunRingtune("pick " + Report() + " --where 'overshoot<-1'");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--where 'overshoot<-1': none of the"), std::string::npos) << r.err;
  r = RunRingtune("pick " + Report() + " --minimise bogus");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--minimise: unknown name 'bogus'"), std::string::npos) << r.err;
  r = RunRingtune("pick " + Report() + " --format yaml");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --format: 'yaml' is not gains, json or config\n");
}

/// One shared compare report: the gradient family against damped_ff (whose config carries the
/// feed-forward), on the pick tests' config.
const std::string& CompareReport() {
  static const std::string path = [] {
    const std::string out = ScratchDir("pick-compare") + "/c.json";
    const auto r = RunRingtune(
        "compare " + kConfig + " --budget 20 --threads 2 --set 'tuner.drivers=[\"nlopt\"]' "
        "--set 'compare.families=[\"gradient\",\"damped_ff\"]' --out " + out);
    EXPECT_EQ(r.status, 0) << r.err;
    return out;
  }();
  return path;
}

// pick --family NAME reads that family's front of a compare report as pick reads a tune
// report: the knee by default, --point, --where, --format config; and evaluate --from-report
// --family re-evaluates a family's point to its reported objectives, bit for bit (the
// family's config: its search space, and the feed-forward for damped_ff).
TEST(CliPick, FamilyOfACompareReportWorksAsATuneReport) {
  const nlohmann::json c = nlohmann::json::parse(ReadAll(CompareReport()));
  ASSERT_EQ(c.at("families").size(), 2u);
  for (const auto& f : c.at("families")) {
    const std::string name = f.at("name");
    SCOPED_TRACE(name);
    ASSERT_FALSE(f.at("knee").is_null());
    const auto knee = RunRingtune("pick " + CompareReport() + " --family " + name +
                                  " --format json");
    ASSERT_EQ(knee.status, 0) << knee.err;
    EXPECT_EQ(nlohmann::json::parse(knee.out), f.at("knee").at("gains"));
    EXPECT_NE(knee.err.find("the knee"), std::string::npos) << knee.err;
    EXPECT_NE(knee.err.find(", family " + name), std::string::npos) << knee.err;
    // Any front point by id, re-evaluated through --from-report --family.
    const nlohmann::json& last = f.at("pareto").back();
    const std::string id = std::to_string(last.at("id").get<long>());
    const auto point = RunRingtune("pick " + CompareReport() + " --family " + name +
                                   " --point " + id + " --format json");
    ASSERT_EQ(point.status, 0) << point.err;
    EXPECT_EQ(nlohmann::json::parse(point.out), last.at("gains"));
    const nlohmann::json e = EvaluateJson("--from-report " + CompareReport() + " --family " +
                                          name + " --point " + id);
    EXPECT_EQ(e.at("gains"), last.at("gains"));
    ExpectSameObjectives(c, last, e);
    EXPECT_EQ(e.at("settled"), last.at("settled"));
    // --where selects among the family's points only.
    const auto where = RunRingtune("pick " + CompareReport() + " --family " + name +
                                   " --where 'id==" + id + "'");
    ASSERT_EQ(where.status, 0) << where.err;
    // --format config: the family's config, loadable, with the knee's gains and provenance.
    const std::string cfg = ScratchDir("pick-fam-" + name) + "/k.json";
    const auto config = RunRingtune("pick " + CompareReport() + " --family " + name +
                                    " --format config --out " + cfg);
    ASSERT_EQ(config.status, 0) << config.err;
    const nlohmann::json picked = nlohmann::json::parse(ReadAll(cfg));
    EXPECT_EQ(picked.at("tuner"), f.at("search_space"));
    EXPECT_EQ(picked.contains("reference"), name == "damped_ff");
    EXPECT_NE(picked.at("description").get<std::string>().find(", family " + name),
              std::string::npos);
    const nlohmann::json e2 = EvaluateJson(cfg + " --gains '{}'");
    ExpectSameObjectives(c, f.at("pareto")[f.at("knee").at("index").get<size_t>()], e2);
  }
}

TEST(CliPick, FamilyIsRequiredWithACompareReportAndRefusedWithATuneReport) {
  auto r = RunRingtune("pick " + CompareReport());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: report '" + CompareReport() +
                       "': a compare report (families gradient, damped_ff); choose one with "
                       "--family NAME\n");
  r = RunRingtune("pick " + CompareReport() + " --family damped");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: report '" + CompareReport() +
                       "': --family damped: not a family of this compare report (gradient, "
                       "damped_ff)\n");
  r = RunRingtune("evaluate --from-report " + CompareReport());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("choose one with --family NAME"), std::string::npos) << r.err;
  r = RunRingtune("pick " + Report() + " --family gradient");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--family gradient: this is a Pareto report"), std::string::npos) << r.err;
  r = RunRingtune("evaluate " + kConfig + " --gains mu1=1 --family gradient");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("it needs --from-report REPORT"), std::string::npos) << r.err;
  // A compare report without a "scenarios" key: the count comes from its config.
  const std::string repo =
      std::string(RINGTUNE_SOURCE_DIR) + "/tests/data/reports/compare_without_scenarios.json";
  const nlohmann::json c = nlohmann::json::parse(ReadAll(repo));
  ASSERT_FALSE(c.contains("scenarios"));
  r = RunRingtune("pick " + repo + " --family damped --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out), c.at("families")[1].at("knee").at("gains"));
  EXPECT_NE(r.err.find("settle the most scenarios (16 of 16)"), std::string::npos) << r.err;
}

// A compare report's family names are the report's: however long, the refusal that lists them
// stays one short line.
TEST(CliPick, TheFamiliesARefusalListsAreClipped) {
  const std::string dir = ScratchDir("pick-long-families");
  const std::string name(5000, 'x');
  WriteText(dir + "/cmp.json", R"({"schema": "ringtune.compare/1", "families": [{"name": ")" +
                                   name + R"("}, {"name": ")" + name + R"("}]})");
  for (const std::string& args : {"pick " + dir + "/cmp.json", "pick " + dir + "/cmp.json --family y"}) {
    SCOPED_TRACE(args);
    const auto r = RunRingtune(args);
    EXPECT_EQ(r.status, 2);
    EXPECT_LT(r.err.size(), 600u) << r.err.size();
    EXPECT_NE(r.err.find("compare report ("), std::string::npos) << r.err.substr(0, 300);
  }
}

TEST(CliPick, RefusesWhatIsNotAParetoReportAndNeverOverwritesItsInput) {
  const std::string dir = ScratchDir("pick-in");
  WriteText(dir + "/cmp.json", R"({"schema": "ringtune.compare/1"})");
  auto r = RunRingtune("pick " + dir + "/cmp.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a compare report"), std::string::npos) << r.err;
  WriteText(dir + "/x.json", R"({"schema": "ringtune.pareto/1", "config": {}})");
  r = RunRingtune("pick " + dir + "/x.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: report '" + dir + "/x.json': objectives: missing\n");
  r = RunRingtune("pick " + dir + "/missing.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("cannot read it"), std::string::npos) << r.err;
  // --out naming the report itself is refused before anything is written.
  const std::string before = ReadAll(Report());
  r = RunRingtune("pick " + Report() + " --format config --out " + Report());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(ReadAll(Report()), before);
}

// The front table: full metric names with units, gains as they read back, a settled count on
// every row; --digits rounds.
TEST(CliPick, TablesShowUnitsFullPrecisionGainsAndSettledOnEveryRow) {
  const nlohmann::json report = ReportJson();
  const auto r = RunRingtune("pick " + Report() + " --all");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto rows = Lines(r.out);
  ASSERT_EQ(rows.size(), report.at("pareto").size() + 1) << r.out;
  for (const char* h : {"settling_time [s]", "overshoot [m]", "saturation_duration [s]",
                        "f2_oscillation_energy [m^4 s]", "settled", "vref_max"}) {
    EXPECT_NE(rows[0].find(h), std::string::npos) << h << "\n" << rows[0];
  }
  const std::string scenarios = "/" + std::to_string(report.at("scenarios").get<long>());
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& p = report.at("pareto")[i - 1];
    EXPECT_NE(rows[i].find(" " + std::to_string(p.at("settled").get<long>()) + scenarios),
              std::string::npos)
        << rows[i];
    // The gains at full precision: a token of the row reads back as the report's double
    // exactly. (Not a string match: nlohmann's Grisu2 output is not always the shortest round
    // trip, e.g. 3.1560535492504602 where the table prints 3.15605354925046, the same double.)
    std::vector<double> tokens;
    {
      std::istringstream in(rows[i]);
      for (std::string tok; in >> tok;) {
        char* end = nullptr;
        const double d = std::strtod(tok.c_str(), &end);
        if (end != tok.c_str() && *end == '\0') tokens.push_back(d);
      }
    }
    for (const char* g : {"mu2", "k", "k2"}) {
      const double v = p.at("gains").at(g).get<double>();
      EXPECT_NE(std::find(tokens.begin(), tokens.end(), v), tokens.end())
          << g << " " << p.at("gains").at(g).dump() << "\n" << rows[i];
    }
  }
  // tune prints the same table (and its baseline row).
  const std::string dir = ScratchDir("pick-tab");
  const auto t = RunRingtune("tune " + kConfig + " --budget 6 --threads 2 --digits 3 --out " + dir + "/t.json");
  ASSERT_EQ(t.status, 0) << t.err;
  const auto trows = Lines(t.out);
  ASSERT_GE(trows.size(), 3u);
  EXPECT_NE(trows[0].find("saturation_duration [s]"), std::string::npos) << trows[0];
  EXPECT_EQ(trows[1].rfind("base", 0), 0u) << trows[1];
  // --digits 3: the baseline's saturation 1.36833... shows as 1.37, its mu2 = 2 as 2.
  EXPECT_NE(trows[1].find(" 1.37 "), std::string::npos) << trows[1];
  EXPECT_NE(trows[1].find(" 0/6 "), std::string::npos) << trows[1];
  const auto bad = RunRingtune("tune " + kConfig + " --budget 6 --digits 0 --out " + dir + "/u.json");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--digits"), std::string::npos) << bad.err;
}

TEST(CliEvaluateGains, AcceptsAJsonObjectAndVrefMaxNull) {
  const nlohmann::json a = EvaluateJson(kConfig + " --gains '{\"mu1\": 3, \"k\": 0.7}'");
  const nlohmann::json b = EvaluateJson(kConfig + " --gains mu1=3,k=0.7");
  EXPECT_EQ(a.at("gains"), b.at("gains"));
  EXPECT_EQ(a.at("aggregate"), b.at("aggregate"));
  EXPECT_EQ(a.at("gains").at("mu1"), 3.0);
  // vref_max=null removes a cap: on paper_case1_gradient (capped at 20) it equals the JSON null.
  const std::string g = "builtin:paper_case1_gradient --set sim.T=20";
  const nlohmann::json c = EvaluateJson(g + " --gains vref_max=null");
  const nlohmann::json d = EvaluateJson(g + " --gains '{\"vref_max\": null}'");
  EXPECT_TRUE(c.at("gains").at("vref_max").is_null());
  EXPECT_EQ(c.at("aggregate"), d.at("aggregate"));
  auto r = RunRingtune("evaluate " + kConfig + " --gains '{\"mux\": 1}'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --gains: mux: unknown key (did you mean \"mu1\"?)\n");
  r = RunRingtune("evaluate " + kConfig + " --gains '{\"mu1\": 1'");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --gains: not valid JSON\n");
  r = RunRingtune("evaluate " + kConfig + " --gains mu1=null");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --gains: mu1=null: 'null' is not a number\n");
}

TEST(CliFromReport, UsageErrors) {
  auto r = RunRingtune("evaluate builtin:ci_sanity --from-report " + Report());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--from-report takes the config from the report; drop CONFIG"), std::string::npos)
      << r.err;
  r = RunRingtune("evaluate builtin:ci_sanity --point knee --gains mu1=1");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --point, --where and --minimise select a point of --from-report REPORT\n");
  r = RunRingtune("evaluate");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: evaluate needs CONFIG, or --from-report REPORT\n");
  r = RunRingtune("simulate builtin:ci_sanity --from-report " + Report());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("drop CONFIG 'builtin:ci_sanity'"), std::string::npos) << r.err;
  r = RunRingtune("simulate --from-report " + Report() + " --point 999");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--point 999: no front point has evaluation id 999"), std::string::npos) << r.err;
}

// simulate --scenario I reproduces evaluate's per-scenario metrics of the same point exactly.
TEST(CliSimulateScenario, MatchesEvaluatesPerScenarioMetrics) {
  const std::string dir = ScratchDir("pick-sim");
  const nlohmann::json e = EvaluateJson("--from-report " + Report());  // the knee
  const auto& per = e.at("per_scenario");
  ASSERT_EQ(per.size(), 6u);
  for (const std::string which : {"2", "paper-sturn"}) {
    SCOPED_TRACE(which);
    const std::string out = dir + "/s-" + which + ".json";
    const std::string csv = dir + "/s-" + which + ".csv";
    const auto r = RunRingtune("simulate --from-report " + Report() + " --scenario " + which +
                               " --json " + out + " --csv " + csv + " --every 100");
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(ValidateJson(out), 0);
    const nlohmann::json s = nlohmann::json::parse(ReadAll(out));
    const size_t i = which == "2" ? 2 : 1;
    nlohmann::json expected = per[i];
    const std::string name = expected.at("name").get<std::string>();
    expected.erase("name");
    EXPECT_EQ(s.at("metrics"), expected);
    EXPECT_NE(r.out.find("scenario               " + name), std::string::npos) << r.out;
    EXPECT_EQ(s.at("config").at("gains"), ReportJson().at("knee").at("gains"));
    EXPECT_GT(Lines(ReadAll(csv)).size(), 10u);
  }
  // The base scenario stays the default and is scenario 0.
  const auto b = RunRingtune("simulate --from-report " + Report() + " --json " + dir + "/b.json");
  ASSERT_EQ(b.status, 0) << b.err;
  nlohmann::json base = per[0];
  base.erase("name");
  EXPECT_EQ(nlohmann::json::parse(ReadAll(dir + "/b.json")).at("metrics"), base);

  auto r = RunRingtune("simulate builtin:ci_sanity --scenario 6");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: --scenario 6: the batch of ci_sanity has 6 scenarios (index 0 to 5)\n");
  r = RunRingtune("simulate builtin:ci_sanity --scenario mc-9");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "ringtune: --scenario 'mc-9': no scenario of that name in the batch of ci_sanity (6 "
            "scenarios: base, paper-sturn, mc-0, mc-1, mc-2, mc-3; `ringtune scenarios` lists "
            "them)\n");
}

TEST(CliDidYouMean, SubcommandsAndFlags) {
  auto r = RunRingtune("tnue");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("ringtune: 'tnue' is not a ringtune command; did you mean 'tune'? (commands: ", 0),
            0u)
      << r.err;
  r = RunRingtune("pikc r.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("did you mean 'pick'?"), std::string::npos) << r.err;
  r = RunRingtune("tune builtin:ci_sanity --budgte 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.rfind("ringtune: unknown option '--budgte'; did you mean '--budget'?\n", 0), 0u) << r.err;
  r = RunRingtune("config shwo builtin:ci_sanity");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("did you mean 'show'?"), std::string::npos) << r.err;
  // Nothing near: no guess, but the list of commands.
  r = RunRingtune("xyzzy");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(commands: simulate, evaluate, scenarios, tune"), std::string::npos) << r.err;
}

TEST(CliConfigShow, PrintsABuiltinAsShipped) {
  auto r = RunRingtune("config show builtin:ci_sanity");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, ReadAll(std::string(RINGTUNE_SOURCE_DIR) + "/configs/ci_sanity.json"));
  r = RunRingtune("config show builtin:ci_sanity --set sim.T=7");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto resolved = nlohmann::json::parse(r.out);
  EXPECT_EQ(resolved.at("sim").at("T"), 7.0);
  const std::string file = ScratchDir("cfg") + "/resolved.json";
  WriteText(file, r.out);
  EXPECT_EQ(ValidateJson("--schema config.schema.json " + file), 0);
  r = RunRingtune("config list");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("builtin:paper_tune\n"), std::string::npos) << r.out;
  r = RunRingtune("config show builtin:nope");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown builtin config 'nope'"), std::string::npos) << r.err;
}

int RunIn(const std::string& dir, const std::string& args, std::string* err) {
  const std::string cmd = "cd " + dir + " && " + RINGTUNE_BIN + " " + args + " >/dev/null 2>" + dir + "/err";
  const int raw = std::system(cmd.c_str());
  *err = ReadAll(dir + "/err");
  return (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
}

TEST(CliResultsDir, TuneCreatesResultsWhenMissingAndRefusesAFileBeforeTheSearch) {
  const std::string dir = ScratchDir("resdir");
  std::string err;
  ASSERT_EQ(RunIn(dir, "tune " + kConfig + " --budget 4 --threads 1", &err), 0) << err;
  struct stat st {};
  ASSERT_EQ(stat((dir + "/results").c_str(), &st), 0);
  EXPECT_TRUE(S_ISDIR(st.st_mode));
  const auto out = Lines(ReadAll(dir + "/err"));
  std::string report;
  const std::string ls = dir + "/ls";
  ASSERT_EQ(std::system(("ls " + dir + "/results > " + ls).c_str()), 0);
  for (const std::string& f : Lines(ReadAll(ls))) {
    if (f.size() > 5 && f.substr(f.size() - 5) == ".json") report = dir + "/results/" + f;
  }
  ASSERT_FALSE(report.empty()) << ReadAll(ls);
  EXPECT_EQ(nlohmann::json::parse(ReadAll(report)).at("evaluations"), 4);

  // results is a file: refused before any evaluation (no progress line was printed).
  const std::string dir2 = ScratchDir("resfile");
  WriteText(dir2 + "/results", "not a directory");
  const int status = RunIn(dir2, "tune " + kConfig + " --budget 4 --threads 1", &err);
  EXPECT_NE(status, 0);
  EXPECT_EQ(err.find("evals"), std::string::npos) << err;
  EXPECT_EQ(ReadAll(dir2 + "/results"), "not a directory");
}

}  // namespace

namespace {

/// The significant digits of a number as text: its digits without the exponent, the sign, the
/// leading zeros and the trailing zeros.
int SignificantDigits(const std::string& text) {
  std::string digits;
  for (char c : text.substr(0, text.find_first_of("eE"))) {
    if (c >= '0' && c <= '9') digits += c;
  }
  const size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 0;
  digits = digits.substr(first);
  while (!digits.empty() && digits.back() == '0') digits.pop_back();
  return static_cast<int>(digits.size());
}

/// NAME=VALUE,... as a map of the texts.
std::vector<std::pair<std::string, std::string>> GainTexts(const std::string& list) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(list);
  std::string item;
  while (std::getline(in, item, ',')) {
    const size_t eq = item.find('=');
    out.emplace_back(item.substr(0, eq), item.substr(eq + 1));
  }
  return out;
}

/// The words of the line of `text` whose first word is `first`; empty if none.
std::vector<std::string> RowOf(const std::string& text, const std::string& first) {
  for (const std::string& line : Lines(text)) {
    std::istringstream in(line);
    std::vector<std::string> words;
    std::string w;
    while (in >> w) words.push_back(w);
    if (!words.empty() && words[0] == first) return words;
  }
  return {};
}

}  // namespace

// --round 3: the gains printed have at most 3 significant digits, and the objectives the
// table shows for them are, bit for bit, those `evaluate` gives the same gains.
TEST(CliPickRound, RoundsTheGainsAndReEvaluatesThemAsEvaluateDoes) {
  const nlohmann::json report = ReportJson();
  ASSERT_FALSE(report.at("knee").is_null());
  const auto r = RunRingtune("pick " + Report() + " --round 3 --threads 2");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string gains = Trimmed(r.out);
  ASSERT_EQ(Lines(r.out).size(), 1u) << r.out;
  bool any_changed = false;
  for (const auto& [name, value] : GainTexts(gains)) {
    if (value == "null") {
      EXPECT_TRUE(report.at("knee").at("gains").at(name).is_null()) << name;
      continue;
    }
    EXPECT_LE(SignificantDigits(value), 3) << name << "=" << value;
    any_changed = any_changed ||
                  std::strtod(value.c_str(), nullptr) != report.at("knee").at("gains").at(name).get<double>();
  }
  EXPECT_TRUE(any_changed) << gains;  // the knee's gains are not all of 3 digits

  const nlohmann::json e = EvaluateJson(kConfig + " --gains '" + gains + "'");
  for (const auto& name : report.at("objectives")) {
    const std::string n = name.get<std::string>();
    const std::vector<std::string> row = RowOf(r.err, n);
    ASSERT_GE(row.size(), 4u) << n << "\n" << r.err;
    EXPECT_EQ(std::strtod(row[1].c_str(), nullptr), report.at("knee").at("objectives").at(n).get<double>()) << n;
    EXPECT_EQ(std::strtod(row[2].c_str(), nullptr), e.at("aggregate").at(n).get<double>()) << n;
  }
  const std::vector<std::string> settled = RowOf(r.err, "settled");
  ASSERT_EQ(settled.size(), 7u) << r.err;  // settled N of S M of S
  EXPECT_EQ(settled[1], std::to_string(report.at("knee").at("settled").get<long>()));
  EXPECT_EQ(settled[4], std::to_string(e.at("settled").get<long>()));

  // --format json and config write the rounded gains.
  const auto json = RunRingtune("pick " + Report() + " --round 3 --threads 2 --format json");
  ASSERT_EQ(json.status, 0) << json.err;
  EXPECT_EQ(nlohmann::json::parse(json.out), e.at("gains"));
  const std::string cfg = ScratchDir("pick-round") + "/picked.json";
  const auto config = RunRingtune("pick " + Report() + " --round 3 --threads 2 --format config --out " + cfg);
  ASSERT_EQ(config.status, 0) << config.err;
  EXPECT_EQ(nlohmann::json::parse(ReadAll(cfg)).at("gains"), e.at("gains"));

  // Out of range, or with --all: refused.
  EXPECT_NE(RunRingtune("pick " + Report() + " --round 0").status, 0);
  EXPECT_NE(RunRingtune("pick " + Report() + " --round 18").status, 0);
  const auto all = RunRingtune("pick " + Report() + " --round 3 --all");
  EXPECT_EQ(all.status, 2) << all.err;
  EXPECT_NE(all.err.find("--round"), std::string::npos) << all.err;
}

// A rounded gain outside its tuner.bounds is clamped to the bound, and said.
TEST(CliPickRound, ClampsARoundedGainToItsBoundAndSaysSo) {
  nlohmann::json report = ReportJson();
  const nlohmann::json& knee = report.at("pareto").at(report.at("knee").at("index").get<size_t>());
  const double k = knee.at("gains").at("k").get<double>();
  char one[32];
  std::snprintf(one, sizeof one, "%.0e", k);
  ASSERT_NE(std::strtod(one, nullptr), k);  // k is not of 1 digit: rounding moves it
  report["config"]["tuner"]["bounds"]["k"] = {{"min", k}, {"max", k}, {"log", true}};
  const std::string path = ScratchDir("pick-clamp") + "/r.json";
  WriteText(path, report.dump());
  const auto r = RunRingtune("pick " + path + " --round 1 --threads 2 --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("k").get<double>(), k);
  EXPECT_NE(r.err.find("outside tuner.bounds.k"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("clamped"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("outside tuner.bounds.mu1"), std::string::npos) << r.err;
}

// A gain already outside its tuner.bounds (a baseline may be) is only rounded, not moved to a
// bound it never met.
TEST(CliPickRound, AGainAlreadyOutsideItsBoundsIsOnlyRounded) {
  nlohmann::json report = ReportJson();
  const double mu1 = report.at("baseline").at("gains").at("mu1").get<double>();
  report["config"]["tuner"]["bounds"]["mu1"] = {{"min", mu1 * 2}, {"max", mu1 * 4}, {"log", true}};
  const std::string path = ScratchDir("pick-outside") + "/r.json";
  WriteText(path, report.dump());
  const auto r = RunRingtune("pick " + path + " --point baseline --round 2 --threads 2 --format json");
  ASSERT_EQ(r.status, 0) << r.err;
  char two[32];
  std::snprintf(two, sizeof two, "%.1e", mu1);
  EXPECT_EQ(nlohmann::json::parse(r.out).at("mu1").get<double>(), std::strtod(two, nullptr));
  EXPECT_EQ(r.err.find("clamped"), std::string::npos) << r.err;
}

// --format config records where the gains come from: the report, the evaluation id, the rule.
TEST(CliPickProvenance, TheConfigsDescriptionNamesTheReportThePointAndTheRule) {
  const nlohmann::json report = ReportJson();
  const std::string dir = ScratchDir("pick-prov");
  auto description = [&](const std::string& args) {
    const std::string cfg = dir + "/c.json";
    std::remove(cfg.c_str());
    const auto r = RunRingtune("pick " + Report() + " " + args + " --format config --out " + cfg);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(ValidateJson("--schema config.schema.json " + cfg), 0);
    return nlohmann::json::parse(ReadAll(cfg)).at("description").get<std::string>();
  };
  const std::string knee_id = std::to_string(report.at("knee").at("id").get<long>());
  const std::string d1 = description("");
  EXPECT_NE(d1.find("report '" + Report() + "'"), std::string::npos) << d1;
  EXPECT_NE(d1.find("evaluation id " + knee_id + " "), std::string::npos) << d1;
  EXPECT_NE(d1.find("the knee rule"), std::string::npos) << d1;
  EXPECT_EQ(d1.find("rounded"), std::string::npos) << d1;

  const std::string d2 = description("--where 'settled>=0' --minimise overshoot");
  EXPECT_NE(d2.find("--where 'settled>=0' --minimise overshoot"), std::string::npos) << d2;
  EXPECT_EQ(d2.find("knee rule"), std::string::npos) << d2;

  const long last = report.at("pareto").back().at("id").get<long>();
  const std::string d3 = description("--point " + std::to_string(last) + " --round 4 --threads 2");
  EXPECT_NE(d3.find("evaluation id " + std::to_string(last) + " "), std::string::npos) << d3;
  EXPECT_NE(d3.find("--point " + std::to_string(last)), std::string::npos) << d3;
  EXPECT_NE(d3.find("rounded to 4 digits"), std::string::npos) << d3;
}

// pick without a selector says on stderr the knee rule and why this point: its normalised
// distance, computed here from the report's scales, and the settled-count filter.
TEST(CliPickKnee, ExplainsTheRuleAndThePointOnStderr) {
  const nlohmann::json report = ReportJson();
  ASSERT_FALSE(report.at("knee").is_null());
  const auto r = RunRingtune("pick " + Report());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Lines(r.out).size(), 1u) << r.out;
  EXPECT_NE(r.err.find("pick: knee rule: " + report.at("knee").at("rule").get<std::string>()),
            std::string::npos)
      << r.err;
  const nlohmann::json& scales = report.at("hypervolume").at("normalization").at("scales");
  double d2 = 0.0;
  for (const auto& name : report.at("objectives")) {
    const std::string n = name.get<std::string>();  // all minimised in ci_sanity
    const double v = report.at("knee").at("objectives").at(n).get<double>() / scales.at(n).get<double>();
    d2 += v * v;
  }
  const std::string key = "normalised distance ";
  const size_t at = r.err.find(key);
  ASSERT_NE(at, std::string::npos) << r.err;
  const double shown = std::strtod(r.err.c_str() + at + key.size(), nullptr);
  EXPECT_NEAR(shown, std::sqrt(d2), 1e-5 * std::sqrt(d2)) << r.err;
  long most = -1, feasible = 0;
  for (const auto& p : report.at("pareto")) {
    if (!p.at("feasible").get<bool>()) continue;
    ++feasible;
    most = std::max(most, p.at("settled").get<long>());
  }
  EXPECT_NE(r.err.find(std::to_string(feasible) + " of the " +
                       std::to_string(report.at("pareto").size()) + " front points are feasible"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the most scenarios (" + std::to_string(most) + " of " +
                       std::to_string(report.at("scenarios").get<long>()) + ")"),
            std::string::npos)
      << r.err;
  // Another point: no knee note.
  const long last = report.at("pareto").back().at("id").get<long>();
  const auto other = RunRingtune("pick " + Report() + " --point " + std::to_string(last));
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_EQ(other.err.find("knee rule"), std::string::npos) << other.err;
}
