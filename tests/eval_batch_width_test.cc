// The batched (SIMD lane) simulator at every width the CPU has: per-scenario Metrics bit-identical
// to SimulateMetrics() (the scalar simulator), to each other on 256 mixed paper_tune scenarios,
// and at every thread count. A width the CPU lacks is skipped with a message.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "ringtune/config/config.h"
#include "metrics_bits.h"
#include "ringtune/eval/batch.h"
#include "ringtune/eval/scenarios.h"
#include "objectives/batch_metrics.h"
#include "core/lane_math.h"
#include "ringtune/core/simulate.h"
#include "ringtune/objectives/residuals.h"

namespace ringtune {
namespace {

const std::string kBatchConfig = std::string(RINGTUNE_TEST_DATA) + "/evaluate_batch.json";

using ringtune_test::Fields;
using ringtune_test::SameBits;

/// `n` scenarios of paper_tune's mix (base, its S-turn, n - 2 Monte Carlo ones: straight, S-turn
/// and turning leaders, offsets, wind and gusts), at a shorter horizon plus `extra` overrides.
Config MixedPaperTune(const std::vector<std::string>& extra = {}, int n = 256) {
  std::vector<std::string> o = {"scenarios.generators.0.count=" + std::to_string(n - 2),
                                "sim.T=20"};
  o.insert(o.end(), extra.begin(), extra.end());
  return LoadConfig("builtin:paper_tune", o);
}

class BatchWidths : public ::testing::TestWithParam<SimdWidth> {
 protected:
  void SetUp() override {
    if (!SimdWidthSupported(GetParam())) {
      GTEST_SKIP() << "this CPU has no " << SimdWidthName(GetParam())
                   << " (supported: " << SupportedSimdWidths() << ")";
    }
  }
  Evaluation Run(const Batch& batch, const Config& c, const Gains& g, int threads) {
    Batch b = batch;
    b.set_simd(GetParam());
    return Evaluate(b, c.aggregation, g, threads);
  }
};

// Every scenario's Metrics, at this width, are SimulateMetrics()'s bits; at 1, 2 and 3 threads.
TEST_P(BatchWidths, PerScenarioMetricsEqualTheScalarSimulatorAtEveryThreadCount) {
  const Config c = LoadConfig(kBatchConfig);
  const Batch batch(c);
  for (const Gains& g : {c.gains, Gains{}, Gains{4.0, 0.5, 1.2, 1.0, 2.0, 15.0},
                         Gains{1e-9, 1e-9, 1.0, 1e4, 0.0, kInf}}) {
    const Evaluation e1 = Run(batch, c, g, 1);
    for (int threads : {2, 3}) {
      const Evaluation et = Run(batch, c, g, threads);
      for (size_t i = 0; i < batch.size(); ++i)
        EXPECT_TRUE(SameBits(e1.per_scenario[i], et.per_scenario[i])) << i << " @" << threads;
      EXPECT_EQ(std::memcmp(e1.aggregate.data(), et.aggregate.data(),
                            e1.aggregate.size() * sizeof(double)),
                0);
    }
    for (size_t i = 0; i < batch.size(); ++i) {
      const Metrics direct = SimulateMetrics(batch.plant(i), g, batch.metric_settings(i).tol);
      EXPECT_TRUE(SameBits(e1.per_scenario[i], direct)) << "scenario " << i;
    }
  }
}

// The optional paths (leader frame, sign switching, filter limits, v_ref cap, feed-forward) in
// the general kernel, against the scalar simulator.
TEST_P(BatchWidths, OptionalPathsEqualTheScalarSimulator) {
  for (const std::vector<std::string>& o :
       {std::vector<std::string>{"ring.frame=\"leader\"", "reference.feedforward=true"},
        std::vector<std::string>{"controller.switching=\"sign\"", "filter.magnitude_limit=20",
                                 "filter.rate_limit=15"},
        std::vector<std::string>{"reference.feedforward=true"}}) {
    const Config c = MixedPaperTune(o, 40);  // 40: groups of every mix, and quick under ASan
    const Batch batch(c);
    Gains g = c.gains;
    g.vref_max = 12.0;
    const Evaluation e = Run(batch, c, g, 2);
    long mismatches = 0;
    for (size_t i = 0; i < batch.size(); ++i) {
      const Metrics direct = SimulateMetrics(batch.plant(i), g, batch.metric_settings(i).tol);
      mismatches += SameBits(e.per_scenario[i], direct) ? 0 : 1;
    }
    EXPECT_EQ(mismatches, 0) << o[0];
  }
}

// Batch::Run() groups alike scenarios (Batch::lane_order()); here groups of consecutive
// scenarios of the mixed batch, every mix of leader kinds, feed-forward and gusts in one group,
// go straight to SimulateMetricsLanes(): each lane is still SimulateMetrics()'s bits.
TEST_P(BatchWidths, MixedGroupsEqualTheScalarSimulator) {
  for (const std::vector<std::string>& o :
       {std::vector<std::string>{}, std::vector<std::string>{"reference.feedforward=true"}}) {
    const Config c = MixedPaperTune(o, 40);
    const Batch batch(c);
    const int w = SimdLanes(GetParam());
    long mismatches = 0, mixed_groups = 0;
    for (size_t g = 0; g < batch.size(); g += static_cast<size_t>(w)) {
      const int count = static_cast<int>(std::min<size_t>(w, batch.size() - g));
      const Plant* plants[8];
      const MetricSettings* settings[8];
      Metrics out[8];
      bool kinds[3] = {};
      for (int j = 0; j < count; ++j) {
        plants[j] = &batch.plant(g + j);
        settings[j] = &batch.metric_settings(g + j);
        kinds[static_cast<int>(plants[j]->leader.params().kind)] = true;
      }
      mixed_groups += (int(kinds[0]) + int(kinds[1]) + int(kinds[2])) > 1 ? 1 : 0;
      SimulateMetricsLanes(GetParam(), plants, settings, count, c.gains, out);
      for (int j = 0; j < count; ++j) {
        const Metrics direct = SimulateMetrics(*plants[j], c.gains, settings[j]->tol);
        mismatches += SameBits(out[j], direct) ? 0 : 1;
      }
    }
    EXPECT_EQ(mismatches, 0) << (o.empty() ? "paper_tune" : o[0]);
    if (w > 1) {
      EXPECT_GT(mixed_groups, 0);
    }
  }
}

// The forcing tables (the leader and the wind tabulated once per group, BuildForcingTable()):
// each lane's Metrics with the group's table are its bits without one and SimulateMetrics()'s,
// in groups of consecutive (mixed) scenarios, with and without the general kernel's options. In
// the leader frame nothing is tabulated.
TEST_P(BatchWidths, ForcingTablesGiveTheComputedBits) {
  for (const std::vector<std::string>& o :
       {std::vector<std::string>{}, std::vector<std::string>{"reference.feedforward=true"},
        std::vector<std::string>{"controller.switching=\"sign\"", "filter.magnitude_limit=20",
                                 "filter.rate_limit=15"},
        std::vector<std::string>{"ring.frame=\"leader\""}}) {
    const bool leader_frame = !o.empty() && o[0] == "ring.frame=\"leader\"";
    const Config c = MixedPaperTune(o, 40);
    const Batch batch(c);
    const int w = SimdLanes(GetParam());
    const size_t stages = static_cast<size_t>(2 * batch.plant(0).sim.Steps() + 1);
    long mismatches = 0, tabulated = 0, full = 0;
    for (size_t g = 0; g < batch.size(); g += static_cast<size_t>(w)) {
      const int count = static_cast<int>(std::min<size_t>(w, batch.size() - g));
      const Plant* plants[8];
      const MetricSettings* settings[8];
      Metrics with[8], without[8];
      bool turning = false;
      for (int j = 0; j < count; ++j) {
        plants[j] = &batch.plant(g + j);
        settings[j] = &batch.metric_settings(g + j);
        turning = turning || plants[j]->leader.params().kind != LeaderKind::kStraight;
      }
      const size_t size = ForcingTableSize(GetParam(), plants, count);
      if (leader_frame) {
        EXPECT_EQ(size, 0u);
        continue;
      }
      if (size == 0) continue;
      ++tabulated;
      // A group with a turning leader tabulates 15 doubles a lane and stage time (at the scalar
      // width, only its turning lanes: the group is one lane).
      if (turning && w > 1) {
        EXPECT_EQ(size, 15u * static_cast<size_t>(w) * stages);
        ++full;
      }
      std::vector<double> table(size, std::nan(""));
      BuildForcingTable(GetParam(), plants, count, table.data());
      for (double v : table) ASSERT_TRUE(std::isfinite(v));
      SimulateMetricsLanes(GetParam(), plants, settings, count, c.gains, with, table.data());
      SimulateMetricsLanes(GetParam(), plants, settings, count, c.gains, without);
      for (int j = 0; j < count; ++j) {
        const Metrics direct = SimulateMetrics(*plants[j], c.gains, settings[j]->tol);
        mismatches += SameBits(with[j], without[j]) && SameBits(with[j], direct) ? 0 : 1;
      }
    }
    EXPECT_EQ(mismatches, 0) << (o.empty() ? "paper_tune" : o[0]);
    if (!leader_frame) {
      EXPECT_GT(tabulated, 0);
      if (w > 1) {
        EXPECT_GT(full, 0);
      }
    }
  }
}

// A Batch computes its forcing on the first run of a width and slice, tabulates on the second,
// once; its copies share the tables, the three runs give the same bits, a slice's results are
// the whole run's, and the leader frame tabulates nothing.
TEST_P(BatchWidths, ABatchTabulatesOncePerWidthAndSlice) {
  const Config c = MixedPaperTune({}, 40);
  Batch batch(c);
  batch.set_simd(GetParam());
  EXPECT_EQ(batch.forcing_bytes(), 0u);
  const Evaluation e0 = Evaluate(batch, c.aggregation, c.gains, 1);
  EXPECT_EQ(batch.forcing_bytes(), 0u) << "a batch run once builds no tables";
  const Evaluation e1 = Evaluate(batch, c.aggregation, c.gains, 2);
  const size_t bytes = batch.forcing_bytes();
  EXPECT_GT(bytes, 0u);
  EXPECT_LE(bytes, Batch::kForcingCapBytes);
  Batch copy = batch;
  const Evaluation e2 = Evaluate(copy, c.aggregation, c.gains, 2);
  EXPECT_EQ(batch.forcing_bytes(), bytes) << "a third run, and a copy's, reuse the tables";
  EXPECT_EQ(copy.forcing_bytes(), bytes);
  for (size_t i = 0; i < batch.size(); ++i) {
    EXPECT_TRUE(SameBits(e0.per_scenario[i], e1.per_scenario[i])) << i;
    EXPECT_TRUE(SameBits(e1.per_scenario[i], e2.per_scenario[i])) << i;
  }
  std::vector<Metrics> slice(17);
  batch.RunRange(c.gains, 2, 3, 20, slice.data());
  EXPECT_EQ(batch.forcing_bytes(), bytes);
  batch.RunRange(c.gains, 2, 3, 20, slice.data());
  EXPECT_GT(batch.forcing_bytes(), bytes) << "a slice has its own groups";
  for (size_t i = 0; i < slice.size(); ++i) EXPECT_TRUE(SameBits(slice[i], e1.per_scenario[3 + i])) << i;

  const Config lf = MixedPaperTune({"ring.frame=\"leader\""}, 40);
  Batch leader(lf);
  leader.set_simd(GetParam());
  Evaluate(leader, lf.aggregation, lf.gains, 1);
  const Evaluation el = Evaluate(leader, lf.aggregation, lf.gains, 1);
  EXPECT_EQ(leader.forcing_bytes(), 0u);
  EXPECT_TRUE(SameBits(el.per_scenario[0], SimulateMetrics(leader.plant(0), lf.gains,
                                                           leader.metric_settings(0).tol)));
}

/// One scenario's residuals by objectives/residuals.h's formulas, sample by sample from
/// Simulate(): the reference the batched residuals must match bit for bit.
std::vector<double> ResidualsByFormula(const Plant& p, const MetricSettings& ms, const Gains& g,
                                       const ResidualSettings& rs) {
  const long stride = std::max(1L, std::lround(rs.sample_every / p.sim.dt));
  const int k_count = ResidualCount(rs, p.sim) - 2;
  std::vector<double> r(static_cast<size_t>(k_count + 2), 0.0);
  double e0 = 0.0, sat = 0.0;
  bool finite = true;
  MetricsAccumulator acc(ms, p.ring);
  const SimStatus st = Simulate(p, g, [&](const Sample& x) {
    acc(x);
    if (x.k == 0) e0 = x.ring_error;
    if (x.k % stride == 0 && x.k / stride < k_count) {
      const double desired = e0 * lane::Exp(-x.t / rs.decay_time);
      r[static_cast<size_t>(x.k / stride)] =
          rs.weight_tracking * std::max(0.0, x.ring_error - desired) /
          (p.ring.radius * std::sqrt(static_cast<double>(k_count)));
    }
    if (x.k < std::lround(p.sim.T / p.sim.dt)) {
      for (int i = 0; i < 3; ++i) {
        const double excess = std::max(0.0, std::fabs(x.out.ud[i]) / p.controller.ubar[i] - 1.0);
        sat += excess * excess;
      }
    }
    if (!std::isfinite(x.ring_error)) finite = false;
  });
  const Metrics m = acc.Finish(st);
  r[k_count] = rs.weight_saturation * std::sqrt(p.sim.dt / p.sim.T * sat);
  r[k_count + 1] = rs.weight_f2 * std::sqrt(m.f2_oscillation_energy / p.sim.T) /
                   (p.ring.radius * p.ring.radius);
  bool ok = finite && !st.diverged() && !m.diverged;
  for (double v : r) ok = ok && std::isfinite(v);
  if (!ok) {
    for (int j = 0; j < k_count; ++j) r[j] = rs.weight_tracking * kResidualPenalty;
    r[k_count] = rs.weight_saturation * kResidualPenalty;
    r[k_count + 1] = rs.weight_f2 * kResidualPenalty;
  }
  return r;
}

// Residuals (Ceres' evaluations) run in the lanes too: every scenario's residuals and Metrics,
// at this width, 1 and 2 threads, and in a slice, are the formulas' bits from the scalar
// simulator, with the forcing tables and without, in the general kernel's options, and for
// gains under which scenarios saturate or diverge (the penalties).
TEST_P(BatchWidths, ResidualsEqualTheScalarSimulatorsFormulas) {
  ResidualSettings rs;
  rs.decay_time = 4.0;
  rs.sample_every = 0.37;
  rs.weight_saturation = 2.0;
  for (const std::vector<std::string>& o :
       {std::vector<std::string>{}, std::vector<std::string>{"reference.feedforward=true"},
        std::vector<std::string>{"controller.switching=\"sign\"", "filter.rate_limit=15"}}) {
    const Config c = MixedPaperTune(o, 21);
    Batch batch(c);
    batch.set_simd(GetParam());
    const long per = batch.ResidualsPerScenario(rs);
    long penalised = 0, saturating = 0, mismatches = 0, metric_mismatches = 0;
    for (const Gains& g : {c.gains, Gains{4.0, 0.5, 1.2, 1.0, 2.0, 15.0},
                           Gains{1e-9, 1e-9, 1.0, 1e4, 0.0, kInf}}) {
      std::vector<std::vector<double>> ref(batch.size());
      for (size_t i = 0; i < batch.size(); ++i) {
        ref[i] = ResidualsByFormula(batch.plant(i), batch.metric_settings(i), g, rs);
        ASSERT_EQ(static_cast<long>(ref[i].size()), per);
        penalised += ref[i][0] == rs.weight_tracking * kResidualPenalty ? 1 : 0;
        saturating += ref[i][per - 2] > 0.0 && ref[i][0] != rs.weight_tracking * kResidualPenalty;
      }
      for (int run = 0; run < 3; ++run) {  // computed, tabulated, and once more
        const int threads = run == 0 ? 1 : 2;
        std::vector<Metrics> m(batch.size());
        std::vector<double> r(batch.size() * static_cast<size_t>(per), -1.0);
        batch.Run(g, threads, &m, &rs, &r);
        for (size_t i = 0; i < batch.size(); ++i) {
          mismatches += std::memcmp(r.data() + i * per, ref[i].data(), per * sizeof(double)) != 0;
          metric_mismatches +=
              SameBits(m[i], SimulateMetrics(batch.plant(i), g, batch.metric_settings(i).tol))
                  ? 0
                  : 1;
        }
      }
      std::vector<Metrics> slice(9);
      std::vector<double> rslice(9 * static_cast<size_t>(per));
      batch.RunRange(g, 2, 5, 14, slice.data(), &rs, rslice.data());
      for (size_t i = 0; i < slice.size(); ++i) {
        mismatches += std::memcmp(rslice.data() + i * per, ref[5 + i].data(),
                                  per * sizeof(double)) != 0;
      }
    }
    EXPECT_EQ(mismatches, 0) << (o.empty() ? "paper_tune" : o[0]);
    EXPECT_EQ(metric_mismatches, 0);
    EXPECT_GT(penalised, 0) << "some scenario diverges";
    EXPECT_GT(saturating, 0) << "some scenario saturates";
  }
}

INSTANTIATE_TEST_SUITE_P(Widths, BatchWidths,
                         ::testing::Values(SimdWidth::kScalar, SimdWidth::kAvx2,
                                           SimdWidth::kAvx512),
                         [](const ::testing::TestParamInfo<SimdWidth>& info) {
                           return std::string(SimdWidthName(info.param));
                         });

// 256 mixed scenarios: every supported width against the scalar width, bit for bit, at 1 and 2
// threads (the groups of 4 or 8, alike scenarios by Batch::lane_order(), hold other lanes than
// one lane alone, and mixes where one kind ends and the next begins).
TEST(BatchWidthsCompared, TwoHundredFiftySixMixedScenariosSameBitsAtEveryWidth) {
  const Config c = MixedPaperTune();
  Batch batch(c);
  ASSERT_EQ(batch.size(), 256u);
  bool kinds[3] = {};
  for (const ScenarioSpec& s : batch.scenarios()) kinds[static_cast<int>(s.leader.kind)] = true;
  ASSERT_TRUE(kinds[0] && kinds[1] && kinds[2]);
  batch.set_simd(SimdWidth::kScalar);
  const Evaluation ref = Evaluate(batch, c.aggregation, c.gains, 1);
  int compared = 0;
  for (SimdWidth w : {SimdWidth::kAvx2, SimdWidth::kAvx512, SimdWidth::kAuto}) {
    if (!SimdWidthSupported(w)) {
      std::printf("  skipping %s: this CPU has %s\n", SimdWidthName(w),
                  SupportedSimdWidths().c_str());
      continue;
    }
    batch.set_simd(w);
    for (int threads : {1, 2}) {
      const Evaluation e = Evaluate(batch, c.aggregation, c.gains, threads);
      long mismatches = 0;
      for (size_t i = 0; i < batch.size(); ++i)
        mismatches += SameBits(e.per_scenario[i], ref.per_scenario[i]) ? 0 : 1;
      EXPECT_EQ(mismatches, 0) << SimdWidthName(w) << " @" << threads;
      EXPECT_EQ(std::memcmp(e.aggregate.data(), ref.aggregate.data(),
                            ref.aggregate.size() * sizeof(double)),
                0);
      ++compared;
    }
  }
  EXPECT_GT(ref.settled, 0);
  std::printf("  %d width/thread combinations compared with scalar\n", compared);
}

TEST(SimdWidth, NamesParseAndAutoResolvesToASupportedWidth) {
  for (SimdWidth w : {SimdWidth::kAuto, SimdWidth::kScalar, SimdWidth::kAvx2, SimdWidth::kAvx512}) {
    SimdWidth parsed = SimdWidth::kScalar;
    EXPECT_TRUE(ParseSimdWidth(SimdWidthName(w), &parsed));
    EXPECT_EQ(parsed, w);
  }
  SimdWidth x = SimdWidth::kAvx2;
  EXPECT_FALSE(ParseSimdWidth("avx", &x));
  EXPECT_FALSE(ParseSimdWidth("", &x));
  EXPECT_EQ(x, SimdWidth::kAvx2);
  EXPECT_TRUE(SimdWidthSupported(SimdWidth::kScalar));
  EXPECT_TRUE(SimdWidthSupported(ResolveSimdWidth(SimdWidth::kAuto)));
  EXPECT_NE(ResolveSimdWidth(SimdWidth::kAuto), SimdWidth::kAuto);
  EXPECT_EQ(SimdLanes(SimdWidth::kScalar), 1);
  EXPECT_EQ(SimdLanes(SimdWidth::kAvx2), 4);
  EXPECT_EQ(SimdLanes(SimdWidth::kAvx512), 8);
}

}  // namespace
}  // namespace ringtune
