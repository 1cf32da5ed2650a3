// The optimiser drivers on analytic problems (no simulation): NLopt algorithms reach a known
// optimum, Ceres solves a linear least-squares problem, constraints are respected (natively and
// by penalty), the Chebyshev scalarisation spreads over a known Pareto front, the budget is
// never exceeded, and the journal replays a run exactly.
//
// The analytic problem (gains mu1, k2 searched, linear scale; mu2, k, k3 fixed):
//   settling_time(x) = (mu1 - 7)^2 + (k2 - 3)^2 + 1     minimum 1 at (7, 3)
//   saturation_duration(x) = mu1                         (for the constraint tests)
// The baseline (10, 2) scores 11, so the scalarised value is f/11 * (1 + rho).
#include <gtest/gtest.h>
#include <glog/logging.h>

#include <nlopt.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "ringtune/objectives/metrics.h"
#include "ringtune/config/errors.h"
#include "ringtune/eval/batch.h"
#include "ringtune/config/config.h"
#include "ringtune/tune/drivers.h"
#include "ringtune/tune/problem.h"
#include "ringtune/tune/tune.h"
#include "tune_analytic.h"
#include "scratch.h"

namespace ringtune {
namespace {

using ringtune_test::ScratchDir;


const ArchiveEntry& BestFeasible(const TuningProblem& p) {
  // A 1-objective archive holds the best feasible point first (feasible entries sort first).
  EXPECT_FALSE(p.archive().empty());
  return p.archive().entries().front();
}

// ---------------------------------------------------------------------------------------------
// Every NLopt algorithm reaches the optimum.

struct AlgoCase {
  const char* algorithm;
  long budget;
  double f_tol;  // on settling_time - 1 (= squared distance to the optimum)
  const char* extra;
};

// Tolerances. The local methods on a 2-D convex quadratic converge to ftol_rel 1e-6 / xtol_rel
// 1e-5 of the default settings, so f - 1 <= 1e-4 (|x - x*| <= 1e-2) is generous. DIRECT_L is
// deterministic but converges by cell subdivision (the optimum (7, 3) is not a cell centre of
// [1, 20] x [0.5, 10]): 1e-3. The stochastic global ones (CRS2, ISRES, ESCH, MLSL) get 2000 to
// 4000 evaluations and 1e-2 (|x - x*| <= 0.1, i.e. 0.5 % of the mu1 range); ESCH, a plain
// evolution strategy without local refinement, gets 5e-2.
const AlgoCase kAlgoCases[] = {
    {"GN_DIRECT_L", 2000, 1e-3, ""},
    {"GN_CRS2_LM", 2000, 1e-2, ""},
    {"GN_ISRES", 4000, 1e-2, ""},
    {"GN_ESCH", 4000, 5e-2, ""},
    {"GN_MLSL_LDS", 2000, 1e-2, ""},
    {"LN_BOBYQA", 300, 1e-4, ""},
    {"LN_SBPLX", 500, 1e-4, ""},
    {"LN_COBYLA", 500, 1e-4, ""},
    {"LN_NELDERMEAD", 500, 1e-4, ""},
};

class TunerDriversNlopt : public ::testing::TestWithParam<AlgoCase> {};

TEST_P(TunerDriversNlopt, ReachesTheKnownOptimum) {
  const AlgoCase& c = GetParam();
  const std::string local = std::string(c.algorithm) == "GN_MLSL_LDS"
                                ? R"(, "nlopt": {"algorithm": "GN_MLSL_LDS", "local_algorithm": "LN_NELDERMEAD"})"
                                : "";
  std::string json = TunerJson(c.algorithm, c.budget, "");
  if (!local.empty()) {
    // Replace the nlopt object with one that names the local optimiser.
    const std::string from = R"("nlopt": {"algorithm": "GN_MLSL_LDS"})";
    json.replace(json.find(from), from.size(),
                 R"("nlopt": {"algorithm": "GN_MLSL_LDS", "local_algorithm": "LN_NELDERMEAD"})");
  }
  const Config config = ParseConfig(json, "test", {"tuner.objectives=[\"settling_time\"]"});
  TuningProblem problem(config, Quadratic, 2, 1, nullptr);
  const std::vector<RunSummary> runs = RunNlopt(&problem, c.budget).runs;
  ASSERT_EQ(runs.size(), 1u);
  const RunSummary& r = runs[0];
  const ArchiveEntry& best = BestFeasible(problem);
  std::printf("[measured] %-14s best f = %.10g at mu1 = %.6f k2 = %.6f, %ld evaluations, %s\n",
              c.algorithm, best.f[0], best.x[0], best.x[3], problem.evaluations(),
              r.termination.c_str());
  EXPECT_LE(problem.evaluations(), c.budget);
  EXPECT_EQ(r.evaluations, problem.evaluations());
  EXPECT_GE(best.f[0], 1.0);
  EXPECT_LE(best.f[0] - 1.0, c.f_tol) << c.algorithm;
  EXPECT_NEAR(best.x[0], 7.0, std::sqrt(c.f_tol));
  EXPECT_NEAR(best.x[3], 3.0, std::sqrt(c.f_tol));
  // Fixed gains stay fixed.
  EXPECT_EQ(best.x[1], 2.0);
  EXPECT_EQ(best.x[2], 0.5);
  EXPECT_EQ(best.x[4], 1.0);
  // The run's best is the archive's best: scalarised value f/11*(1+rho).
  EXPECT_EQ(r.best_gains.mu1, best.x[0]);
  EXPECT_EQ(r.best_gains.k2, best.x[3]);
  EXPECT_NEAR(r.best_value, best.f[0] / 11.0 * (1.0 + config.tuner.scalarization.rho), 1e-12);
  EXPECT_EQ(problem.scales()[0], 11.0);
}

INSTANTIATE_TEST_SUITE_P(TunerDriversAlgorithms, TunerDriversNlopt, ::testing::ValuesIn(kAlgoCases),
                         [](const ::testing::TestParamInfo<AlgoCase>& info) {
                           return std::string(info.param.algorithm);
                         });

// ---------------------------------------------------------------------------------------------
// Ceres

TEST(TunerDriversCeres, ConvergesToTheLeastSquaresMinimum) {
  const Config config =
      ParseConfig(TunerJson("LN_BOBYQA", 200, ""), "test",
                  {"tuner.objectives=[\"settling_time\"]", "tuner.drivers=[\"ceres\"]"});
  long calls = 0, residual_calls = 0;
  TuningProblem problem(
      config,
      CountingQuadratic(&calls, &residual_calls),
      2, 1, nullptr);
  Gains start = problem.space().base();
  start.mu1 = 15.0;
  start.k2 = 8.0;
  const DriverResult result = RunCeres(&problem, start, 200);
  const RunSummary r = result.runs.at(0);
  const std::string stopped = StopReasonName(result.stop);
  std::printf("[measured] ceres best cost %.3g at mu1 = %.12g k2 = %.12g, %ld evaluations, %s\n",
              r.best_value, r.best_gains.mu1, r.best_gains.k2, r.evaluations,
              r.termination.c_str());
  EXPECT_EQ(std::string(DriverName(r.driver)), "ceres");
  EXPECT_EQ(stopped, "");
  EXPECT_NEAR(r.best_gains.mu1, 7.0, 1e-6);
  EXPECT_NEAR(r.best_gains.k2, 3.0, 1e-6);
  EXPECT_LT(r.best_value, 1e-12);
  EXPECT_LE(problem.evaluations(), 200);
  EXPECT_EQ(r.evaluations, problem.evaluations());
  EXPECT_EQ(residual_calls, problem.evaluations());  // every Ceres evaluation asks for residuals
  EXPECT_EQ(calls, problem.evaluations() + 1);       // + the baseline
  EXPECT_NEAR(BestFeasible(problem).f[0], 1.0, 1e-10);
  EXPECT_EQ(problem.budget(), config.tuner.budget);  // restored after the run
}

TEST(TunerDriversCeres, StopsAtItsBudget) {
  const Config config =
      ParseConfig(TunerJson("LN_BOBYQA", 200, ""), "test", {"tuner.objectives=[\"settling_time\"]"});
  // A nonlinear residual so that LM needs several iterations.
  TuningProblem problem(
      config,
      [](const Gains& g, bool want) {
        Evaluation e = Quadratic(g, want);
        if (want) e.residuals = {std::sin(g.mu1 - 7.0) + 0.1 * std::pow(g.mu1 - 7.0, 3),
                                 std::atan(g.k2 - 3.0) * 3.0};
        return e;
      },
      2, 1, nullptr);
  Gains start = problem.space().base();
  start.mu1 = 19.0;
  start.k2 = 9.5;
  const RunSummary r = RunCeres(&problem, start, 12).runs.at(0);
  EXPECT_LE(problem.evaluations(), 12);
  EXPECT_EQ(problem.budget(), 200);
}

// ---------------------------------------------------------------------------------------------
// Constraints: saturation_duration = mu1 <= 5 cuts off the optimum (7, 3); the constrained
// optimum is (5, 3) with settling_time 5.

class TunerDriversConstraint : public ::testing::TestWithParam<const char*> {};

TEST_P(TunerDriversConstraint, BestFeasiblePointSatisfiesTheBound) {
  const std::string algo = GetParam();
  const Config config = ParseConfig(
      TunerJson(algo, 600, R"(, "constraints": [{"metric": "saturation_duration", "max": 5}])"),
      "test", {"tuner.objectives=[\"settling_time\"]", "tuner.nlopt.ftol_rel=0",
               "tuner.nlopt.xtol_rel=1e-10", "tuner.nlopt.starts=4"});
  EXPECT_EQ(NloptHasNativeConstraints(algo), algo == "LN_COBYLA");
  TuningProblem problem(config, Quadratic, 2, 1, nullptr);
  EXPECT_FALSE(problem.baseline().feasible);  // mu1 = 10 > 5
  RunNlopt(&problem, 600);
  ASSERT_TRUE(problem.archive().has_feasible());
  const ArchiveEntry& best = BestFeasible(problem);
  std::printf("[measured] constrained %s: f = %.10g at mu1 = %.8f k2 = %.8f, %ld evaluations\n",
              algo.c_str(), best.f[0], best.x[0], best.x[3], problem.evaluations());
  EXPECT_TRUE(best.feasible);
  EXPECT_LE(best.x[0], 5.0);  // saturation_duration = mu1 <= 5
  // Near the constrained optimum (5, 3): f = 5 + (5 - mu1)^2 * ... within 1e-2.
  EXPECT_NEAR(best.x[0], 5.0, 1e-2);
  // COBYLA handles the constraint natively and converges onto (5, 3). BOBYQA sees the exact
  // penalty 100 * (mu1 - 5)/5, a kink along mu1 = 5 that its quadratic model cannot fit: from
  // the baseline alone it stalls on the boundary at k2 = 1.06 (f = 8.74, measured); with 4
  // starts the best reaches k2 = 3.08 (f = 5.007). Hence 0.1 on k2 for the penalty route.
  const double k2_tol = algo == "LN_COBYLA" ? 1e-2 : 0.1;
  EXPECT_NEAR(best.x[3], 3.0, k2_tol);
  EXPECT_NEAR(best.f[0], 5.0, k2_tol * k2_tol + 1e-2);
  // The 1-objective archive holds only that feasible point.
  EXPECT_EQ(problem.archive().size(), 1u);
}

INSTANTIATE_TEST_SUITE_P(TunerDriversNativeAndPenalty, TunerDriversConstraint,
                         ::testing::Values("LN_COBYLA", "LN_BOBYQA"));

// ---------------------------------------------------------------------------------------------
// Scalarisation on a known front: mu1 = x in [0.01, 1], k2 searched,
//   f1 = x,  f2 = 1 - sqrt(x) + (k2 - 3)^2.
// The Pareto set is k2 = 3; the front f2 = 1 - sqrt(f1), f1 in [0.01, 1] (convex).

Evaluation Front(const Gains& g, bool) {
  Evaluation e;
  e.aggregate.assign(kNumMetrics, 0.0);
  const double b = g.k2 - 3.0;
  e.aggregate[kSettling] = g.mu1;
  e.aggregate[kOvershoot] = 1.0 - std::sqrt(g.mu1) + b * b;
  return e;
}

class TunerDriversFront : public ::testing::TestWithParam<int> {};

TEST_P(TunerDriversFront, WeightVectorsSpreadOverTheFront) {
  const int h = GetParam();
  const long budget = 300L * (h + 1);
  const Config config = ParseConfig(
      TunerJson("LN_BOBYQA", budget, "", 0.01, 1.0,
                R"({"mu1": 0.5, "mu2": 2, "k": 0.5, "k2": 2, "k3": 1})"),
      "test",
      {"tuner.objectives=[\"settling_time\", \"overshoot\"]",
       "tuner.scalarization.divisions=" + std::to_string(h),
       // The lattice itself, not pulled to the centroid: its end weights reach the front's ends.
       "tuner.scalarization.centroid_pull=0"});
  TuningProblem problem(config, Front, 2, 1, nullptr);
  const std::vector<RunSummary> runs = RunNlopt(&problem, budget).runs;
  ASSERT_EQ(runs.size(), static_cast<size_t>(h + 1));
  EXPECT_LE(problem.evaluations(), budget);

  // Every archive point is on or above the front; the interior-weight runs' best points lie on
  // it (k2 = 3) within 1e-3 in f2: the Chebyshev max is not smooth where the weighted objectives
  // balance, so BOBYQA's quadratic model stalls there at f2 gaps of 2e-4 to 6e-4 (measured).
  for (const ArchiveEntry& e : problem.archive().entries()) {
    EXPECT_GE(e.f[1] - (1.0 - std::sqrt(e.f[0])), -1e-12);
  }
  std::vector<double> f1s;
  for (const RunSummary& r : runs) {
    ASSERT_EQ(r.weights.size(), 2u);
    if (r.weights[0] == 0.0 || r.weights[1] == 0.0) continue;
    const double gap = std::pow(r.best_gains.k2 - 3.0, 2);
    EXPECT_LT(gap, 1e-3) << "weights " << r.weights[0] << "," << r.weights[1] << " "
                         << r.termination << " " << r.evaluations;
    f1s.push_back(r.best_gains.mu1);
  }
  // Distinct weights give distinct, ordered front points: more weight on f1 -> smaller f1.
  for (size_t i = 1; i < f1s.size(); ++i) EXPECT_LT(f1s[i - 1], f1s[i]) << i;
  // The archive covers the front: points with gap < 1e-3 exist at both ends.
  double lo = 1.0, hi = 0.0;
  long on_front = 0;
  for (const ArchiveEntry& e : problem.archive().entries()) {
    if (e.f[1] - (1.0 - std::sqrt(e.f[0])) < 1e-3) {
      ++on_front;
      lo = std::min(lo, e.f[0]);
      hi = std::max(hi, e.f[0]);
    }
  }
  std::printf("[measured] front h=%d: %zu archive points, %ld within 1e-3, f1 in [%.4f, %.4f]\n",
              h, problem.archive().size(), on_front, lo, hi);
  EXPECT_GE(on_front, h - 1);
  if (h >= 2) {
    EXPECT_LT(lo, 0.5);
    EXPECT_GT(hi, 0.5);
  }
}

INSTANTIATE_TEST_SUITE_P(TunerDriversDivisions, TunerDriversFront, ::testing::Values(2, 4, 8));

// ---------------------------------------------------------------------------------------------
// Budget

TEST(TunerDriversBudget, EvaluationsNeverExceedTheBudget) {
  // Tolerances off: Nelder-Mead never converges on its own, so the budget stops it.
  const Config config = ParseConfig(TunerJson("LN_NELDERMEAD", 37, ""), "test",
                                    {"tuner.objectives=[\"settling_time\"]",
                                     "tuner.nlopt.ftol_rel=0", "tuner.nlopt.xtol_rel=0"});
  long calls = 0;
  TuningProblem problem(
      config,
      CountingQuadratic(&calls),
      2, 1, nullptr);
  const DriverResult result = RunNlopt(&problem, 1000);  // > tuner.budget
  const std::vector<RunSummary>& runs = result.runs;
  EXPECT_EQ(std::string(StopReasonName(result.stop)), "budget");
  ASSERT_FALSE(runs.empty());
  EXPECT_EQ(runs.back().termination, "budget");
  EXPECT_EQ(problem.evaluations(), 37);
  // The first NLopt point is the baseline's gains (nothing was evaluated before): the
  // simulation made when the problem was built serves it, so 37 evaluations are 37 calls.
  EXPECT_EQ(calls, 37);
  EXPECT_EQ(problem.remaining(), 0);
  EXPECT_THROW(problem.Evaluate(problem.space().base()), StopRequest);
  EXPECT_EQ(problem.evaluations(), 37);
}

TEST(TunerDriversBudget, MultiRunSharesStayWithinTheBudget) {
  const Config config = ParseConfig(
      TunerJson("LN_NELDERMEAD", 100, "", 0.01, 1.0,
                R"({"mu1": 0.5, "mu2": 2, "k": 0.5, "k2": 2, "k3": 1})"),
      "test",
      {"tuner.objectives=[\"settling_time\", \"overshoot\"]", "tuner.scalarization.divisions=3",
       "tuner.nlopt.starts=2", "tuner.nlopt.ftol_rel=0", "tuner.nlopt.xtol_rel=0"});
  TuningProblem problem(config, Front, 2, 1, nullptr);
  const std::vector<RunSummary> runs = RunNlopt(&problem, 80).runs;
  EXPECT_EQ(runs.size(), 8u);  // 4 weight vectors x 2 starts
  long total = 0;
  for (size_t i = 0; i < runs.size(); ++i) {
    // Run i's share is what the earlier runs left, split over the runs left: 80 / 8 = 10 for
    // the first, more for a later one when earlier runs spent less.
    const long share = (80 - total) / static_cast<long>(runs.size() - i);
    EXPECT_LE(runs[i].evaluations, share) << i;
    total += runs[i].evaluations;
  }
  EXPECT_LE(runs[0].evaluations, 10);
  EXPECT_EQ(total, problem.evaluations());
  EXPECT_LE(problem.evaluations(), 80);
}

// ---------------------------------------------------------------------------------------------
// Journal

void ExpectSameArchive(const ParetoArchive& a, const ParetoArchive& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const ArchiveEntry &x = a.entries()[i], &y = b.entries()[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.x, y.x);
    EXPECT_EQ(x.f, y.f);
    EXPECT_EQ(x.feasible, y.feasible);
    EXPECT_EQ(x.violation, y.violation);
    EXPECT_EQ(x.flags, y.flags);
  }
}

long LineCount(const std::string& path) {
  std::ifstream in(path);
  long n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

class TunerDriversJournal : public ::testing::Test {
 protected:
  TunerDriversJournal()
      : config_(ParseConfig(TunerJson("LN_BOBYQA", 120, "", 0.01, 1.0,
                                      R"({"mu1": 0.5, "mu2": 2, "k": 0.5, "k2": 2, "k3": 1})"),
                            "test",
                            {"tuner.objectives=[\"settling_time\", \"overshoot\"]",
                             "tuner.scalarization.divisions=3", "tuner.nlopt.starts=2"})),
        path_(ScratchDir("journal") + "/run.json.journal"),
        header_({{"journal", "test/1"}, {"config", config_.resolved}}) {}

  Config config_;
  std::string path_;
  nlohmann::json header_;
};

TEST_F(TunerDriversJournal, ResumeReplaysEveryEvaluation) {
  long count = 0;
  std::vector<RunSummary> first_runs;
  ParetoArchive first_archive;
  {
    Journal journal(path_, header_, false);
    TuningProblem problem(config_, Front, 2, 1, &journal);
    first_runs = RunNlopt(&problem, 120).runs;
    count = problem.evaluations();
    first_archive = problem.archive();
    EXPECT_EQ(problem.replayed(), 0);
  }
  ASSERT_GT(count, 10);
  EXPECT_EQ(LineCount(path_), count + 1);  // header + one line per evaluation

  Journal journal(path_, header_, true);
  EXPECT_EQ(static_cast<long>(journal.replay().size()), count);
  long calls = 0;
  TuningProblem problem(
      config_,
      [&](const Gains& g, bool want) {
        ++calls;
        return Front(g, want);
      },
      2, 1, &journal);
  const std::vector<RunSummary> runs = RunNlopt(&problem, 120).runs;
  EXPECT_EQ(problem.evaluations(), count);
  EXPECT_EQ(problem.replayed(), count);
  EXPECT_EQ(calls, 1);  // only the baseline is recomputed
  ExpectSameArchive(first_archive, problem.archive());
  ASSERT_EQ(runs.size(), first_runs.size());
  for (size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].best_id, first_runs[i].best_id);
    EXPECT_EQ(runs[i].best_value, first_runs[i].best_value);
    EXPECT_EQ(runs[i].termination, first_runs[i].termination);
  }
  EXPECT_EQ(LineCount(path_), count + 1);  // nothing appended by a pure replay
}

TEST_F(TunerDriversJournal, EveryLineIsInTheFileAtOnceAndABatchIsSyncedOnce) {
  // The gains of the batches: distinct mu1 and k2 inside the bounds.
  auto gains = [&](int i) {
    Gains g = config_.tuner.baseline;
    g.mu1 = 0.02 + 0.005 * i;
    g.k2 = 0.6 + 0.04 * i;
    return g;
  };
  Journal journal(path_, header_, false);
  EXPECT_EQ(journal.syncs(), 1);  // the header
  TuningProblem problem(config_, Front, 2, 1, &journal);
  problem.Evaluate(config_.tuner.baseline);
  EXPECT_EQ(journal.syncs(), 2);  // a single evaluation is synced at once
  EXPECT_FALSE(journal.unsynced());

  std::vector<Gains> batch;
  for (int i = 0; i < 8; ++i) batch.push_back(gains(i));
  problem.EvaluateMany(batch);
  EXPECT_EQ(journal.syncs(), 3);  // one fsync for the batch of 8
  EXPECT_FALSE(journal.unsynced());
  EXPECT_EQ(LineCount(path_), 1 + 1 + 8);

  // A batch that runs past the budget: the lines before the stop are synced too.
  std::vector<Gains> past;
  for (int i = 8; i < 8 + 200; ++i) past.push_back(gains(i));
  EXPECT_THROW(problem.EvaluateMany(past), StopRequest);
  EXPECT_EQ(problem.evaluations(), config_.tuner.budget);
  EXPECT_EQ(journal.syncs(), 4);
  EXPECT_FALSE(journal.unsynced());
  EXPECT_EQ(LineCount(path_), 1 + config_.tuner.budget);

  // An appended line is in the file before any Sync(): a killed run loses none.
  const std::string other = ScratchDir("journal-append") + "/run.json.journal";
  Journal j(other, header_, false);
  j.Append(JournalRecordJson(problem.history().back()));
  EXPECT_TRUE(j.unsynced());
  EXPECT_EQ(LineCount(other), 2);
  j.Sync();
  EXPECT_FALSE(j.unsynced());
  EXPECT_EQ(j.syncs(), 2);
}

TEST_F(TunerDriversJournal, PartialJournalResumesToTheSameResult) {
  long count = 0;
  ParetoArchive full;
  {
    TuningProblem problem(config_, Front, 2, 1, nullptr);
    RunNlopt(&problem, 120);
    count = problem.evaluations();
    full = problem.archive();
  }
  {
    // A run stopped after 25 evaluations (a lower budget would change the shares, so stop it
    // with the interrupt flag instead).
    Journal journal(path_, header_, false);
    TuningProblem problem(config_, Front, 2, 1, &journal);
    std::atomic<bool> interrupt{false};
    problem.set_stop_token(StopToken(&interrupt));
    problem.on_evaluation = [&interrupt](const TuningProblem& p, const ScoredEvaluation&) {
      if (p.evaluations() == 25) interrupt.store(true);
    };
    const std::string stopped = StopReasonName(RunNlopt(&problem, 120).stop);
    EXPECT_EQ(stopped, "interrupted");
    EXPECT_EQ(problem.evaluations(), 25);
  }
  Journal journal(path_, header_, true);
  TuningProblem problem(config_, Front, 2, 1, &journal);
  RunNlopt(&problem, 120);
  EXPECT_EQ(problem.replayed(), 25);
  EXPECT_EQ(problem.evaluations(), count);
  ExpectSameArchive(full, problem.archive());
  EXPECT_EQ(LineCount(path_), count + 1);
}

TEST_F(TunerDriversJournal, DifferentHeaderIsAResumeError) {
  { Journal journal(path_, header_, false); }
  nlohmann::json other = header_;
  other["config"]["tuner"]["seed"] = 99;
  try {
    Journal journal(path_, other, true);
    FAIL() << "expected a ResumeError";
  } catch (const ResumeError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cannot resume"), std::string::npos) << msg;
    EXPECT_NE(msg.find(path_), std::string::npos) << msg;
    EXPECT_NE(msg.find("without --resume"), std::string::npos) << msg;
  }
}

TEST_F(TunerDriversJournal, TornLastLineIsDropped) {
  long count = 0;
  {
    Journal journal(path_, header_, false);
    TuningProblem problem(config_, Front, 2, 1, &journal);
    std::atomic<bool> interrupt{false};
    problem.set_stop_token(StopToken(&interrupt));
    problem.on_evaluation = [&interrupt](const TuningProblem& p, const ScoredEvaluation&) {
      if (p.evaluations() == 10) interrupt.store(true);
    };
    RunNlopt(&problem, 120);
    count = problem.evaluations();
  }
  ASSERT_EQ(count, 10);
  const std::string intact = [&] {
    std::ifstream in(path_, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  {
    std::ofstream out(path_, std::ios::binary | std::ios::app);
    out << R"({"id": 10, "gains": {"mu1": 0.3, "mu)";  // killed mid-write
  }
  Journal journal(path_, header_, true);
  EXPECT_EQ(journal.replay().size(), 10u);
  const std::string after = [&] {
    std::ifstream in(path_, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }();
  EXPECT_EQ(after, intact);  // the torn line was truncated away
  TuningProblem problem(config_, Front, 2, 1, &journal);
  RunNlopt(&problem, 120);
  EXPECT_EQ(problem.replayed(), 10);
  EXPECT_GT(problem.evaluations(), 10);
  EXPECT_EQ(LineCount(path_), problem.evaluations() + 1);
}

TEST(TunerDriversCeres, TheLibraryLeavesGlogToTheHost) {
  // Ceres runs, but glog is set up only when the host asks (QuietCeresLogging).
  const Config config = ParseConfig(TunerJson("LN_BOBYQA", 40, ""), "test",
                                    {"tuner.objectives=[\"settling_time\"]",
                                     "tuner.drivers=[\"ceres\"]"});
  TuningProblem problem(config, Quadratic, 2, 1, nullptr);
  const DriverResult r = RunCeres(&problem, config.tuner.baseline, 20);
  ASSERT_FALSE(r.runs.empty());
  EXPECT_GT(r.runs.front().evaluations, 0);
  EXPECT_FALSE(google::IsGoogleLoggingInitialized());
  QuietCeresLogging();
  EXPECT_TRUE(google::IsGoogleLoggingInitialized());
  EXPECT_EQ(FLAGS_minloglevel, google::GLOG_FATAL);
}

// The config validates tuner.nlopt names against its own table (it does not link NLopt): the
// table is the linked NLopt's, name for name and in its order.
TEST(TunerDriversNlopt, TheConfigsAlgorithmTableIsTheLinkedNlopts) {
  std::vector<std::string> linked;
  for (int k = 0; k < NLOPT_NUM_ALGORITHMS; ++k)
    linked.push_back(nlopt_algorithm_to_string(static_cast<nlopt_algorithm>(k)));
  EXPECT_EQ(NloptAlgorithmNames(), linked);
}

}  // namespace
}  // namespace ringtune
