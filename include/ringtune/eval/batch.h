/// \file
/// ringtune::eval: scenario batches evaluated in parallel, the only OpenMP loops in ringtune.
///
/// A Batch resolves a config's scenarios into Plants once. Run() simulates every scenario for
/// one Gains, each thread streaming its scenarios into stack-allocated metric accumulators,
/// and writes each scenario's Metrics at its index. Aggregation then reduces the metrics in
/// scenario order, on one thread. So the result is bit-identical at every thread count.
/// EvaluateEach() runs many gains vectors the same way, in parallel over the vectors.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "ringtune/objectives/aggregate.h"
#include "ringtune/objectives/simd.h"
#include "ringtune/objectives/metrics.h"
#include "ringtune/objectives/residuals.h"
#include "ringtune/config/config.h"
#include "ringtune/eval/plant.h"

namespace ringtune {

/// The scenario batch of a config, ready to run: one Plant and MetricSettings per scenario of
/// ResolveScenarios(config), in batch order. Building one resolves and assembles every
/// scenario once; each Run() or Evaluate() then simulates them all for one Gains.
///
/// Thread-safety: the const members (Run(), RunRange(), Evaluate() and EvaluateEach() on a
/// const Batch) may be called concurrently; set_simd() may not. Copies are cheap to make
/// relative to building and share the forcing tables.
///
/// \code
/// const ringtune::Config config = ringtune::LoadConfig("builtin:paper_case2_damped");
/// const ringtune::Batch batch(config);
/// const ringtune::Evaluation e =
///     ringtune::Evaluate(batch, config.aggregation, config.gains, /*threads=*/2);
/// double settling = e.aggregate[ringtune::MetricIndex("settling_time")];  // s, aggregated
/// \endcode
class Batch {
 public:
  /// Resolves and assembles the scenarios of a validated `config` (one from LoadConfig()).
  /// simd: the width of set_simd().
  explicit Batch(const Config& config, SimdWidth simd = SimdWidth::kAuto);

  /// The number of scenarios, >= 1 for a validated config.
  size_t size() const { return plants_.size(); }
  /// The scenarios as configured, in batch order.
  const std::vector<ScenarioSpec>& scenarios() const { return specs_; }
  /// The Plant of scenario `i` < size() (unchecked).
  const Plant& plant(size_t i) const { return plants_[i]; }
  /// The metric settings (settling band, ...) of scenario `i` < size() (unchecked).
  const MetricSettings& metric_settings(size_t i) const { return settings_[i]; }

  /// The SIMD width Run() uses: kAuto (the default) is the widest the CPU has. Scenarios run in
  /// groups of SimdLanes() lanes, in lane_order(): lane j of group g holds the (g * W + j)-th
  /// scenario of the run (or slice) in that order; a group is the unit of OpenMP work. The
  /// Metrics are the same bits at every width, thread count and grouping.
  /// @pre SimdWidthSupported(w).
  void set_simd(SimdWidth w) { simd_ = w; }
  /// The width set_simd() (or the constructor) chose; kAuto unless set.
  SimdWidth simd() const { return simd_; }

  /// The scenario indices sorted (stably) by what decides a lane group's work: the leader kind,
  /// the feed-forward, gusts, an S-turn's Bessel terms. Groups of alike scenarios skip the
  /// parts of the lane kernel none of their lanes needs; results do not depend on it.
  const std::vector<size_t>& lane_order() const { return order_; }

  /// Simulates every scenario with `gains` on `threads` OpenMP threads (>= 1).
  /// @pre per_scenario->size() == size() (so the loop allocates nothing).
  /// With `residual_settings`, also streams each scenario's least-squares residuals into
  /// (*residuals)[i * ResidualsPerScenario() ...]. @pre residuals->size() == size() * that.
  void Run(const Gains& gains, int threads, std::vector<Metrics>* per_scenario,
           const ResidualSettings* residual_settings = nullptr,
           std::vector<double>* residuals = nullptr) const;

  /// Run() of scenarios [first, last) only (an MPI rank's slice): scenario first + i into
  /// out[i] and its residuals into residuals[i * ResidualsPerScenario() ...] (with
  /// `residual_settings`). Each scenario's result is bit-identical to Run()'s.
  void RunRange(const Gains& gains, int threads, size_t first, size_t last, Metrics* out,
                const ResidualSettings* residual_settings = nullptr,
                double* residuals = nullptr) const;

  /// Residuals per scenario (all scenarios share the sim settings).
  int ResidualsPerScenario(const ResidualSettings& rs) const {
    return ResidualCount(rs, plants_.front().sim);
  }

  /// Bytes of forcing tables built so far, at every width and slice (see below).
  size_t forcing_bytes() const;

  /// The most bytes of forcing tables one width and slice tabulates: 512 MiB (about 370
  /// scenarios of 60 s at dt = 0.01 s; the groups past it compute their forcing in the loop).
  static constexpr size_t kForcingCapBytes = size_t{512} << 20;

 private:
  // The leader's trajectory and the wind do not depend on the gains. The second Run() (or
  // RunRange() of a slice) at a width tabulates them for each of its lane groups
  // (BuildForcingTable()), once, and it and every later run of the same width and slice read
  // the tables instead of recomputing them: the same bits. (The first run computes: a batch run
  // once does not pay for tables.) A table that would take the total past
  // kForcingCapBytes for its width and slice is not built, and its group computes as before.
  // Copies share the tables (they depend only on the plants, which are equal in a copy and never
  // change); a mutex guards the building.
  struct ForcingEntry;
  struct ForcingCache;
  /// nullptr: compute the forcing in the loop (the first run of the width and slice).
  const ForcingEntry* Forcing(SimdWidth width, size_t first, size_t last, const size_t* order,
                              long n, long lanes) const;


  std::vector<ScenarioSpec> specs_;
  std::vector<Plant> plants_;
  std::vector<MetricSettings> settings_;
  std::vector<size_t> order_;  // lane_order()
  SimdWidth simd_ = SimdWidth::kAuto;
  std::shared_ptr<ForcingCache> forcing_;
};

/// One gains vector evaluated over a batch, as Evaluate() fills it. A tuning problem scores it
/// against its tuner section into a ScoredEvaluation (ringtune/tune/problem.h), and numbers it.
struct Evaluation {
  long id = -1;                       ///< evaluation index in a tuning run (-1: not counted)
  Gains gains;                        ///< the gains evaluated
  std::vector<Metrics> per_scenario;  ///< in scenario order (empty when replayed from a journal)
  std::vector<double> aggregate;      ///< kNumMetrics values, registry order
  long scenarios = 0;                 ///< scenarios in the batch
  long settled = 0;                   ///< scenarios that settled
  long diverged = 0;                  ///< scenarios that diverged (penalised)
  std::vector<double> residuals;      ///< least-squares residuals, if requested
};

/// The value of tuner metric `index` (TunerMetricIndex) for e: aggregate[index], or
/// settled / scenarios for kSettledFraction (0 for an empty batch).
double TunerMetricValue(const Evaluation& e, int index);

/// Reduces per-scenario metrics with each metric's aggregation, in scenario order.
std::vector<double> AggregateMetrics(const std::vector<Metrics>& per_scenario,
                                     const AggregationSpec& aggregation);

/// Fills e->aggregate (AggregateMetrics), e->scenarios, e->settled and e->diverged from
/// e->per_scenario: the reduction every evaluation ends with, on one thread, in scenario order.
void FinishEvaluation(const AggregationSpec& aggregation, Evaluation* e);

/// Run() then FinishEvaluation(): the Evaluation of `gains` over `batch`, bit-identical at every
/// `threads` (>= 1) and SIMD width. Residuals are filled when `residual_settings` is given.
/// `gains` are not validated (GainsFromJson() validates gains a user wrote); gains that make
/// a run diverge give that scenario its penalty metrics, never NaN.
Evaluation Evaluate(const Batch& batch, const AggregationSpec& aggregation, const Gains& gains,
                    int threads, const ResidualSettings* residual_settings = nullptr);

/// Evaluate() for every gains vector of `list`, out[i] for list[i]. With more than one vector
/// the vectors run in parallel on min(threads, list.size()) OpenMP threads, each on one thread
/// and written at its index; a single vector runs its scenarios on `threads` threads. Either
/// way out[i] is bit-identical to Evaluate(batch, aggregation, list[i], t) for every t. An
/// exception from an evaluation is rethrown (the first in list order) once all have run.
std::vector<Evaluation> EvaluateEach(const Batch& batch, const AggregationSpec& aggregation,
                                     const std::vector<Gains>& list, int threads);

/// The most threads a batch uses (--threads accepts 1 to this).
constexpr int kMaxThreads = 4096;

/// The default thread count: the number of cores (omp_get_num_procs), whatever
/// OMP_NUM_THREADS says; a batch never runs more threads than it has scenarios.
int DefaultThreads();

}  // namespace ringtune
