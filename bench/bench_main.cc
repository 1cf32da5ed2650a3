// ringtune_bench: the Google Benchmark harness.
//
//   cmake -S . -B build-bench -DCMAKE_BUILD_TYPE=Release
//   cmake --build build-bench --target ringtune_bench -j2
//   build-bench/bin/ringtune_bench            # about 20 s; ends with the summary block
//
// What it measures, all in one run:
//   BM_Floor          a minimal hand-written scalar RK4 of the paper's case 2 (bench/floor.cc:
//                     plain doubles, one function, no metrics): ns per RK4 step, the floor.
//   BM_FloorMixed     a minimal hand-written scalar RK4 of paper_tune's mixed batch (bench/floor.cc:
//                     the 256 scenarios of BM_Lanes, every leader kind, wind and gusts, no
//                     metrics): ns per scenario-step, the floor of the lanes' work.
//   BM_RingtuneStep   Simulate(plant, gains, MetricsAccumulator) on paper_case2_damped, single
//                     thread: ns per RK4 step, metrics included.
//   BM_RingtuneMixed  Simulate(plant, gains, MetricsAccumulator), one scenario at a time, over the
//                     256 of BM_FloorMixed: ns per scenario-step, metrics included.
//   BM_ScenarioEval   SimulateMetrics() of the same scenario (6000 steps + metrics + Finish) per
//                     iteration: scenario evaluations per second.
//   BM_Batch64        Batch::Run() over a 64-scenario Monte Carlo batch (straight, sturn and turn
//                     leaders, wind and gusts, T = 60 s) at 1 and 2 OpenMP threads, real time:
//                     scenarios per second. Its CPU column is the whole process's CPU time, so
//                     the summary can say how many cores the run actually got (on a shared
//                     machine, 2 threads may get fewer than 2).
//   BM_Lanes          Batch::Run() on one thread at a SIMD width (scalar, avx2, avx512: the batched
//                     lane simulator, objectives/batch_metrics.h) over 64 and 256 scenarios of
//                     paper_tune's mixed batch (its base and S-turn plus Monte Carlo scenarios,
//                     T = 60 s): ns per scenario-step, metrics included, against BM_Floor. A
//                     width the CPU lacks is skipped.
// Every benchmark runs 5 repetitions (unless --benchmark_repetitions is given). The summary then
// takes the best repetition of each (least time per step, highest rate; the most robust
// estimate of the cost on a shared machine) and also shows the medians. It reports
//   ratio      = ringtune ns/step / floor ns/step       target <= 1.5
//   efficiency = rate(2 threads) / (2 * rate(1 thread))  target >= 0.90
// with PASS/MISS per target, and the load average before and after the measurement.
//
// Before measuring, the setup checks that the floor computes ringtune's trajectory: p_f(T) must
// agree with Simulate() to 1e-9 relative, or the program aborts; and the mixed floor's p_f(T)
// on every completed scenario of the 256 to 1e-6 (it prints the largest difference).
//
// Single-thread figures use CPU time (less sensitive to other processes on a shared machine);
// the batch uses real time, as a parallel speed-up must. Debian's libbenchmark prints "Library
// was built as DEBUG": that is the library's own build, not ringtune's code, which is Release.
//
// Own flags (besides Google Benchmark's): --show_repetitions prints every repetition instead of
// the aggregates only.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "bench/floor.h"
#include "ringtune/core/simulate.h"
#include "ringtune/objectives/metrics.h"
#include "ringtune/eval/batch.h"
#include "ringtune/config/config.h"

namespace {

using ringtune_bench::FloorMixedParams;
using ringtune_bench::FloorMixedSimulate;
using ringtune_bench::FloorParams;
using ringtune_bench::FloorSimulate;

constexpr int kBatchSize = 64;
constexpr int kDefaultRepetitions = 5;

// The Monte Carlo batch: 64 scenarios of the three leader kinds, wind and gusts, T = 60 s.
const char* const kBatchGenerator =
    R"([{"name": "bench", "count": 64, "seed": 2024,
         "follower": {"offset": {"min": [-60, -30, -20], "max": [-20, 30, 20]},
                      "speed": [22, 28], "heading_error": [-0.2, 0.2]},
         "leader": {"kinds": ["straight", "sturn", "turn"], "speed": [25, 35],
                    "chi0": [-3.14, 3.14], "amplitude": [0.3, 0.6], "period": [30, 50],
                    "turn_rate": [-0.06, 0.06]},
         "wind": {"constant": {"min": [-0.5, -0.5, -0.2], "max": [0.5, 0.5, 0.2]},
                  "gust_amplitude": {"min": [0, 0, 0], "max": [0.5, 0.5, 0.2]},
                  "gust_frequency": [0.05, 0.3]}}])";

struct Setup {
  ringtune::Plant plant;  // paper_case2_damped
  ringtune::Gains gains;
  double settle_tol = 0.0;
  long steps = 0;
  FloorParams floor{};
  std::unique_ptr<ringtune::Batch> batch;
  ringtune::Gains batch_gains;
  // paper_tune's mix at 64 and 256 scenarios.
  std::unique_ptr<ringtune::Batch> mixed64, mixed256;
  ringtune::Gains mixed_gains;
  long mixed_steps = 0;
  // The mixed floor's scenarios: the 256 of mixed256.
  std::vector<FloorMixedParams> floor_mixed;
};

Setup* g_setup = nullptr;

[[noreturn]] void Fail(const std::string& what) {
  std::fprintf(stderr, "ringtune_bench: setup failed: %s\n", what.c_str());
  std::exit(2);
}

/// The floor's parameters from the case 2 plant; fails unless the plant is exactly the model the
/// floor implements.
FloorParams FloorFromPlant(const ringtune::Plant& p, const ringtune::Gains& g) {
  const ringtune::LeaderParams& l = p.leader.params();
  if (l.kind != ringtune::LeaderKind::kStraight || l.gamma0 != 0.0 || l.chi0 != 0.0)
    Fail("the floor needs a straight leader along e1 (gamma0 = chi0 = 0)");
  if (p.ring.frame != ringtune::RingFrame::kInertial) Fail("the floor needs frame: inertial");
  if (p.controller.switching != ringtune::Switching::kTanh) Fail("the floor needs tanh switching");
  if (std::isfinite(p.filter.magnitude_limit) || std::isfinite(p.filter.rate_limit))
    Fail("the floor has no command-filter limits");
  if (std::isfinite(g.vref_max)) Fail("the floor has no v_ref cap");
  if (p.disturbance.constant.norm() != 0.0 || p.disturbance.HasGust())
    Fail("the floor has no disturbance");
  FloorParams f{};
  for (int i = 0; i < 3; ++i) {
    f.leader_p0[i] = l.position[i];
    f.p0[i] = p.follower.position[i];
    f.v0[i] = p.follower.velocity[i];
    f.center[i] = p.ring.center[i];
    f.ubar[i] = p.controller.ubar[i];
  }
  f.leader_speed = l.speed;
  f.radius = p.ring.radius;
  f.mu1 = g.mu1, f.mu2 = g.mu2, f.k = g.k, f.k2 = g.k2, f.k3 = g.k3;
  f.beta = p.controller.beta;
  f.wn = p.filter.wn, f.zeta = p.filter.zeta;
  f.dt = p.sim.dt;
  f.steps = p.sim.Steps();
  return f;
}

/// The mixed floor's parameters of one plant of paper_tune's batch; fails unless the plant is
/// within the model the mixed floor implements.
FloorMixedParams MixedFloorFromPlant(const ringtune::Plant& p, const ringtune::Gains& g) {
  const ringtune::LeaderModel& lm = p.leader;
  const ringtune::LeaderParams& l = lm.params();
  if (p.ring.frame != ringtune::RingFrame::kInertial) Fail("the mixed floor needs frame: inertial");
  if (p.controller.switching != ringtune::Switching::kTanh) Fail("the mixed floor needs tanh");
  if (std::isfinite(p.filter.magnitude_limit) || std::isfinite(p.filter.rate_limit))
    Fail("the mixed floor has no command-filter limits");
  if (std::isfinite(g.vref_max)) Fail("the mixed floor has no v_ref cap");
  if (ringtune::UsesFeedForward(p)) Fail("the mixed floor has no feed-forward");
  if (lm.terms() > FloorMixedParams::kMaxTerms) Fail("too many Bessel terms");
  FloorMixedParams f{};
  f.kind = l.kind == ringtune::LeaderKind::kStraight ? 0 : (l.kind == ringtune::LeaderKind::kSturn ? 1 : 2);
  for (int i = 0; i < 3; ++i) {
    f.leader_p0[i] = l.position[i];
    f.lv0[i] = lm.velocity0()[i];
    f.center[i] = p.ring.center[i];
    f.ubar[i] = p.controller.ubar[i];
    f.w_const[i] = p.disturbance.constant[i];
    f.gust_amp[i] = p.disturbance.gust_amplitude[i];
    f.gust_freq[i] = p.disturbance.gust_frequency[i];
    f.gust_phase[i] = p.disturbance.gust_phase[i];
  }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) f.R0[3 * r + c] = lm.rotation0()(r, c);
  f.speed = l.speed;
  f.chi0 = l.chi0;
  f.cg0 = lm.cos_gamma0(), f.sg0 = lm.sin_gamma0();
  f.cc0 = lm.cos_chi0(), f.sc0 = lm.sin_chi0();
  f.turn_rate = l.turn_rate;
  f.amplitude = l.amplitude;
  f.sturn_w = 2.0 * M_PI / l.period;
  f.terms = lm.terms();
  f.bessel0 = lm.bessel()[0];
  for (int n = 0; n < lm.terms(); ++n) f.series[n] = lm.series()[n];
  f.radius = p.ring.radius;
  const ringtune::State x0 = ringtune::InitialState(p, g);
  for (int i = 0; i < 3; ++i) {
    f.x0[i] = x0.p[i], f.x0[3 + i] = x0.v[i], f.x0[6 + i] = x0.xi[i];
    f.x0[9 + i] = x0.x1[i], f.x0[12 + i] = x0.x2[i];
  }
  f.mu1 = g.mu1, f.mu2 = g.mu2, f.k = g.k, f.k2 = g.k2, f.k3 = g.k3;
  f.beta = p.controller.beta;
  f.wn = p.filter.wn, f.zeta = p.filter.zeta;
  f.dt = p.sim.dt;
  f.steps = p.sim.Steps();
  return f;
}

void BuildSetup(Setup* s) {
  const ringtune::Config config = ringtune::LoadConfig("builtin:paper_case2_damped");
  s->plant = ringtune::MakePlant(config, ringtune::BaseScenario(config));
  s->gains = config.gains;
  s->settle_tol = ringtune::SettleTolerance(config, config.ring.radius);
  s->steps = s->plant.sim.Steps();
  s->floor = FloorFromPlant(s->plant, s->gains);

  // The floor must compute ringtune's trajectory.
  ringtune::Vec3 p_end = ringtune::Vec3::Zero();
  double f1_5 = 0, f2_5 = 0, f1_10 = 0, f2_10 = 0;
  const ringtune::SimStatus st =
      ringtune::Simulate(s->plant, s->gains, [&](const ringtune::Sample& x) {
        p_end = x.x.p;
        if (x.k == 500) f1_5 = x.out.ring.f1, f2_5 = x.out.ring.f2;
        if (x.k == 1000) f1_10 = x.out.ring.f1, f2_10 = x.out.ring.f2;
      });
  if (st.diverged() || st.steps != s->steps) Fail("paper_case2_damped did not complete");
  double p_floor[3];
  FloorSimulate(s->floor, p_floor);
  const ringtune::Vec3 pf(p_floor[0], p_floor[1], p_floor[2]);
  const double rel = (pf - p_end).norm() / p_end.norm();
  std::printf("setup: paper_case2_damped, %ld RK4 steps (dt = %g s, T = %g s)\n", s->steps,
              s->plant.sim.dt, s->plant.sim.T);
  std::printf("setup: ringtune f1, f2 at t = 5 s: %.5g, %.5g; at t = 10 s: %.5g, %.5g "
              "(spec: 153.13, 17.983; 6.5433, 1.0348)\n",
              f1_5, f2_5, f1_10, f2_10);
  std::printf("setup: p_f(T) ringtune = (%.12g, %.12g, %.12g), floor = (%.12g, %.12g, %.12g), "
              "relative difference %.3g (limit 1e-9)\n",
              p_end.x(), p_end.y(), p_end.z(), pf.x(), pf.y(), pf.z(), rel);
  if (!(rel <= 1e-9)) {
    std::fprintf(stderr,
                 "ringtune_bench: the floor's p_f(T) differs from ringtune's by %.3g relative "
                 "(> 1e-9): the floor does not compute the same model; aborting\n",
                 rel);
    std::abort();
  }

  // The Monte Carlo batch.
  const ringtune::Config mc = ringtune::LoadConfig(
      "builtin:paper_case2_damped",
      {"scenarios.include_base=false", std::string("scenarios.generators=") + kBatchGenerator});
  s->batch = std::make_unique<ringtune::Batch>(mc);
  s->batch_gains = mc.gains;
  if (s->batch->size() != kBatchSize) Fail("the batch does not have 64 scenarios");
  int kinds[3] = {0, 0, 0};
  for (size_t i = 0; i < s->batch->size(); ++i)
    ++kinds[static_cast<int>(s->batch->plant(i).leader.params().kind)];
  std::vector<ringtune::Metrics> m(s->batch->size());
  s->batch->Run(s->batch_gains, 1, &m);
  long diverged = 0, settled = 0;
  for (const ringtune::Metrics& x : m) diverged += x.diverged, settled += x.settled;
  std::printf("setup: batch of %zu scenarios (straight %d, sturn %d, turn %d; wind and gusts; "
              "T = %g s): %ld settled, %ld diverged\n",
              s->batch->size(), kinds[0], kinds[1], kinds[2], mc.sim.T, settled, diverged);

  // paper_tune's mixed batch at 64 and 256 scenarios (base + S-turn + Monte Carlo).
  for (int size : {64, 256}) {
    const ringtune::Config pt = ringtune::LoadConfig(
        "builtin:paper_tune", {"scenarios.generators.0.count=" + std::to_string(size - 2)});
    auto b = std::make_unique<ringtune::Batch>(pt);
    if (static_cast<int>(b->size()) != size) Fail("the paper_tune batch has the wrong size");
    s->mixed_gains = pt.gains;
    s->mixed_steps = pt.sim.Steps();
    (size == 64 ? s->mixed64 : s->mixed256) = std::move(b);
  }
  // The mixed floor must compute ringtune's trajectories: p_f(T) of every completed scenario of
  // the 256 against Simulate() (libm's sin, cos and tanh against ringtune's own: the last bits
  // differ, and the closed loop carries the difference to T).
  double worst = 0.0;
  int compared = 0, kinds_m[3] = {0, 0, 0};
  for (size_t i = 0; i < s->mixed256->size(); ++i) {
    const ringtune::Plant& plant = s->mixed256->plant(i);
    s->floor_mixed.push_back(MixedFloorFromPlant(plant, s->mixed_gains));
    ++kinds_m[s->floor_mixed.back().kind];
    ringtune::Vec3 end = ringtune::Vec3::Zero();
    const ringtune::SimStatus st =
        ringtune::Simulate(plant, s->mixed_gains, [&](const ringtune::Sample& x) { end = x.x.p; });
    if (st.diverged()) continue;
    double pf[3];
    FloorMixedSimulate(s->floor_mixed.back(), pf);
    const double rel = (ringtune::Vec3(pf[0], pf[1], pf[2]) - end).norm() / end.norm();
    worst = std::max(worst, rel);
    ++compared;
  }
  std::printf("setup: mixed floor on the 256 (straight %d, sturn %d, turn %d): p_f(T) against "
              "ringtune's on %d completed scenarios, largest relative difference %.3g (limit 1e-6)\n",
              kinds_m[0], kinds_m[1], kinds_m[2], compared, worst);
  if (!(worst <= 1e-6) || compared == 0) {
    std::fprintf(stderr, "ringtune_bench: the mixed floor does not compute ringtune's model "
                         "(relative difference %.3g); aborting\n", worst);
    std::abort();
  }
  std::printf("setup: paper_tune mixed batches of 64 and 256 scenarios, %ld steps each; SIMD "
              "widths on this CPU: %s\n",
              s->mixed_steps, ringtune::SupportedSimdWidths().c_str());
  std::fflush(stdout);
}

/// Time per step as a counter, in seconds (shown as e.g. "160ns"): the inverse of the step rate.
benchmark::Counter NsPerStep(double steps_per_iteration) {
  return benchmark::Counter(steps_per_iteration,
                            benchmark::Counter::kIsIterationInvariantRate |
                                benchmark::Counter::kInvert);
}

void BM_Floor(benchmark::State& state) {
  const Setup& s = *g_setup;
  double p[3];
  for (auto _ : state) {
    FloorSimulate(s.floor, p);
    benchmark::DoNotOptimize(p);
    benchmark::ClobberMemory();
  }
  state.counters["time_per_step"] = NsPerStep(static_cast<double>(s.steps));
}

void BM_FloorMixed(benchmark::State& state) {
  const Setup& s = *g_setup;
  double p[3];
  for (auto _ : state) {
    for (const FloorMixedParams& f : s.floor_mixed) {
      FloorMixedSimulate(f, p);
      benchmark::DoNotOptimize(p);
    }
    benchmark::ClobberMemory();
  }
  state.counters["time_per_step"] =
      NsPerStep(static_cast<double>(s.floor_mixed.size()) * static_cast<double>(s.mixed_steps));
}

void BM_RingtuneStep(benchmark::State& state) {
  const Setup& s = *g_setup;
  const ringtune::MetricSettings settings = ringtune::MakeMetricSettings(s.plant, s.settle_tol);
  for (auto _ : state) {
    ringtune::MetricsAccumulator acc(settings, s.plant.ring);
    const ringtune::SimStatus st = ringtune::Simulate(s.plant, s.gains, acc);
    benchmark::DoNotOptimize(st);
    ringtune::Metrics m = acc.Finish(st);
    benchmark::DoNotOptimize(m);
  }
  state.counters["time_per_step"] = NsPerStep(static_cast<double>(s.steps));
}

void BM_RingtuneMixed(benchmark::State& state) {
  const Setup& s = *g_setup;
  const ringtune::Batch& b = *s.mixed256;
  for (auto _ : state) {
    for (size_t i = 0; i < b.size(); ++i) {
      ringtune::MetricsAccumulator acc(b.metric_settings(i), b.plant(i).ring);
      const ringtune::SimStatus st = ringtune::Simulate(b.plant(i), s.mixed_gains, acc);
      ringtune::Metrics m = acc.Finish(st);
      benchmark::DoNotOptimize(m);
    }
  }
  state.counters["time_per_step"] =
      NsPerStep(static_cast<double>(b.size()) * static_cast<double>(s.mixed_steps));
}

void BM_ScenarioEval(benchmark::State& state) {
  const Setup& s = *g_setup;
  for (auto _ : state) {
    ringtune::Metrics m = ringtune::SimulateMetrics(s.plant, s.gains, s.settle_tol);
    benchmark::DoNotOptimize(m);
  }
  state.counters["evals_per_s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Batch64(benchmark::State& state) {
  const Setup& s = *g_setup;
  const int threads = static_cast<int>(state.range(0));
  std::vector<ringtune::Metrics> m(s.batch->size());
  for (auto _ : state) {
    s.batch->Run(s.batch_gains, threads, &m);
    benchmark::DoNotOptimize(m.data());
    benchmark::ClobberMemory();
  }
  state.counters["scenarios_per_s"] = benchmark::Counter(
      static_cast<double>(s.batch->size()), benchmark::Counter::kIsIterationInvariantRate);
}

/// BM_Lanes/width:W/scenarios:N, W = 0 scalar, 1 avx2, 2 avx512.
const ringtune::SimdWidth kLaneWidths[3] = {ringtune::SimdWidth::kScalar, ringtune::SimdWidth::kAvx2,
                                            ringtune::SimdWidth::kAvx512};

void BM_Lanes(benchmark::State& state) {
  const Setup& s = *g_setup;
  const ringtune::SimdWidth w = kLaneWidths[state.range(0)];
  if (!ringtune::SimdWidthSupported(w)) {
    state.SkipWithError((std::string("this CPU has no ") + ringtune::SimdWidthName(w)).c_str());
    for (auto _ : state) {
    }
    return;
  }
  ringtune::Batch batch = state.range(1) == 64 ? *s.mixed64 : *s.mixed256;
  batch.set_simd(w);
  std::vector<ringtune::Metrics> m(batch.size());
  // The first run computes the forcing, the second builds the width's tables (neither timed).
  batch.Run(s.mixed_gains, 1, &m);
  batch.Run(s.mixed_gains, 1, &m);
  for (auto _ : state) {
    batch.Run(s.mixed_gains, 1, &m);
    benchmark::DoNotOptimize(m.data());
    benchmark::ClobberMemory();
  }
  state.counters["time_per_step"] =
      NsPerStep(static_cast<double>(batch.size()) * static_cast<double>(s.mixed_steps));
}

/// The per-repetition values the summary needs, by benchmark name ("BM_Batch64/threads:2").
struct Collected {
  std::map<std::string, std::vector<double>> values;
  /// Per repetition, process CPU time / real time: the cores the benchmark actually got.
  std::map<std::string, std::vector<double>> cores;
};

/// Shows the runs on the console (aggregates only, unless --show_repetitions) and keeps each
/// repetition's counter for the summary.
class SummaryReporter : public benchmark::ConsoleReporter {
 public:
  SummaryReporter(Collected* out, bool show_repetitions, bool color)
      : ConsoleReporter(color ? OO_ColorTabular : OO_Tabular),
        out_(out),
        show_repetitions_(show_repetitions) {}

  void ReportRuns(const std::vector<Run>& reports) override {
    std::vector<Run> shown;
    for (const Run& r : reports) {
      if (r.run_type == Run::RT_Iteration && !r.error_occurred) {
        std::string name = r.run_name.function_name;
        if (!r.run_name.args.empty()) name += "/" + r.run_name.args;
        for (const char* c : {"time_per_step", "evals_per_s", "scenarios_per_s"}) {
          const auto it = r.counters.find(c);
          if (it == r.counters.end()) continue;
          // time_per_step is in seconds; the summary works in ns.
          const double scale = std::strcmp(c, "time_per_step") == 0 ? 1e9 : 1.0;
          out_->values[name].push_back(scale * it->second.value);
        }
        if (r.real_accumulated_time > 0.0)
          out_->cores[name].push_back(r.cpu_accumulated_time / r.real_accumulated_time);
      }
      // With repetitions, the library reports each one, then the aggregates.
      if (show_repetitions_ || r.repetitions <= 1 || r.run_type == Run::RT_Aggregate)
        shown.push_back(r);
    }
    if (!shown.empty()) ConsoleReporter::ReportRuns(shown);
  }

 private:
  Collected* out_;
  bool show_repetitions_;
};

struct Stat {
  bool ok = false;
  double best = 0.0;    // min for times, max for rates
  double median = 0.0;
  double best_cores = 0.0;  // CPU cores used in the best repetition
  size_t n = 0;
};

Stat Summarise(const Collected& c, const std::string& name, bool lower_is_better) {
  Stat s;
  const auto it = c.values.find(name);
  if (it == c.values.end() || it->second.empty()) return s;
  const std::vector<double>& raw = it->second;
  const auto best_it = lower_is_better ? std::min_element(raw.begin(), raw.end())
                                       : std::max_element(raw.begin(), raw.end());
  const auto cores = c.cores.find(name);
  if (cores != c.cores.end() && cores->second.size() == raw.size())
    s.best_cores = cores->second[static_cast<size_t>(best_it - raw.begin())];
  std::vector<double> v = raw;
  std::sort(v.begin(), v.end());
  s.ok = true;
  s.n = v.size();
  s.best = *best_it;
  s.median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  return s;
}

std::string LoadAverage() {
  double l[3];
  if (getloadavg(l, 3) != 3) return "unknown";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", l[0], l[1], l[2]);
  return buf;
}

void PrintSummary(const Collected& c, const std::string& load_before,
                  const std::string& load_after) {
  const Stat floor = Summarise(c, "BM_Floor", true);
  const Stat floor_mixed = Summarise(c, "BM_FloorMixed", true);
  const Stat step = Summarise(c, "BM_RingtuneStep", true);
  const Stat step_mixed = Summarise(c, "BM_RingtuneMixed", true);
  const Stat evals = Summarise(c, "BM_ScenarioEval", false);
  const Stat b1 = Summarise(c, "BM_Batch64/threads:1", false);
  const Stat b2 = Summarise(c, "BM_Batch64/threads:2", false);
  auto verdict = [](bool pass) { return pass ? "PASS" : "MISS"; };

  std::printf("\n==================== ringtune benchmark summary ====================\n");
  std::printf("best of %zu repetitions (median in brackets), all measured in this run\n",
              std::max({floor.n, step.n, evals.n, b1.n, b2.n}));
  if (floor.ok) std::printf("floor (scalar RK4)       %9.1f ns/step  [%.1f]\n", floor.best, floor.median);
  if (floor_mixed.ok)
    std::printf("mixed floor (256 mixed)  %9.1f ns/scenario-step  [%.1f]\n", floor_mixed.best,
                floor_mixed.median);
  if (step.ok) std::printf("ringtune (with metrics)  %9.1f ns/step  [%.1f]\n", step.best, step.median);
  if (floor.ok && step.ok) {
    const double ratio = step.best / floor.best;
    std::printf("ratio ringtune / floor   %9.3f          [%.3f]  target <= 1.5   %s\n", ratio,
                step.median / floor.median, verdict(ratio <= 1.5));
  } else {
    std::printf("ratio ringtune / floor   n/a (BM_Floor and BM_RingtuneStep must both run)\n");
  }
  if (step_mixed.ok) {
    std::printf("ringtune, 256 mixed      %9.1f ns/scenario-step  [%.1f]", step_mixed.best,
                step_mixed.median);
    if (floor_mixed.ok) std::printf("  / mixed floor %.3f", step_mixed.best / floor_mixed.best);
    std::printf("\n");
  }
  if (evals.ok)
    std::printf("scenario evaluations     %9.1f /s       [%.1f]  (6000 steps + metrics each)\n",
                evals.best, evals.median);
  if (b1.ok)
    std::printf("batch of 64, 1 thread    %9.1f scen/s   [%.1f]  (%.2f CPU cores used)\n", b1.best,
                b1.median, b1.best_cores);
  if (b2.ok)
    std::printf("batch of 64, 2 threads   %9.1f scen/s   [%.1f]  (%.2f CPU cores used)\n", b2.best,
                b2.median, b2.best_cores);
  if (b1.ok && b2.ok) {
    const double eff = b2.best / (2.0 * b1.best);
    std::printf("parallel efficiency      %9.3f          [%.3f]  target >= 0.90  %s\n", eff,
                b2.median / (2.0 * b1.median), verdict(eff >= 0.90));
    // CPU time per batch (all threads): equal at 1 and 2 threads means the parallel run does no
    // extra work (no contention, no false sharing); then only the cores it gets limit it.
    const double cpu1 = 1e3 * b1.best_cores * kBatchSize / b1.best;
    const double cpu2 = 1e3 * b2.best_cores * kBatchSize / b2.best;
    std::printf("CPU time per batch       %9.1f ms at 1 thread, %.1f ms at 2 threads (%+.1f %%)\n",
                cpu1, cpu2, 100.0 * (cpu2 / cpu1 - 1.0));
    if (b2.best_cores < 1.8) {
      std::printf("  note: the 2-thread run got only %.2f CPU cores: the machine was shared with "
                  "other work,\n        so this efficiency measures the load; re-run when the "
                  "machine is quiet\n",
                  b2.best_cores);
    }
  } else {
    std::printf("parallel efficiency      n/a (BM_Batch64 at 1 and 2 threads must both run)\n");
  }
  // The lane simulator per scenario-step, against the floor.
  const char* names[3] = {"scalar", "avx2", "avx512"};
  const double targets[3] = {1.15, 0.35, 0.2};
  for (int w = 0; w < 3; ++w) {
    for (int n : {64, 256}) {
      const Stat l = Summarise(
          c, "BM_Lanes/width:" + std::to_string(w) + "/scenarios:" + std::to_string(n), true);
      if (!l.ok) continue;
      const double r = floor.ok ? l.best / floor.best : 0.0;
      std::printf("lanes %-6s %3d scen.  %9.1f ns/scenario-step [%.1f]  / floor %.3f  target <= "
                  "%.2f  %s",
                  names[w], n, l.best, l.median, r, targets[w],
                  floor.ok ? verdict(r <= targets[w]) : "n/a");
      if (floor_mixed.ok) std::printf("  / mixed floor %.3f", l.best / floor_mixed.best);
      std::printf("\n");
    }
  }
  std::printf("load average (1, 5, 15 min): before %s, after %s\n", load_before.c_str(),
              load_after.c_str());
  std::printf("====================================================================\n");
}

}  // namespace

int main(int argc, char** argv) {
  // Own flags, and a default repetition count unless the user gives one.
  bool show_repetitions = false;
  bool has_repetitions = false;
  // The reporter is ours, so --benchmark_color is applied here: colour only on a terminal,
  // unless asked explicitly.
  bool color = isatty(STDOUT_FILENO) != 0;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--show_repetitions") == 0) {
      show_repetitions = true;
      continue;
    }
    if (std::strncmp(argv[i], "--benchmark_repetitions", 23) == 0) has_repetitions = true;
    if (std::strncmp(argv[i], "--benchmark_color=", 18) == 0) {
      const char* v = argv[i] + 18;
      if (std::strcmp(v, "auto") != 0) {
        color = std::strcmp(v, "true") == 0 || std::strcmp(v, "yes") == 0 ||
                std::strcmp(v, "1") == 0 || std::strcmp(v, "always") == 0;
      }
    }
    args.push_back(argv[i]);
  }
  std::string reps = "--benchmark_repetitions=" + std::to_string(kDefaultRepetitions);
  if (!has_repetitions) args.push_back(reps.data());
  int n = static_cast<int>(args.size());
  args.push_back(nullptr);
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;

  Setup setup;
  BuildSetup(&setup);
  g_setup = &setup;

  benchmark::RegisterBenchmark("BM_Floor", BM_Floor)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_FloorMixed", BM_FloorMixed)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_RingtuneStep", BM_RingtuneStep)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_RingtuneMixed", BM_RingtuneMixed)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("BM_ScenarioEval", BM_ScenarioEval)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Batch64", BM_Batch64)
      ->ArgName("threads")
      ->Arg(1)
      ->Arg(2)
      ->UseRealTime()
      ->MeasureProcessCPUTime()
      ->Unit(benchmark::kMillisecond);

  benchmark::RegisterBenchmark("BM_Lanes", BM_Lanes)
      ->ArgNames({"width", "scenarios"})
      ->ArgsProduct({{0, 1, 2}, {64, 256}})
      ->Unit(benchmark::kMillisecond);

  const std::string load_before = LoadAverage();
  Collected collected;
  SummaryReporter reporter(&collected, show_repetitions, color);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const std::string load_after = LoadAverage();
  PrintSummary(collected, load_before, load_after);
  benchmark::Shutdown();
  return 0;
}
