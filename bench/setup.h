// The benchmark harness's shared setup: the scenarios and gains every benchmark runs (paper_case2
// as a plant, the 64-scenario Monte Carlo batch, paper_tune's mixed batches of 64 and 256) and
// the floors' parameters, built once by BuildSetup() before any benchmark is registered.
#pragma once

#include <memory>
#include <vector>

#include "bench/floor.h"
#include "ringtune/config/config.h"
#include "ringtune/eval/batch.h"

namespace ringtune_bench {

constexpr int kBatchSize = 64;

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

/// The setup the benchmarks read (set by main before they run).
extern Setup* g_setup;

/// Builds the setup and checks, before anything is measured, that the floors compute ringtune's
/// trajectories (p_f(T) to 1e-9 relative for the case 2 floor, to 1e-6 for the mixed floor on
/// every completed scenario); prints what it built. Exits or aborts on a failed check.
void BuildSetup(Setup* s);

}  // namespace ringtune_bench
