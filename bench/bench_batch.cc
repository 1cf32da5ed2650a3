// The batch benchmarks: Batch::Run() over the Monte Carlo batch at 1 and 2 OpenMP threads
// (BM_Batch64) and over paper_tune's mixed batches at each SIMD width (BM_Lanes).
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench/benchmarks.h"
#include "bench/setup.h"
#include "ringtune/eval/batch.h"
#include "objectives/batch_metrics.h"
#include "ringtune/objectives/metrics.h"

namespace ringtune_bench {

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

namespace {

/// BM_Lanes/width:W/scenarios:N, W = 0 scalar, 1 avx2, 2 avx512.
const ringtune::SimdWidth kLaneWidths[3] = {ringtune::SimdWidth::kScalar, ringtune::SimdWidth::kAvx2,
                                            ringtune::SimdWidth::kAvx512};

}  // namespace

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

}  // namespace ringtune_bench
