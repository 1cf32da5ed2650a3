// The benchmark functions, registered by main (bench_main.cc) under their own names: the
// single-scenario step benchmarks (bench_step.cc) and the batch benchmarks (bench_batch.cc).
// Each reads the setup (setup.h).
#pragma once

#include <benchmark/benchmark.h>

namespace ringtune_bench {

/// Time per step as a counter, in seconds (shown as e.g. "160ns"): the inverse of the step rate.
inline benchmark::Counter NsPerStep(double steps_per_iteration) {
  return benchmark::Counter(steps_per_iteration,
                            benchmark::Counter::kIsIterationInvariantRate |
                                benchmark::Counter::kInvert);
}

// bench_step.cc
void BM_Floor(benchmark::State& state);
void BM_FloorMixed(benchmark::State& state);
void BM_RingtuneStep(benchmark::State& state);
void BM_RingtuneMixed(benchmark::State& state);
void BM_ScenarioEval(benchmark::State& state);

// bench_batch.cc
void BM_Batch64(benchmark::State& state);
void BM_Lanes(benchmark::State& state);

}  // namespace ringtune_bench
