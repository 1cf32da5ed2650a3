// The single-scenario step benchmarks: the floors (BM_Floor, BM_FloorMixed) and ringtune's
// Simulate() with metrics (BM_RingtuneStep, BM_RingtuneMixed, BM_ScenarioEval), one scenario at
// a time on one thread.
#include <benchmark/benchmark.h>

#include <cstddef>

#include "bench/benchmarks.h"
#include "bench/floor.h"
#include "bench/setup.h"
#include "ringtune/core/simulate.h"
#include "ringtune/eval/batch.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune_bench {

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

}  // namespace ringtune_bench
