// `ringtune plot` as a user runs it: the PNGs for each input kind, and the errors.
//
// The PNG tests need python3 with matplotlib (CI installs python3-matplotlib through
// .ci/deps.sh); they are skipped where no interpreter the tool would try can import it. The
// error tests need no python: they fail before it runs, or use a stand-in interpreter.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_util.h"

namespace {

using ringtune_test::ReadAll;
using ringtune_test::RunRingtune;
using ringtune_test::ScratchDir;
using ringtune_test::WriteText;

/// Sets an environment variable for the scope (the CLI tests run the binary via system()).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    const char* old = std::getenv(name);
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_, old_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  bool had_ = false;
  std::string old_;
};

/// True if one of the interpreters `ringtune plot` tries can import matplotlib.
bool MatplotlibAvailable() {
  static const bool available = [] {
    std::vector<std::string> candidates;
    const char* env = std::getenv("RINGTUNE_PYTHON");
    if (env != nullptr && *env != '\0') {
      candidates.push_back(env);
    } else {
      candidates = {"python3", "/usr/bin/python3"};
    }
    for (const std::string& py : candidates) {
      const std::string cmd = py + " -c 'import matplotlib' >/dev/null 2>&1";
      if (std::system(cmd.c_str()) == 0) return true;
    }
    return false;
  }();
  return available;
}

#define SKIP_WITHOUT_MATPLOTLIB()                                                           \
  if (!MatplotlibAvailable()) GTEST_SKIP() << "python3 with matplotlib is not installed " \
                                              "(apt-get install python3-matplotlib)"

bool Exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

/// Checks that `path` is a non-empty PNG of width x height pixels (from its IHDR chunk).
void ExpectPng(const std::string& path, uint32_t width, uint32_t height) {
  SCOPED_TRACE(path);
  const std::string data = ReadAll(path);
  ASSERT_GT(data.size(), 1000u) << "missing or nearly empty";
  ASSERT_EQ(data.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  ASSERT_EQ(data.substr(12, 4), "IHDR");
  auto be32 = [&data](size_t at) {
    uint32_t v = 0;
    for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(data[at + i]);
    return v;
  };
  EXPECT_EQ(be32(16), width);
  EXPECT_EQ(be32(20), height);
  EXPECT_LT(data.size(), 400000u);  // line plots at 100 dpi stay small
}

/// A short simulate CSV of a builtin config (T = 10 s, every 10th step).
std::string MakeCsv(const std::string& dir, const std::string& config) {
  const std::string path = dir + "/" + config + ".csv";
  const auto r = RunRingtune("simulate builtin:" + config + " --set sim.T=10 --every 10 --csv " +
                             path);
  EXPECT_EQ(r.status, 0) << r.err;
  return path;
}

TEST(CliPlot, SimulateCsvGivesFigures3To5) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-csv");
  const std::string csv = MakeCsv(dir, "paper_case2_damped");
  const std::string out = dir + "/figs/nested";  // created, parents too
  const auto r = RunRingtune("plot " + csv + " --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(out + "/fig3_paths.png", 1200, 600);
  ExpectPng(out + "/fig4_sqrt_f.png", 800, 600);
  ExpectPng(out + "/fig5_xi_s_u.png", 800, 900);
  EXPECT_NE(r.out.find("wrote " + out + "/fig3_paths.png (1200x600 px)"), std::string::npos)
      << r.out;
}

TEST(CliPlot, TwoCsvsAreOverlaidWithOneColumnEachInFigure5) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-two");
  const std::string c1 = MakeCsv(dir, "paper_case1_gradient");
  const std::string c2 = MakeCsv(dir, "paper_case2_damped");
  const auto r = RunRingtune("plot " + c1 + " " + c2 + " --out " + dir + "/figs");
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/figs/fig3_paths.png", 1200, 600);
  ExpectPng(dir + "/figs/fig4_sqrt_f.png", 800, 600);
  ExpectPng(dir + "/figs/fig5_xi_s_u.png", 1200, 900);  // 400 (N + 1) px wide
}

TEST(CliPlot, LeaderRingFrameAndSturnCsvPlot) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-leader");
  const std::string csv = dir + "/sturn_leader.csv";
  auto r = RunRingtune("simulate builtin:paper_sturn --set sim.T=10 --set ring.frame=leader "
                       "--every 10 --csv " + csv);
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunRingtune("plot " + csv + " --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/fig3_paths.png", 1200, 600);
}

TEST(CliPlot, TuneReportGivesParetoPairs) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-pareto");
  auto r = RunRingtune("tune builtin:paper_tune --budget 30 --set sim.T=10 "
                       "--set scenarios.generators.0.count=2 --out " + dir + "/report.json");
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunRingtune("plot " + dir + "/report.json --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/pareto_pairs.png", 1200, 800);
}

// A report with two objectives and no knee (a tune report edited so, still valid against
// pareto.schema.json: the script validates its input against the schema).
TEST(CliPlot, HandMadeParetoReportWithTwoObjectivesAndNoKnee) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-pareto2");
  auto r = RunRingtune("tune builtin:paper_tune --budget 12 --threads 2 --set sim.T=10 "
                       "--set scenarios.generators.0.count=2 "
                       "--set 'tuner.objectives=[\"settling_time\", \"f2_oscillation_energy\"]' "
                       "--out " + dir + "/t.json");
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(ReadAll(dir + "/t.json"));
  ASSERT_EQ(j.at("objectives").size(), 2u);
  j["knee"] = nullptr;
  WriteText(dir + "/r.json", j.dump(2));
  r = RunRingtune("plot " + dir + "/r.json --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/pareto_pairs.png", 1200, 800);
}

// The keys read from a compare report: schema, objectives, config.name (optional),
// families[].name, families[].pareto[].objectives, families[].baseline.objectives,
// families[].knee.objectives. The report is the repository's paper_tune comparison.
TEST(CliPlot, CompareReportGivesBothFrontsOnTheSameAxes) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-compare");
  WriteText(dir + "/c.json", ReadAll(std::string(RINGTUNE_SOURCE_DIR) +
                                     "/results/paper_tune-compare.json"));
  const auto r = RunRingtune("plot " + dir + "/c.json --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/compare_fronts.png", 1200, 800);
}

/// The interpreter `ringtune plot` would use that has matplotlib ("" if none).
std::string MatplotlibPython() {
  for (const std::string py : {"python3", "/usr/bin/python3"}) {
    const std::string cmd = py + " -c 'import matplotlib' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return "";
}

// The compare figure of the repository's three-family comparison (zeros among saturation
// durations and f2 energies, values over 5 decades): no axis has a tick below 0 or tick
// labels over each other, and the legend covers no axes, tick labels or axis labels.
TEST(CliPlot, CompareFiguresTicksAreNonNegativeAndItsLegendCoversNoAxes) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string py = MatplotlibPython();
  if (py.empty()) GTEST_SKIP() << "no python3 with matplotlib on PATH";
  const std::string dir = ScratchDir("plot-compare-axes");
  const std::string src = RINGTUNE_SOURCE_DIR;
  WriteText(dir + "/check.py",
            "import sys\n"
            "sys.path.insert(0, '" + src + "/tuner/cli/plot')\n"
            "import matplotlib\n"
            "matplotlib.use('Agg')\n"
            "import ringtune_plot as p\n"
            "figs = []\n"
            "p.save = lambda fig, out_dir, name: figs.append(fig)\n"
            "import json\n"
            "# The report as it is, and with saturation_duration 0 everywhere: matplotlib's own\n"
            "# margins put ticks at -0.04 and -0.02 on an axis of zeros.\n"
            "report = json.load(open('" + src + "/results/paper_tune-compare-ff.json'))\n"
            "def zero(v):\n"
            "    if isinstance(v, dict):\n"
            "        for key in v:\n"
            "            if key == 'saturation_duration' and isinstance(v[key], float):\n"
            "                v[key] = 0.0\n"
            "            else:\n"
            "                zero(v[key])\n"
            "    elif isinstance(v, list):\n"
            "        for x in v:\n"
            "            zero(x)\n"
            "zero(report)\n"
            "json.dump(report, open('" + dir + "/zeros.json', 'w'))\n"
            "p.plot_compare('" + src + "/results/paper_tune-compare-ff.json', '" + dir + "')\n"
            "p.plot_compare('" + dir + "/zeros.json', '" + dir + "')\n"
            "bad = []\n"
            "for k, fig in enumerate(figs):\n"
            "    fig.canvas.draw()\n"
            "    r = fig.canvas.get_renderer()\n"
            "    legend = fig.legends[0].get_window_extent(r)\n"
            "    for ax in fig.axes:\n"
            "        if not ax.axison:\n"
            "            continue\n"
            "        for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):\n"
            "            if any(lo <= t <= hi and t < 0 for t in axis.get_ticklocs()):\n"
            "                bad.append('figure %d: a tick below 0 on %s' % (k, axis.get_label_text()))\n"
            "            if k == 0:\n"
            "                boxes = [t.get_window_extent(r) for t in axis.get_ticklabels()\n"
            "                         if t.get_visible() and t.get_text()]\n"
            "                if any(a.overlaps(b) for i, a in enumerate(boxes) for b in boxes[i + 1:]):\n"
            "                    bad.append('tick labels overlap on ' + axis.get_label_text())\n"
            "        if ax.get_tightbbox(r).overlaps(legend):\n"
            "            bad.append('figure %d: the legend covers %s' % (k, ax.get_xlabel()))\n"
            "if len(figs) != 2:\n"
            "    bad.append('%d figures drawn, expected 2' % len(figs))\n"
            "print('\\n'.join(bad))\n"
            "sys.exit(1 if bad else 0)\n");
  const std::string cmd = py + " " + dir + "/check.py >" + dir + "/out 2>&1";
  const int raw = std::system(cmd.c_str());
  EXPECT_TRUE(raw != -1 && WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << ReadAll(dir + "/out");
}

TEST(CliPlot, SimulateJsonGivesTheMetricsFigure) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-simjson");
  auto r = RunRingtune("simulate --set sim.T=5 --json " + dir + "/m.json");
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunRingtune("plot " + dir + "/m.json --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/simulate_metrics.png", 800, 600);
  EXPECT_NE(r.out.find("a simulate JSON holds no time series; for fig3-fig5 pass the --csv file"),
            std::string::npos)
      << r.out;
}

TEST(CliPlot, InputsThatAreNoneOfTheKindsExitTwo) {
  const std::string dir = ScratchDir("plot-bad");
  const std::string out = dir + "/out";
  const std::string prefix = "ringtune: plot: '";
  const std::string kinds = "' is not a simulate CSV, a Pareto report or a compare report (";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"notes.txt", "neither JSON nor a CSV with the simulate --csv header"},
      {"other.json", "its \"schema\" is \"ringtune.other/9\""},
      {"noschema.json", "a JSON without a \"schema\" string"},
      {"broken.json", "not valid JSON"},
      {"empty.csv", "the file is empty"},
      {"wrong.csv", "neither JSON nor a CSV with the simulate --csv header"},
  };
  WriteText(dir + "/notes.txt", "some notes\nnot a plot input\n");
  WriteText(dir + "/other.json", R"({"schema": "ringtune.other/9"})");
  WriteText(dir + "/noschema.json", R"({"objectives": []})");
  WriteText(dir + "/broken.json", R"({"schema": "ringtune.pareto/1",)");
  WriteText(dir + "/empty.csv", "");
  WriteText(dir + "/wrong.csv", "t,x,y\n0,1,2\n");
  for (const auto& [file, why] : cases) {
    const std::string path = dir + "/" + file;
    const auto r = RunRingtune("plot " + path + " --out " + out);
    EXPECT_EQ(r.status, 2) << file;
    EXPECT_EQ(r.err, prefix + path + kinds + why + ")\n");
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  EXPECT_FALSE(Exists(out));  // nothing written on a usage error
}

TEST(CliPlot, MissingAndMalformedInputsExitTwoNamingTheFile) {
  const std::string dir = ScratchDir("plot-missing");
  const std::string out = dir + "/out";
  auto r = RunRingtune("plot " + dir + "/missing.csv --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: plot: cannot read INPUT '" + dir +
                       "/missing.csv': No such file or directory\n");

  WriteText(dir + "/header.csv",
            "t,pl_x,pl_y,pl_z,pf_x,pf_y,pf_z,vf_x,vf_y,vf_z,q_x,q_y,q_z,f1,f2,ring_error,"
            "vref_x,vref_y,vref_z,s_x,s_y,s_z,xi_x,xi_y,xi_z,ud_x,ud_y,ud_z,u_x,u_y,u_z\n");
  r = RunRingtune("plot " + dir + "/header.csv --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: plot: '" + dir + "/header.csv' is a simulate CSV with no rows\n");

  WriteText(dir + "/p.json", R"({"schema": "ringtune.pareto/1", "objectives": ["overshoot"]})");
  r = RunRingtune("plot " + dir + "/p.json --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: plot: '" + dir +
                       "/p.json' is a Pareto report without a non-empty \"pareto\"\n");

  WriteText(dir + "/c.json", R"({"schema": "ringtune.compare/1", "families": []})");
  r = RunRingtune("plot " + dir + "/c.json --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: plot: '" + dir +
                       "/c.json' is a compare report without a non-empty \"families\"\n");

  // Several inputs must all be CSVs.
  const std::string csv = dir + "/a.csv";
  WriteText(csv, ReadAll(dir + "/header.csv") + "0" + std::string(30, ',') + "\n");
  WriteText(dir + "/m.json", R"({"schema": "ringtune.simulate/1"})");
  r = RunRingtune("plot " + csv + " " + dir + "/m.json --out " + out);
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "ringtune: plot: several INPUTs are overlaid only if they are all simulate "
                   "CSVs; '" + dir + "/m.json' is a simulate JSON\n");

  r = RunRingtune("plot " + csv);  // --out is required
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--out is required"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(out));
}

TEST(CliPlot, MissingPythonOrMatplotlibExitsOneSayingWhatToInstall) {
  const std::string dir = ScratchDir("plot-nopy");
  const std::string csv = MakeCsv(dir, "paper_case2_damped");
  {
    ScopedEnv py("RINGTUNE_PYTHON", dir + "/no-such-python");
    const auto r = RunRingtune("plot " + csv + " --out " + dir + "/out");
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err, "ringtune: plot: python3 not found (tried " + dir +
                         "/no-such-python); install python3 and matplotlib (Debian: apt-get "
                         "install python3 python3-matplotlib), or set RINGTUNE_PYTHON\n");
  }
  {
    // A stand-in interpreter that behaves like the script when matplotlib cannot be imported.
    const std::string fake = dir + "/python-without-matplotlib";
    WriteText(fake, "#!/bin/sh\necho \"No module named 'matplotlib'\" >&2\nexit 3\n");
    ASSERT_EQ(chmod(fake.c_str(), 0755), 0);
    ScopedEnv py("RINGTUNE_PYTHON", fake);
    const auto r = RunRingtune("plot " + csv + " --out " + dir + "/out");
    EXPECT_EQ(r.status, 1);
    EXPECT_EQ(r.err, "ringtune: plot: matplotlib cannot be imported by " + fake +
                         " (No module named 'matplotlib'); install it (Debian: apt-get install "
                         "python3-matplotlib), or set RINGTUNE_PYTHON to a python3 that has it\n");
  }
}

TEST(CliPlot, TheScriptGetsKindOutUnitsAndInputsAndItsFailureIsPropagated) {
  const std::string dir = ScratchDir("plot-script");
  const std::string csv = MakeCsv(dir, "paper_case2_damped");
  // /bin/sh as the interpreter and a shell script as the plotting script: no python needed.
  const std::string script = dir + "/fake_plot.sh";
  WriteText(script, "printf '%s\\n' \"$@\" > " + dir + "/args.txt\n"
                    "echo 'boom: cannot draw' >&2\nexit 4\n");
  ScopedEnv py("RINGTUNE_PYTHON", "/bin/sh");
  ScopedEnv sc("RINGTUNE_PLOT_SCRIPT", script);
  const auto r = RunRingtune("plot " + csv + " " + csv + " --out " + dir + "/out");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "ringtune: plot: the plotting script failed (exit status 4):\n"
                   "boom: cannot draw\n");
  const std::string args = ReadAll(dir + "/args.txt");
  EXPECT_EQ(args.substr(0, args.find("--unit")), "csv\n--out\n" + dir + "/out\n");
  EXPECT_NE(args.find("--unit\nsettling_time=s\n"), std::string::npos) << args;
  EXPECT_NE(args.find("--unit\nf2_oscillation_energy=m^4 s\n"), std::string::npos) << args;
  EXPECT_NE(args.find("--unit\ncontrol_effort=m^2/s^3\n"), std::string::npos) << args;
  EXPECT_EQ(args.substr(args.find("--\n")), "--\n" + csv + "\n" + csv + "\n");
  EXPECT_TRUE(Exists(dir + "/out"));  // DIR is created before the script runs
}

TEST(CliPlot, AMissingScriptOverrideExitsOne) {
  const std::string dir = ScratchDir("plot-noscript");
  const std::string csv = MakeCsv(dir, "paper_case2_damped");
  ScopedEnv sc("RINGTUNE_PLOT_SCRIPT", dir + "/nope.py");
  const auto r = RunRingtune("plot " + csv + " --out " + dir + "/out");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "ringtune: plot: RINGTUNE_PLOT_SCRIPT='" + dir + "/nope.py' is not a file\n");
}

}  // namespace

namespace {

// The figures issue 12 added: parallel coordinates of a front, the ring error of a simulate
// CSV with its settling band, and per-scenario bars of an evaluate report.
TEST(CliPlot, TuneReportAlsoGivesParallelCoordinates) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-par");
  auto r = RunRingtune("tune builtin:ci_sanity --budget 12 --threads 2 --set sim.T=10 --out " +
                       dir + "/report.json");
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunRingtune("plot " + dir + "/report.json --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/pareto_pairs.png", 1200, 800);
  ExpectPng(dir + "/pareto_parallel.png", 1200, 600);
  EXPECT_NE(r.out.find("wrote " + dir + "/pareto_parallel.png (1200x600 px)"), std::string::npos)
      << r.out;
}

TEST(CliPlot, SimulateCsvAlsoGivesTheRingErrorWithItsSettlingBand) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-err");
  const std::string csv = MakeCsv(dir, "paper_case2_damped");
  const auto r = RunRingtune("plot " + csv + " --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/ring_error.png", 800, 500);
}

TEST(CliPlot, EvaluateJsonGivesPerScenarioBars) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-eval");
  auto r = RunRingtune("evaluate builtin:ci_sanity --set sim.T=10 --gains mu1=5 --threads 2 --json " +
                       dir + "/e.json");
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunRingtune("plot " + dir + "/e.json --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/evaluate_scenarios.png", 1200, 800);
  WriteText(dir + "/empty.json", R"({"schema": "ringtune.evaluate/1", "per_scenario": []})");
  r = RunRingtune("plot " + dir + "/empty.json --out " + dir);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("is an evaluate report without a non-empty \"per_scenario\""), std::string::npos)
      << r.err;
}

}  // namespace

namespace {

// hv_history.png from the report's journal: its last value is the report's hypervolume,
// recomputed independently (Python, from the journal's aggregates) to 1e-12.
TEST(CliPlot, HypervolumeHistoryFromTheJournalEndsAtTheReportsValue) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-hv");
  auto r = RunRingtune("tune builtin:paper_tune --budget 30 --threads 2 --set sim.T=10 "
                       "--set scenarios.generators.0.count=2 --out " + dir + "/report.json");
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunRingtune("plot " + dir + "/report.json --out " + dir + "/figs");
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/figs/hv_history.png", 900, 500);
  const std::string key = "hv_history: final hypervolume ";
  const size_t at = r.out.find(key);
  ASSERT_NE(at, std::string::npos) << r.out;
  const double drawn = std::strtod(r.out.c_str() + at + key.size(), nullptr);
  const double reported = nlohmann::json::parse(ReadAll(dir + "/report.json"))
                              .at("hypervolume").at("value").get<double>();
  ASSERT_GT(reported, 0.0);
  EXPECT_NEAR(drawn, reported, 1e-12 * reported);
  // Without a journal next to the report there is no history figure.
  const std::string copy = dir + "/copy.json";
  WriteText(copy, ReadAll(dir + "/report.json"));
  r = RunRingtune("plot " + copy + " --out " + dir + "/figs2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(Exists(dir + "/figs2/hv_history.png"));
  ExpectPng(dir + "/figs2/pareto_parallel.png", 1200, 600);
}

}  // namespace

namespace {

/// Starts `ringtune plot CSV --out DIR` with a stand-in script that records its pid and spins
/// (as a plot of a huge input would), sends `sig` to ringtune once the script runs, and checks
/// that ringtune ends by that signal after its script has ended: no script outlives it.
void SignalEndsThePlotAndItsScript(int sig) {
  const std::string dir = ScratchDir(std::string("plot-signal-") + std::to_string(sig));
  const std::string csv = MakeCsv(dir, "paper_case2_damped");
  const std::string script = dir + "/spin.sh";
  const std::string pidfile = dir + "/script.pid";
  WriteText(script, "echo $$ > " + pidfile + ".tmp && mv " + pidfile + ".tmp " + pidfile +
                        "\nwhile :; do :; done\n");
  ScopedEnv py("RINGTUNE_PYTHON", "/bin/sh");
  ScopedEnv sc("RINGTUNE_PLOT_SCRIPT", script);
  const std::string out = dir + "/out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(RINGTUNE_BIN, RINGTUNE_BIN, "plot", csv.c_str(), "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  long script_pid = 0;
  for (int i = 0; i < 600 && script_pid == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    std::ifstream in(pidfile);
    in >> script_pid;
  }
  ASSERT_GT(script_pid, 0) << "the script did not start";
  ASSERT_EQ(::kill(pid, sig), 0);
  int st = 0;
  pid_t done = 0;
  const auto start = std::chrono::steady_clock::now();
  while ((done = waitpid(pid, &st, WNOHANG)) == 0 &&
         std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (done == 0) {
    ::kill(pid, SIGKILL);
    waitpid(pid, &st, 0);
  }
  const bool script_alive = ::kill(static_cast<pid_t>(script_pid), 0) == 0;
  if (script_alive) ::kill(static_cast<pid_t>(script_pid), SIGKILL);
  ASSERT_EQ(done, pid) << "ringtune plot did not end after signal " << sig;
  EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == sig) << "status " << st;
  EXPECT_FALSE(script_alive) << "the plotting script outlived ringtune";
}

TEST(CliPlot, SigtermEndsThePlotAndItsScript) { SignalEndsThePlotAndItsScript(SIGTERM); }
TEST(CliPlot, SigintEndsThePlotAndItsScript) { SignalEndsThePlotAndItsScript(SIGINT); }

/// The script's progress lines ("progress: ...") are shown by ringtune as they come, each as
/// "ringtune: plot: ...", and not repeated with its other stderr.
TEST(CliPlot, TheScriptsProgressLinesAreShownAsTheyCome) {
  const std::string dir = ScratchDir("plot-progress");
  const std::string csv = MakeCsv(dir, "paper_case2_damped");
  const std::string script = dir + "/progress.sh";
  WriteText(script, "echo 'progress: step 1/2' >&2\necho 'a warning' >&2\n"
                    "echo 'progress: step 2/2' >&2\nexit 4\n");
  ScopedEnv py("RINGTUNE_PYTHON", "/bin/sh");
  ScopedEnv sc("RINGTUNE_PLOT_SCRIPT", script);
  const auto r = RunRingtune("plot " + csv + " --out " + dir + "/out");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "ringtune: plot: step 1/2\nringtune: plot: step 2/2\n"
                   "ringtune: plot: the plotting script failed (exit status 4):\na warning\n");
}

/// A tune report (and its journal) grown to `evaluations` records: the journal's records are
/// the real ones, then copies of them with new ids. Every 4th copy is moved onto the sphere of
/// radius 0.9 in normalised objective space, so that the front grows to several hundred points
/// (as a long run's does); the report's counts follow.
void GrowReport(const std::string& report_path, long evaluations) {
  nlohmann::json report = nlohmann::json::parse(ReadAll(report_path));
  const std::string journal = ReadAll(report_path + ".journal");
  std::vector<std::string> lines;
  for (size_t at = 0, nl; (nl = journal.find('\n', at)) != std::string::npos; at = nl + 1) {
    lines.push_back(journal.substr(at, nl - at));
  }
  const std::vector<std::string> order = {
      "settling_time",         "overshoot",        "overshoot_axial", "overshoot_radial",
      "saturation_duration",   "f2_oscillation_energy", "final_ring_error", "control_effort",
      "peak_xi"};
  const nlohmann::json& names = report.at("objectives");
  const nlohmann::json& scales = report.at("hypervolume").at("normalization").at("scales");
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  const long real = static_cast<long>(lines.size()) - 1;
  std::string out = lines[0] + "\n";
  for (long id = 0; id < evaluations; ++id) {
    nlohmann::json rec = nlohmann::json::parse(lines[1 + id % real]);
    if (id >= real) {
      rec["id"] = id;
      rec["gains"]["mu1"] = 1000.0 + static_cast<double>(id);
      if (id % 4 == 0) {
        std::vector<double> u;
        double norm = 0.0;
        for (size_t k = 0; k < names.size(); ++k) {
          u.push_back(std::fabs(normal(rng)));
          norm += u.back() * u.back();
        }
        norm = std::sqrt(norm);
        for (size_t k = 0; k < names.size(); ++k) {
          const std::string name = names[k].get<std::string>();
          const size_t index = static_cast<size_t>(
              std::find(order.begin(), order.end(), name) - order.begin());
          rec["aggregate"][index] = 0.9 * u[k] / norm * scales.at(name).get<double>();
        }
      } else {
        const double f = 1.0 + 0.5 * std::sin(static_cast<double>(id) * 0.7);
        for (auto& v : rec["aggregate"]) v = v.get<double>() * f;
      }
    }
    out += rec.dump() + "\n";
  }
  WriteText(report_path + ".journal", out);
  report["evaluations"] = evaluations;
  report["runs"].back()["evaluations"] =
      report["runs"].back()["evaluations"].get<long>() + (evaluations - real);
  WriteText(report_path, report.dump(2) + "\n");
}

// A 3,000-evaluation report plots in seconds: the history's hypervolume is computed at a
// bounded number of points on an incrementally kept front, with progress on stderr.
TEST(CliPlot, HypervolumeHistoryOfThreeThousandEvaluationsIsQuick) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-hv-large");
  auto r = RunRingtune("tune builtin:ci_sanity --budget 40 --threads 2 --set sim.T=10 --out " +
                       dir + "/report.json");
  ASSERT_EQ(r.status, 0) << r.err;
  GrowReport(dir + "/report.json", 3000);
  const auto start = std::chrono::steady_clock::now();
  r = RunRingtune("plot " + dir + "/report.json --out " + dir + "/figs");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.status, 0) << r.err;
  ExpectPng(dir + "/figs/hv_history.png", 900, 500);
  EXPECT_LT(seconds, 60.0);
  EXPECT_NE(r.err.find("ringtune: plot: hv_history: 1/"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(3000 of 3000 evaluations"), std::string::npos) << r.err;
  size_t progress = 0;
  for (size_t at = 0; (at = r.err.find("ringtune: plot: hv_history: ", at)) != std::string::npos;
       ++at) {
    ++progress;
  }
  EXPECT_LE(progress, 42u) << r.err;  // 40 points, plus the runs' ends
  // The front is the size of a long run's (several hundred points).
  const size_t last = r.err.rfind("(3000 of 3000 evaluations, front ");
  ASSERT_NE(last, std::string::npos) << r.err;
  EXPECT_GT(std::atoi(r.err.c_str() + last + std::strlen("(3000 of 3000 evaluations, front ")),
            300);
}

// The history trusts a journal only if it belongs to the report.
TEST(CliPlot, HypervolumeHistoryRefusesAJournalOfAnotherReport) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-hv-other");
  auto r = RunRingtune("tune builtin:ci_sanity --budget 12 --threads 2 --set sim.T=10 --out " +
                       dir + "/a.json");
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunRingtune("tune builtin:ci_sanity --budget 12 --threads 2 --set sim.T=11 --out " +
                  dir + "/b.json");
  ASSERT_EQ(r.status, 0) << r.err;
  // b's journal beside a's report.
  WriteText(dir + "/a.json.journal", ReadAll(dir + "/b.json.journal"));
  r = RunRingtune("plot " + dir + "/a.json --out " + dir + "/figs");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(Exists(dir + "/figs/hv_history.png"));
  ExpectPng(dir + "/figs/pareto_pairs.png", 1200, 800);
  EXPECT_NE(r.err.find("ringtune_plot.py: warning: " + dir + "/a.json.journal does not belong "
                       "to " + dir + "/a.json (its header's config is not the report's); "
                       "hv_history.png is not drawn"),
            std::string::npos)
      << r.err;
  // A journal whose record was edited: the front point's gains are not its record's.
  r = RunRingtune("tune builtin:ci_sanity --budget 12 --threads 2 --set sim.T=10 --force --out " +
                  dir + "/a.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json a = nlohmann::json::parse(ReadAll(dir + "/a.json"));
  const long id = a.at("pareto").at(0).at("id").get<long>();
  std::string journal = ReadAll(dir + "/a.json.journal");
  // The record's line (its keys are written sorted: "id" follows "gains").
  const size_t at = journal.find("\"id\":" + std::to_string(id) + ",");
  ASSERT_NE(at, std::string::npos) << journal;
  const size_t mu1 = journal.find("\"mu1\":", journal.rfind('\n', at) + 1);
  ASSERT_LT(mu1, at);
  journal.insert(mu1 + 6, "1");
  WriteText(dir + "/a.json.journal", journal);
  r = RunRingtune("plot " + dir + "/a.json --out " + dir + "/figs2");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(Exists(dir + "/figs2/hv_history.png"));
  EXPECT_NE(r.err.find("has other gains than record " + std::to_string(id)), std::string::npos)
      << r.err;
}

// CSV rows holding nan or inf are left out, with a warning, before any figure is drawn.
TEST(CliPlot, CsvRowsWithNanOrInfAreLeftOutWithAWarning) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-nan");
  const std::string csv = MakeCsv(dir, "paper_case2_damped");
  std::string text = ReadAll(csv);
  const size_t header = text.find('\n') + 1;
  const std::string row = text.substr(header, text.find('\n', header) - header);
  // The row with field `i` (0-based) replaced by `value`.
  auto with = [&](size_t i, const std::string& value) {
    std::vector<std::string> fields;
    for (size_t at = 0, comma;; at = comma + 1) {
      comma = row.find(',', at);
      fields.push_back(row.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
      if (comma == std::string::npos) break;
    }
    fields[i] = value;
    std::string out;
    for (size_t k = 0; k < fields.size(); ++k) out += (k ? "," : "") + fields[k];
    return out + "\n";
  };
  const std::string nan_row = with(4, "nan");
  const std::string inf_row = with(14, "inf");
  WriteText(dir + "/bad.csv", text + nan_row + inf_row);
  auto r = RunRingtune("plot " + dir + "/bad.csv --out " + dir + "/figs");
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* png : {"fig3_paths.png", "fig4_sqrt_f.png", "fig5_xi_s_u.png",
                          "ring_error.png"}) {
    EXPECT_TRUE(Exists(dir + "/figs/" + png)) << png;
  }
  EXPECT_NE(r.err.find("ringtune_plot.py: warning: " + dir + "/bad.csv: 2 of "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("rows hold nan or inf"), std::string::npos) << r.err;
  // Every row non-finite: refused, and no figure is written.
  std::string all_bad = text.substr(0, header);
  for (int i = 0; i < 3; ++i) all_bad += inf_row;
  WriteText(dir + "/allbad.csv", all_bad);
  r = RunRingtune("plot " + dir + "/allbad.csv --out " + dir + "/figs3");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("every row holds nan or inf"), std::string::npos) << r.err;
  EXPECT_FALSE(Exists(dir + "/figs3/fig3_paths.png"));
}

// A tampered report is refused by its schema with one line naming the field: no traceback,
// exit 1, no figure.
TEST(CliPlot, TamperedReportsAreRefusedByTheirSchemaWithoutATraceback) {
  SKIP_WITHOUT_MATPLOTLIB();
  const std::string dir = ScratchDir("plot-tampered");
  auto r = RunRingtune("tune builtin:ci_sanity --budget 12 --threads 2 --set sim.T=10 --out " +
                       dir + "/t.json");
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json good = nlohmann::json::parse(ReadAll(dir + "/t.json"));
  struct Case {
    const char* name;
    std::function<void(nlohmann::json&)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"feasible", [](nlohmann::json& j) { j["pareto"][0]["feasible"] = "yes"; },
       "pareto[0].feasible: \"yes\" must be true or false (pareto.schema.json)"},
      {"gains", [](nlohmann::json& j) { j["pareto"][0]["gains"] = 7; },
       "pareto[0].gains: 7 must be an object (pareto.schema.json)"},
      {"runs", [](nlohmann::json& j) { j["runs"] = nlohmann::json::object(); },
       "runs: {} must be an array (pareto.schema.json)"},
      {"unknown", [](nlohmann::json& j) { j["pareto"][0]["extra"] = 1; },
       "pareto[0]: unknown key \"extra\" (not in pareto.schema.json)"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = good;
    c.edit(j);
    const std::string path = dir + "/" + c.name + ".json";
    WriteText(path, j.dump());
    const std::string out = dir + "/figs-" + c.name;
    r = RunRingtune("plot " + path + " --out " + out);
    EXPECT_EQ(r.status, 1) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find("ringtune_plot.py: " + path + ": " + c.message), std::string::npos)
        << c.name << ": " << r.err;
    EXPECT_EQ(r.err.find("Traceback"), std::string::npos) << r.err;
    EXPECT_FALSE(Exists(out + "/pareto_pairs.png")) << c.name;
  }
}

}  // namespace
