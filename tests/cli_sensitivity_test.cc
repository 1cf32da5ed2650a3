// `ringtune sensitivity` and `ringtune verify` through the real binary, on one small tune
// report: the elasticities against evaluations of the perturbed gains made independently
// through `evaluate --stdin` (bit for bit), the bytes at every thread count, the margins of a
// constraint set at the point's own value, the plot, verify's verdicts and exit statuses, its
// fresh batch against the tuning batch, and the refusals of bad input. Every JSON file these
// tests write is validated against schemas/.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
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

// ci_sanity: 6 scenarios (the base, one explicit, 4 generated with seed 7).
const std::string kConfig = "builtin:ci_sanity";

/// One small tune shared by the tests of this file.
const std::string& Report() {
  return ringtune_test::TuneReportOnce("sens", kConfig + " --budget 40 --threads 2");
}

nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(ReadAll(path)); }

/// `sensitivity ARGS --json FILE`: the report, validated against its schema.
nlohmann::json SensitivityJson(const std::string& args, std::string* out_text = nullptr) {
  static int n = 0;
  const std::string out = ScratchDir("sens-json") + "/s" + std::to_string(n++) + ".json";
  const auto r = RunRingtune("sensitivity " + args + " --json " + out);
  EXPECT_EQ(r.status, 0) << args << "\n" << r.err;
  EXPECT_EQ(ValidateJson(out), 0) << out;
  if (out_text != nullptr) *out_text = r.out;
  return ReadJson(out);
}

/// `verify ARGS --json FILE`: the status, the text and the validated report.
struct VerifyRun {
  int status = -1;
  std::string out, err;
  nlohmann::json json;
};
VerifyRun Verify(const std::string& args) {
  static int n = 0;
  const std::string out = ScratchDir("verify-json") + "/v" + std::to_string(n++) + ".json";
  const auto r = RunRingtune("verify " + args + " --json " + out);
  VerifyRun v{r.status, r.out, r.err, nullptr};
  if (r.status == 0 || r.status == 1) {
    EXPECT_EQ(ValidateJson(out), 0) << out;
    v.json = ReadJson(out);
  }
  return v;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

/// The aggregates of `evaluate CONFIG --stdin` for each gains object, in order.
std::vector<nlohmann::json> EvaluateLines(const std::string& config,
                                          const std::vector<nlohmann::json>& gains) {
  std::string input;
  for (const auto& g : gains) input += g.dump() + "\n";
  const auto r = RunRingtune("evaluate " + config + " --stdin --threads 1", input);
  EXPECT_EQ(r.status, 0) << r.err;
  std::vector<nlohmann::json> out;
  for (const std::string& line : Lines(r.out)) out.push_back(nlohmann::json::parse(line));
  EXPECT_EQ(out.size(), gains.size()) << r.out;
  return out;
}

/// `report` with `edit` applied to its embedded config, written to a new file.
std::string EditedReport(const std::string& name,
                         const std::function<void(nlohmann::json*)>& edit) {
  nlohmann::json doc = ReadJson(Report());
  edit(&doc["config"]);
  const std::string path = ScratchDir("sens-edit") + "/" + name + ".json";
  WriteText(path, doc.dump(2));
  return path;
}

TEST(CliSensitivity, ElasticitiesEqualFiniteDifferencesThroughEvaluateBitForBit) {
  const nlohmann::json report = ReadJson(Report());
  ASSERT_FALSE(report.at("knee").is_null());
  std::string text;
  const nlohmann::json s = SensitivityJson(Report() + " --threads 2 --step 0.1,0.25", &text);
  EXPECT_EQ(s.at("point").at("gains"), report.at("knee").at("gains"));
  EXPECT_EQ(s.at("steps"), nlohmann::json::array({0.1, 0.25}));
  // ci_sanity searches mu1, mu2, k, k2 and k3 (vref_max has no bounds).
  std::vector<std::string> names;
  for (const auto& g : s.at("gains")) names.push_back(g.at("name").get<std::string>());
  EXPECT_EQ(names, (std::vector<std::string>{"mu1", "mu2", "k", "k2", "k3"}));

  // The point itself and every perturbed gain vector, recomputed through evaluate.
  const nlohmann::json knee = report.at("knee").at("gains");
  std::vector<nlohmann::json> gains = {knee};
  int sampled = 0;
  for (const auto& g : s.at("gains")) {
    const std::string name = g.at("name").get<std::string>();
    const double x = knee.at(name).get<double>();
    EXPECT_EQ(g.at("value").get<double>(), x) << name;
    if (x == 0.0) {  // no relative step from 0: listed without samples
      EXPECT_TRUE(g.at("down").empty() && g.at("up").empty()) << name;
      EXPECT_FALSE(g.at("margin").at("down").at("broken").get<bool>()) << name;
      continue;
    }
    ++sampled;
    for (const char* side : {"down", "up"}) {
      ASSERT_EQ(g.at(side).size(), 2u) << name;
      for (size_t k = 0; k < 2; ++k) {
        const double step = (side[0] == 'd' ? -1.0 : 1.0) * (k == 0 ? 0.1 : 0.25);
        const nlohmann::json& smp = g.at(side).at(k);
        EXPECT_EQ(smp.at("step").get<double>(), step);
        EXPECT_EQ(smp.at("gain").get<double>(), x * (1.0 + step)) << name << " " << side;
        nlohmann::json p = knee;
        p[name] = x * (1.0 + step);
        gains.push_back(p);
      }
    }
  }
  EXPECT_GE(sampled, 3);
  const std::vector<nlohmann::json> e = EvaluateLines(kConfig, gains);
  ASSERT_EQ(e.size(), gains.size());
  const nlohmann::json& base = e[0].at("aggregate");
  for (const auto& name : report.at("objectives")) {
    const std::string n = name.get<std::string>();
    EXPECT_EQ(s.at("values").at(n).get<double>(), base.at(n).get<double>()) << n;
  }
  EXPECT_EQ(s.at("settled").get<long>(), e[0].at("settled").get<long>());
  size_t row = 1;
  int defined = 0;
  for (const auto& g : s.at("gains")) {
    if (g.at("down").empty()) continue;
    for (const char* side : {"down", "up"}) {
      for (size_t k = 0; k < 2; ++k, ++row) {
        const nlohmann::json& smp = g.at(side).at(k);
        const double step = smp.at("step").get<double>();
        const nlohmann::json& agg = e[row].at("aggregate");
        for (const auto& name : report.at("objectives")) {
          const std::string n = name.get<std::string>();
          const double f0 = base.at(n).get<double>(), f1 = agg.at(n).get<double>();
          EXPECT_EQ(smp.at("objectives").at(n).get<double>(), f1) << n;
          if (f0 == 0.0) {
            EXPECT_TRUE(smp.at("elasticity").at(n).is_null()) << n;
            continue;
          }
          EXPECT_EQ(smp.at("elasticity").at(n).get<double>(), (f1 - f0) / f0 / step)
              << g.at("name") << " " << side << " " << n;
          ++defined;
        }
        const double s0 = e[0].at("settled").get<double>(), s1 = e[row].at("settled").get<double>();
        EXPECT_EQ(smp.at("settled").get<double>(), s1);
        EXPECT_EQ(smp.at("settled_elasticity").get<double>(), (s1 - s0) / s0 / step);
      }
    }
  }
  EXPECT_GT(defined, 12);

  // The sharpest gain: the largest |elasticity|, named in the JSON and marked in the table.
  double sharpest = -1.0;
  std::string sharpest_name;
  for (const auto& g : s.at("gains")) {
    double m = 0.0;
    for (const char* side : {"down", "up"}) {
      for (const auto& smp : g.at(side)) {
        for (const auto& v : smp.at("elasticity")) {
          if (!v.is_null()) m = std::max(m, std::fabs(v.get<double>()));
        }
      }
    }
    EXPECT_EQ(g.at("sharpness").get<double>(), m) << g.at("name");
    if (m > sharpest) {
      sharpest = m;
      sharpest_name = g.at("name").get<std::string>();
    }
  }
  EXPECT_EQ(s.at("sharpest"), sharpest_name);
  EXPECT_NE(text.find("the point is sharpest in " + sharpest_name + ":"), std::string::npos)
      << text;
  bool marked = false;
  for (const std::string& line : Lines(text)) {
    if (line.find("<- sharpest") == std::string::npos) continue;
    marked = true;
    EXPECT_EQ(line.rfind("  " + sharpest_name + " ", 0), 0u) << line;
  }
  EXPECT_TRUE(marked) << text;
  EXPECT_NE(text.find("step 10 %:"), std::string::npos) << text;
  EXPECT_NE(text.find("step 25 %:"), std::string::npos) << text;
}

TEST(CliSensitivity, TheReportIsTheSameBytesAtOneAndTwoThreads) {
  const std::string dir = ScratchDir("sens-threads");
  const auto a = RunRingtune("sensitivity " + Report() + " --threads 1 --json " + dir + "/1.json");
  const auto b = RunRingtune("sensitivity " + Report() + " --threads 2 --json " + dir + "/2.json");
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  const std::string one = ReadAll(dir + "/1.json");
  EXPECT_FALSE(one.empty());
  EXPECT_EQ(one, ReadAll(dir + "/2.json"));
  EXPECT_EQ(a.out, b.out);
}

// A constraint at the point's own settling time: any change that lengthens it crosses the
// constraint. The margin found is such a change, and the largest safe change below it is not.
TEST(CliSensitivity, AMarginIsTheFirstChangeThatCrossesAConstraintOrBreaksSettling) {
  const nlohmann::json report = ReadJson(Report());
  const double settling = report.at("knee").at("objectives").at("settling_time").get<double>();
  const std::string edited = EditedReport("tight", [&](nlohmann::json* c) {
    (*c)["tuner"]["constraints"] =
        nlohmann::json::array({{{"metric", "settling_time"}, {"max", settling}}});
  });
  std::string text;
  const nlohmann::json s = SensitivityJson(edited + " --threads 2", &text);
  EXPECT_TRUE(s.at("feasible").get<bool>());
  const nlohmann::json knee = report.at("knee").at("gains");
  std::vector<nlohmann::json> probes;
  std::vector<std::pair<std::string, nlohmann::json>> margins;
  for (const auto& g : s.at("gains")) {
    for (const char* side : {"down", "up"}) {
      const nlohmann::json& m = g.at("margin").at(side);
      EXPECT_GE(m.at("limit").get<double>(), 0.0);
      if (!m.at("broken").get<bool>()) {
        EXPECT_TRUE(m.at("change").is_null());
        continue;
      }
      const double change = m.at("change").get<double>(), safe = m.at("safe").get<double>();
      EXPECT_GT(change, safe);
      EXPECT_LE(change, m.at("limit").get<double>());
      // Bisected to 1 % of itself, unless the scan's first step already broke.
      EXPECT_TRUE(change - safe <= 0.01 * change || safe == 0.0) << change << " " << safe;
      const std::string name = g.at("name").get<std::string>();
      nlohmann::json at = knee;
      at[name] = m.at("gain").get<double>();
      probes.push_back(at);
      margins.emplace_back(name + " " + side, m);
      if (safe > 0.0) {
        nlohmann::json ok = knee;
        const double x = knee.at(name).get<double>();
        ok[name] = x * (1.0 + (side[0] == 'd' ? -safe : safe));
        probes.push_back(ok);
        margins.emplace_back("safe", m);
      }
    }
  }
  ASSERT_FALSE(margins.empty()) << text;
  const std::vector<nlohmann::json> e = EvaluateLines(kConfig, probes);
  const long settled = s.at("settled").get<long>();
  int constraint_breaks = 0;
  for (size_t i = 0; i < e.size(); ++i) {
    const double t = e[i].at("aggregate").at("settling_time").get<double>();
    const long n = e[i].at("settled").get<long>();
    const std::string what = margins[i].second.at("what").get<std::string>();
    if (margins[i].first == "safe") {
      EXPECT_TRUE(t <= settling && n >= settled) << margins[i - 1].first << ": " << t;
      continue;
    }
    EXPECT_TRUE(t > settling || n < settled) << margins[i].first << ": " << t;
    if (what.find("constraint settling_time <= ") == 0) {
      EXPECT_GT(t, settling) << margins[i].first;
      ++constraint_breaks;
    } else {
      EXPECT_NE(what.find(" no longer settles"), std::string::npos) << what;
      EXPECT_LT(n, settled) << margins[i].first;
    }
    EXPECT_NE(text.find(what), std::string::npos) << text;
  }
  EXPECT_GT(constraint_breaks, 0) << text;

  // Without the constraint, a margin is either a lost scenario or none within the bounds.
  const nlohmann::json plain = SensitivityJson(Report() + " --threads 2");
  for (const auto& g : plain.at("gains")) {
    for (const char* side : {"down", "up"}) {
      const nlohmann::json& m = g.at("margin").at(side);
      if (m.at("broken").get<bool>()) {
        EXPECT_NE(m.at("what").get<std::string>().find("no longer settles"), std::string::npos);
      }
    }
  }
}

TEST(CliSensitivity, PlotsATornadoPng) {
  const std::string dir = ScratchDir("sens-plot");
  const auto r = RunRingtune("sensitivity " + Report() + " --threads 2 --plot " + dir + "/t.png");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = ReadAll(dir + "/t.png");
  ASSERT_GT(png.size(), 1000u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // Nothing else is left in the directory (the temporary one is removed).
  const auto ls = RunRingtune("--version >/dev/null; ls -A " + dir);
  EXPECT_EQ(ls.out, "t.png\n");
  // Its stdout is the table alone (the plot script's lines are not passed on).
  EXPECT_EQ(r.out.find("wrote "), std::string::npos) << r.out;
  // `ringtune plot` recognises a saved sensitivity report and draws the same figure.
  const nlohmann::json s = SensitivityJson(Report() + " --threads 2");
  const std::string saved = dir + "-saved.json";
  WriteText(saved, s.dump());
  const auto p = RunRingtune("plot " + saved + " --out " + dir + "/figs");
  ASSERT_EQ(p.status, 0) << p.err;
  EXPECT_NE(p.out.find("sensitivity_tornado.png"), std::string::npos) << p.out;
  EXPECT_EQ(ReadAll(dir + "/figs/sensitivity_tornado.png").substr(1, 3), "PNG");
}

TEST(CliSensitivity, RefusesBadStepsPointsAndOutputs) {
  auto r = RunRingtune("sensitivity " + Report() + " --step 1.5");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--step: 1.5 is not a relative step in (0, 1)"), std::string::npos) << r.err;
  r = RunRingtune("sensitivity " + Report() + " --step 0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--step: 0 is not"), std::string::npos) << r.err;
  r = RunRingtune("sensitivity " + Report() + " --point 99999");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("99999"), std::string::npos) << r.err;
  r = RunRingtune("sensitivity " + Report() + " --json " + Report());
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.out, "");
  r = RunRingtune("sensitivity " + Report() + " --family damped");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--family damped: this is a Pareto report"),
            std::string::npos) << r.err;
}

// A compare report's family: its knee under the family's config (the gradient family fixes
// mu2 at 0 and searches the cap), its values those the compare report holds, bit for bit.
TEST(CliSensitivity, AFamilyOfACompareReportIsCheckedUnderItsOwnConfig) {
  const std::string compare = ScratchDir("sens-compare") + "/c.json";
  const auto c = RunRingtune("compare " + kConfig + " --budget 20 --threads 2 --out " + compare);
  ASSERT_EQ(c.status, 0) << c.err;
  const nlohmann::json report = ReadJson(compare);
  for (const auto& family : report.at("families")) {
    const std::string name = family.at("name").get<std::string>();
    ASSERT_FALSE(family.at("knee").is_null()) << name;
    const nlohmann::json s = SensitivityJson(compare + " --family " + name + " --threads 2");
    EXPECT_EQ(s.at("point").at("gains"), family.at("knee").at("gains")) << name;
    EXPECT_EQ(s.at("values"), family.at("knee").at("objectives")) << name;
    EXPECT_EQ(s.at("settled"), family.at("knee").at("settled")) << name;
    EXPECT_NE(s.at("point").at("label").get<std::string>().find("of family " + name),
              std::string::npos);
    std::vector<std::string> names;
    for (const auto& g : s.at("gains")) names.push_back(g.at("name").get<std::string>());
    if (name == "gradient") {
      EXPECT_EQ(names, (std::vector<std::string>{"mu1", "k", "k2", "k3", "vref_max"}));
    } else {
      EXPECT_EQ(names, (std::vector<std::string>{"mu1", "mu2", "k", "k2", "k3"}));
    }
    const VerifyRun v = Verify(compare + " --family " + name + " --scenarios 4 --seed 3");
    ASSERT_TRUE(v.status == 0 || v.status == 1) << v.err;
    EXPECT_EQ(v.json.at("point").at("gains"), family.at("knee").at("gains"));
  }
  auto r = RunRingtune("sensitivity " + compare);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("a compare report (families gradient, damped); choose one with "
                       "--family NAME"),
            std::string::npos) << r.err;
  r = RunRingtune("verify " + compare + " --family nope --scenarios 4 --seed 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--family nope: not a family of this compare report (gradient, damped)"),
            std::string::npos) << r.err;
}

// The knee against a weak baseline (no sliding term, a low linear gain): it settles at least
// its report's share of the fresh scenarios and beats that baseline on every objective.
TEST(CliVerify, TheKneeHoldsOnAFreshBatchAndTheVerdictIsTheExitStatus) {
  const nlohmann::json weak = {{"mu1", 1}, {"mu2", 0}, {"k", 5}, {"k2", 0.5}, {"k3", 0}};
  const std::string edited = EditedReport("weakbase", [&](nlohmann::json* c) {
    (*c)["tuner"]["baseline"] = weak;
  });
  const VerifyRun v = Verify(edited + " --scenarios 8 --seed 101 --threads 2");
  ASSERT_TRUE(v.status == 0 || v.status == 1) << v.err;
  const nlohmann::json& j = v.json;
  EXPECT_EQ(j.at("scenarios"), 8);
  EXPECT_EQ(j.at("scenario_names").at(0), "mc-s101-0");
  EXPECT_EQ(j.at("point").at("label"), "pareto[" + std::to_string(ReadJson(Report())
                                                                      .at("knee").at("index")
                                                                      .get<long>()) +
                                           "] (evaluation " +
                                           std::to_string(ReadJson(Report()).at("knee").at("id")
                                                              .get<long>()) + ", the knee)");
  // The verdict is the conjunction of the checks, and the exit status says it.
  const bool holds = j.at("checks").at("settles").get<bool>() &&
                     j.at("checks").at("dominates_baseline").get<bool>() &&
                     j.at("checks").at("constraints").get<bool>();
  EXPECT_EQ(j.at("holds").get<bool>(), holds);
  EXPECT_EQ(v.status, holds ? 0 : 1) << v.out;
  EXPECT_TRUE(holds) << v.out;
  EXPECT_NE(v.out.find("verify: the point holds on the fresh batch"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("worst scenario"), std::string::npos) << v.out;
  // The settled share: at least ceil(8 * settled / 6).
  const nlohmann::json report = ReadJson(Report());
  const long settled = report.at("knee").at("settled").get<long>();
  EXPECT_EQ(j.at("settled").at("required").get<long>(), (8 * settled + 5) / 6);
  // The values are evaluations of the knee and the baseline on that batch, as evaluate
  // computes them: the generators only, seed 101.
  const std::string fresh = kConfig +
                            " --set scenarios.include_base=false --set 'scenarios.explicit=[]'"
                            " --set scenarios.generators.0.count=8"
                            " --set scenarios.generators.0.seed=101";
  const std::vector<nlohmann::json> e =
      EvaluateLines(fresh, {report.at("knee").at("gains"), weak});
  ASSERT_EQ(e.size(), 2u);
  for (const auto& name : report.at("objectives")) {
    const std::string n = name.get<std::string>();
    const double p = e[0].at("aggregate").at(n).get<double>();
    const double b = e[1].at("aggregate").at(n).get<double>();
    EXPECT_EQ(j.at("comparison").at(n).at("point").get<double>(), p) << n;
    EXPECT_EQ(j.at("comparison").at(n).at("baseline").get<double>(), b) << n;
    EXPECT_EQ(j.at("comparison").at(n).at("better").get<bool>(), p < b) << n;
  }
  EXPECT_EQ(j.at("settled").at("point").get<long>(), e[0].at("settled").get<long>());
  EXPECT_EQ(j.at("settled").at("baseline").get<long>(), e[1].at("settled").get<long>());
  // The worst scenario of each objective is the largest of the point's per-scenario values.
  const std::string per = ScratchDir("verify-per") + "/e.json";
  const std::string knee_gains = report.at("knee").at("gains").dump();
  const auto ev = RunRingtune("evaluate " + fresh + " --threads 2 --gains '" + knee_gains +
                              "' --json " + per);
  ASSERT_EQ(ev.status, 0) << ev.err;
  const nlohmann::json pe = ReadJson(per);
  for (const auto& name : report.at("objectives")) {
    const std::string n = name.get<std::string>();
    size_t worst = 0;
    for (size_t i = 0; i < pe.at("per_scenario").size(); ++i) {
      if (pe.at("per_scenario").at(i).at(n).get<double>() >
          pe.at("per_scenario").at(worst).at(n).get<double>()) {
        worst = i;
      }
    }
    EXPECT_EQ(j.at("worst").at(n).at("scenario").get<size_t>(), worst) << n;
    EXPECT_EQ(j.at("worst").at(n).at("value"), pe.at("per_scenario").at(worst).at(n)) << n;
  }
  // The same bytes at one thread.
  const VerifyRun one = Verify(edited + " --scenarios 8 --seed 101 --threads 1");
  EXPECT_EQ(one.json, j);
  EXPECT_EQ(one.out, v.out);
  // With the report's own baseline (the paper's gains) this knee does not dominate: exit 1.
  const VerifyRun paper = Verify(Report() + " --scenarios 8 --seed 101 --threads 2");
  EXPECT_EQ(paper.status, paper.json.at("holds").get<bool>() ? 0 : 1);
}

TEST(CliVerify, AFreshSeedDrawsOtherScenariosThanTheTuningBatch) {
  // ci_sanity's generator draws with seed 7: verify --seed 7 with its 4 scenarios is the tuning
  // batch's generated part; another seed gives other values.
  const VerifyRun same = Verify(Report() + " --scenarios 4 --seed 7 --threads 2");
  const VerifyRun other = Verify(Report() + " --scenarios 4 --seed 8 --threads 2");
  ASSERT_FALSE(same.json.is_null()) << same.err;
  ASSERT_FALSE(other.json.is_null()) << other.err;
  const nlohmann::json report = ReadJson(Report());
  const std::vector<nlohmann::json> e = EvaluateLines(
      kConfig + " --set scenarios.include_base=false --set 'scenarios.explicit=[]'",
      {report.at("knee").at("gains")});
  ASSERT_EQ(e.size(), 1u);
  const double tuned = e[0].at("aggregate").at("settling_time").get<double>();
  EXPECT_EQ(same.json.at("comparison").at("settling_time").at("point").get<double>(), tuned);
  EXPECT_NE(other.json.at("comparison").at("settling_time").at("point").get<double>(), tuned);
}

TEST(CliVerify, APointThatFailsExitsOne) {
  // The baseline never dominates itself.
  VerifyRun v = Verify(Report() + " --point baseline --scenarios 4 --seed 3 --threads 2");
  EXPECT_EQ(v.status, 1) << v.err;
  EXPECT_FALSE(v.json.at("checks").at("dominates_baseline").get<bool>());
  EXPECT_FALSE(v.json.at("holds").get<bool>());
  EXPECT_NE(v.out.find("dominates the baseline: NO"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("does NOT hold"), std::string::npos) << v.out;
  // An impossible constraint.
  const std::string edited = EditedReport("impossible", [](nlohmann::json* c) {
    (*c)["tuner"]["constraints"] =
        nlohmann::json::array({{{"metric", "settling_time"}, {"max", 0.001}}});
  });
  v = Verify(edited + " --scenarios 4 --seed 3 --threads 2");
  EXPECT_EQ(v.status, 1) << v.err;
  EXPECT_FALSE(v.json.at("checks").at("constraints").get<bool>());
  EXPECT_EQ(v.json.at("constraints").at(0).at("rule"), "settling_time <= 0.001");
  EXPECT_NE(v.out.find("constraint settling_time <= 0.001: CROSSED"), std::string::npos) << v.out;
}

TEST(CliVerify, RefusesBadInputWithClearErrors) {
  auto r = RunRingtune("verify " + Report() + " --seed 3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--scenarios"), std::string::npos) << r.err;
  r = RunRingtune("verify " + Report() + " --scenarios 4");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
  for (const char* n : {"0", "-3"}) {
    r = RunRingtune("verify " + Report() + " --seed 3 --scenarios " + n);
    EXPECT_EQ(r.status, 2) << n;
    EXPECT_NE(r.err.find(std::string("--scenarios: ") + n + " is not in [1, 100000]"),
              std::string::npos) << r.err;
  }
  r = RunRingtune("verify " + Report() + " --seed -1 --scenarios 4");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--seed: -1 is not in [0, "), std::string::npos) << r.err;
  r = RunRingtune("verify " + Report() + " --point 99999 --seed 3 --scenarios 4");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("99999"), std::string::npos) << r.err;
  const std::string no_generators = EditedReport("nogen", [](nlohmann::json* c) {
    (*c)["scenarios"]["generators"] = nlohmann::json::array();
  });
  r = RunRingtune("verify " + no_generators + " --seed 3 --scenarios 4");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("scenarios.generators: the config has no scenario generator"),
            std::string::npos) << r.err;
}

}  // namespace
