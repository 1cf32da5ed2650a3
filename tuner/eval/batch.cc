#include "ringtune/eval/batch.h"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <exception>
#include <limits>
#include <mutex>
#include <vector>

#include "objectives/batch_metrics.h"
#include "ringtune/eval/scenarios.h"

namespace ringtune {

namespace {

/// The key scenarios are grouped by (see Batch::lane_order()): what decides how much of the lane
/// kernel a group runs. Leader kind first (a straight group computes no trigonometry, a turning
/// one no Bessel series, an S-turn one no chord), then the feed-forward, gusts, and the S-turn's
/// number of Bessel terms.
long GroupKey(const Plant& p) {
  const long kind = static_cast<long>(p.leader.params().kind);
  const long ff = UsesFeedForward(p) ? 1 : 0;
  const long gust = p.disturbance.HasGust() ? 1 : 0;
  const long terms = p.leader.terms();
  return ((kind * 2 + ff) * 2 + gust) * 1024 + terms;
}

}  // namespace

/// What a forcing table is built for: a width and a slice [first, last).
struct ForcingKey {
  SimdWidth width;
  size_t first, last;
  bool operator==(const ForcingKey& o) const {
    return width == o.width && first == o.first && last == o.last;
  }
};

struct Batch::ForcingEntry {
  ForcingKey key;
  std::unique_ptr<double[]> data;  // not value-initialised: every double is written once
  std::vector<size_t> offset;      // per group; kNone: computed in the loop
  static constexpr size_t kNone = std::numeric_limits<size_t>::max();
};

struct Batch::ForcingCache {
  std::mutex mu;
  std::vector<ForcingKey> seen;  // run once: tabulated at the next run
  std::vector<std::unique_ptr<ForcingEntry>> entries;
  size_t bytes = 0;
};

size_t Batch::forcing_bytes() const {
  std::lock_guard<std::mutex> lock(forcing_->mu);
  return forcing_->bytes;
}

const Batch::ForcingEntry* Batch::Forcing(SimdWidth width, size_t first, size_t last,
                                          const size_t* order, long n, long lanes) const {
  ForcingCache& cache = *forcing_;
  std::lock_guard<std::mutex> lock(cache.mu);
  const ForcingKey key{width, first, last};
  for (const std::unique_ptr<ForcingEntry>& e : cache.entries) {
    if (e->key == key) return e.get();
  }
  // The first run of a width and slice computes its forcing: a batch run once (`evaluate` of
  // one gains vector) pays neither the tables' memory nor their first touch, which costs
  // several runs' worth. The second run tabulates.
  if (std::find(cache.seen.begin(), cache.seen.end(), key) == cache.seen.end()) {
    cache.seen.push_back(key);
    return nullptr;
  }
  auto e = std::make_unique<ForcingEntry>();
  e->key = key;
  const long groups = (n + lanes - 1) / lanes;
  e->offset.assign(static_cast<size_t>(groups), ForcingEntry::kNone);
  // Group g's plants into plants[], their count returned (as RunRange() groups them).
  auto group = [&](long g, const Plant** plants) {
    const long begin = g * lanes;
    const int count = static_cast<int>(std::min(begin + lanes, n) - begin);
    for (int j = 0; j < count; ++j) plants[j] = &plants_[order[begin + j]];
    return count;
  };
  // Groups in order while the slice's tables stay within the cap; the rest compute.
  std::vector<size_t> size(static_cast<size_t>(groups), 0);
  size_t total = 0;
  for (long g = 0; g < groups; ++g) {
    const Plant* plants[8];
    const int count = group(g, plants);
    const size_t sz = ForcingTableSize(width, plants, count);
    if ((total + sz) * sizeof(double) > kForcingCapBytes) continue;
    size[static_cast<size_t>(g)] = sz;
    total += sz;
  }
  e->data.reset(total > 0 ? new double[total] : nullptr);
  size_t at = 0;
  for (long g = 0; g < groups; ++g) {
    if (size[static_cast<size_t>(g)] == 0) continue;
    const Plant* plants[8];
    const int count = group(g, plants);
    BuildForcingTable(width, plants, count, e->data.get() + at);
    e->offset[static_cast<size_t>(g)] = at;
    at += size[static_cast<size_t>(g)];
  }
  cache.bytes += total * sizeof(double);
  cache.entries.push_back(std::move(e));
  return cache.entries.back().get();
}

Batch::Batch(const Config& config, SimdWidth simd)
    : specs_(ResolveScenarios(config)), simd_(simd), forcing_(std::make_shared<ForcingCache>()) {
  plants_.reserve(specs_.size());
  settings_.reserve(specs_.size());
  for (const ScenarioSpec& s : specs_) {
    plants_.push_back(MakePlant(config, s));
    settings_.push_back(MakeMetricSettings(plants_.back(), SettleTolerance(config, s.ring_radius)));
  }
  order_.resize(plants_.size());
  for (size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  std::stable_sort(order_.begin(), order_.end(), [this](size_t a, size_t b) {
    return GroupKey(plants_[a]) < GroupKey(plants_[b]);
  });
}

void Batch::Run(const Gains& gains, int threads, std::vector<Metrics>* per_scenario,
                const ResidualSettings* residual_settings, std::vector<double>* residuals) const {
  assert(per_scenario->size() == plants_.size());
  assert(residual_settings == nullptr ||
         residuals->size() == plants_.size() * static_cast<size_t>(
                                                   ResidualsPerScenario(*residual_settings)));
  RunRange(gains, threads, 0, plants_.size(), per_scenario->data(), residual_settings,
           residual_settings ? residuals->data() : nullptr);
}

void Batch::RunRange(const Gains& gains, int threads, size_t first, size_t last, Metrics* out,
                     const ResidualSettings* residual_settings, double* res) const {
  assert(first <= last && last <= plants_.size());
  assert(threads >= 1);
  const long n = static_cast<long>(last - first);
  if (n <= 0) return;
  const long per = residual_settings ? ResidualsPerScenario(*residual_settings) : 0;
  if (residual_settings == nullptr) res = nullptr;
  // Groups of W scenarios in SIMD lanes, in lane_order(): the slice's scenarios [first, last) in
  // that order, lane j of group g = the slice's (g * W + j)-th. The grouping does not depend on
  // the thread count, and each group writes only its scenarios' out[] (and residual slices). (A
  // lane's Metrics and residuals do not depend on the group either: any grouping gives the same
  // bits, those of Simulate() with MetricsAccumulator and ResidualAccumulator.)
  const SimdWidth width = ResolveSimdWidth(simd_);
  const long w = SimdLanes(width);
  const size_t* order = order_.data();
  std::vector<size_t> slice;
  if (first != 0 || last != plants_.size()) {
    slice.reserve(static_cast<size_t>(n));
    for (size_t i : order_)
      if (i >= first && i < last) slice.push_back(i);
    order = slice.data();
  }
  const long groups = (n + w - 1) / w;
  const ForcingEntry* forcing = Forcing(width, first, last, order, n, w);
  const int gteam =
      static_cast<int>(std::min<long>({static_cast<long>(threads), groups, kMaxThreads}));
#pragma omp parallel for num_threads(std::max(1, gteam)) schedule(dynamic, 1)
  for (long g = 0; g < groups; ++g) {
    const Plant* plants[8];
    const MetricSettings* settings[8];
    double* lane_res[8];
    Metrics m[8];
    const long begin = g * w;
    const long end = std::min(begin + w, n);
    const int count = static_cast<int>(end - begin);
    for (int j = 0; j < count; ++j) {
      const size_t s = order[begin + j];
      plants[j] = &plants_[s];
      settings[j] = &settings_[s];
      lane_res[j] = res != nullptr ? res + static_cast<long>(s - first) * per : nullptr;
    }
    const size_t at = forcing ? forcing->offset[static_cast<size_t>(g)] : ForcingEntry::kNone;
    const double* table = at == ForcingEntry::kNone ? nullptr : forcing->data.get() + at;
    if (res == nullptr) {
      SimulateMetricsLanes(width, plants, settings, count, gains, m, table);
    } else {
      SimulateResidualsLanes(width, plants, settings, count, gains, *residual_settings, lane_res,
                             m, table);
    }
    for (int j = 0; j < count; ++j) out[order[begin + j] - first] = m[j];
  }
}

double TunerMetricValue(const Evaluation& e, int index) {
  if (index == kSettledFraction) {
    return e.scenarios > 0 ? static_cast<double>(e.settled) / static_cast<double>(e.scenarios)
                           : 0.0;
  }
  return e.aggregate.at(static_cast<size_t>(index));
}

std::vector<double> AggregateMetrics(const std::vector<Metrics>& per_scenario,
                                     const AggregationSpec& aggregation) {
  std::vector<double> agg(kNumMetrics);
  std::vector<double> column(per_scenario.size());
  for (int m = 0; m < kNumMetrics; ++m) {
    for (size_t i = 0; i < per_scenario.size(); ++i) column[i] = MetricAt(per_scenario[i], m);
    agg[m] = Aggregate(aggregation.For(m), column);
  }
  return agg;
}

Evaluation Evaluate(const Batch& batch, const AggregationSpec& aggregation, const Gains& gains,
                    int threads, const ResidualSettings* residual_settings) {
  Evaluation e;
  e.gains = gains;
  e.per_scenario.resize(batch.size());
  if (residual_settings) {
    e.residuals.resize(batch.size() * batch.ResidualsPerScenario(*residual_settings));
  }
  batch.Run(gains, threads, &e.per_scenario, residual_settings, &e.residuals);
  FinishEvaluation(aggregation, &e);
  return e;
}

void FinishEvaluation(const AggregationSpec& aggregation, Evaluation* e) {
  e->aggregate = AggregateMetrics(e->per_scenario, aggregation);
  e->scenarios = static_cast<long>(e->per_scenario.size());
  e->settled = 0;
  e->diverged = 0;
  for (const Metrics& m : e->per_scenario) {
    e->settled += m.settled ? 1 : 0;
    e->diverged += m.diverged ? 1 : 0;
  }
}

std::vector<Evaluation> EvaluateEach(const Batch& batch, const AggregationSpec& aggregation,
                                     const std::vector<Gains>& list, int threads) {
  assert(threads >= 1);
  std::vector<Evaluation> out(list.size());
  const long n = static_cast<long>(list.size());
  if (n == 1) {
    out[0] = Evaluate(batch, aggregation, list[0], threads);
    return out;
  }
  std::vector<std::exception_ptr> errors(list.size());
  const int team = static_cast<int>(std::min<long>({static_cast<long>(threads), n, kMaxThreads}));
  // Each iteration writes only out[i] (or errors[i]); nothing is reduced across iterations.
#pragma omp parallel for num_threads(std::max(1, team)) schedule(dynamic, 1)
  for (long i = 0; i < n; ++i) {
    try {
      out[i] = Evaluate(batch, aggregation, list[i], 1);
    } catch (...) {
      errors[i] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return out;
}

int DefaultThreads() {
  // The cores, not omp_get_max_threads(): OMP_NUM_THREADS does not choose ringtune's thread
  // count (--threads does), so OMP_NUM_THREADS=100000 cannot start 100000 threads.
  return std::max(1, std::min(omp_get_num_procs(), kMaxThreads));
}

}  // namespace ringtune
