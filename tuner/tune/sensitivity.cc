#include "ringtune/tune/sensitivity.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>

#include "ringtune/config/errors.h"
#include "ringtune/objectives/metrics.h"
#include "ringtune/tune/problem.h"
#include "ringtune/tune/space.h"

namespace ringtune {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using GainsKey = std::array<std::uint64_t, kNumGains>;

GainsKey KeyOf(const Gains& g) {
  GainsKey k{};
  for (int i = 0; i < kNumGains; ++i) {
    const double v = GainAt(g, i);
    std::memcpy(&k[i], &v, sizeof v);
  }
  return k;
}

/// What Sensitivity() needs of one evaluation.
struct Outcome {
  std::vector<double> objectives;
  long settled = 0;
  std::vector<char> settled_each;  ///< per scenario
  std::vector<double> constraint_values;
};

/// Evaluates gain vectors in batches through EvaluateEach, each distinct vector once.
class Evaluations {
 public:
  Evaluations(const Config& config, const Batch& batch, int threads)
      : config_(config), batch_(batch), threads_(threads) {
    for (const std::string& n : config.tuner.objectives) objective_.push_back(TunerMetricIndex(n));
    for (const ConstraintSpec& c : config.tuner.constraints) {
      constraint_.push_back(TunerMetricIndex(c.metric));
    }
  }

  /// Queues `g` for the next Run(); returns its key.
  GainsKey Add(const Gains& g) {
    const GainsKey k = KeyOf(g);
    if (done_.count(k) == 0 && queued_keys_.count(k) == 0) {
      queued_keys_[k] = queued_.size();
      queued_.push_back(g);
    }
    return k;
  }

  /// Evaluates every queued vector, in parallel, in queue order.
  void Run() {
    if (queued_.empty()) return;
    const std::vector<Evaluation> out =
        EvaluateEach(batch_, config_.aggregation, queued_, threads_);
    for (size_t i = 0; i < queued_.size(); ++i) {
      const Evaluation& e = out[i];
      Outcome o;
      for (int idx : objective_) o.objectives.push_back(TunerMetricValue(e, idx));
      for (int idx : constraint_) o.constraint_values.push_back(TunerMetricValue(e, idx));
      o.settled = e.settled;
      for (const Metrics& m : e.per_scenario) o.settled_each.push_back(m.settled ? 1 : 0);
      done_[KeyOf(queued_[i])] = std::move(o);
    }
    queued_.clear();
    queued_keys_.clear();
  }

  const Outcome& At(const GainsKey& k) const { return done_.at(k); }
  long count() const { return static_cast<long>(done_.size()); }

 private:
  const Config& config_;
  const Batch& batch_;
  int threads_;
  std::vector<int> objective_, constraint_;
  std::vector<Gains> queued_;
  std::map<GainsKey, size_t> queued_keys_;
  std::map<GainsKey, Outcome> done_;
};

double Relative(double after, double before, double step) {
  if (before == 0.0) return kNaN;
  return (after - before) / before / step;
}

/// The scan's relative changes up to `limit`: 1 %, 2 %, 5 %, 10 %, ... below it, then the
/// limit itself.
std::vector<double> ScanChanges(double limit) {
  std::vector<double> out;
  if (!(limit > 0.0)) return out;
  const double mantissa[3] = {1.0, 2.0, 5.0};
  for (double decade = 0.01;; decade *= 10.0) {
    for (double m : mantissa) {
      const double c = m * decade;
      if (c >= limit) {
        out.push_back(limit);
        return out;
      }
      out.push_back(c);
    }
  }
}

/// One side's margin search in progress.
struct MarginSearch {
  size_t gain = 0;  ///< index into result.gains
  int side = 0;     ///< -1 down, +1 up
  std::vector<double> scan;
  std::vector<GainsKey> scan_keys;
  double lo = 0.0, hi = 0.0;
  GainsKey hi_key{};
  bool active = false;
};

}  // namespace

SensitivityResult Sensitivity(const Config& config, const Batch& batch, const Gains& point,
                              const SensitivityOptions& options) {
  if (options.steps.empty()) throw ConfigError("steps: at least one relative step is needed");
  for (double s : options.steps) {
    if (!(s > 0.0 && s < 1.0)) {
      throw ConfigError(fmt::format("steps: {} is not a relative step in (0, 1)", s));
    }
  }
  if (!(options.margin_tolerance > 0.0 && options.margin_tolerance < 1.0)) {
    throw ConfigError(fmt::format("margin tolerance: {} is not in (0, 1)",
                                  options.margin_tolerance));
  }
  const int threads = std::max(1, options.threads);
  const TunerSpec& tuner = config.tuner;
  const SearchSpace space(tuner, point);
  Scoring scoring(tuner);

  SensitivityResult r;
  r.point = point;
  r.objectives = tuner.objectives;
  r.steps = options.steps;
  r.margin_tolerance = options.margin_tolerance;

  Evaluations ev(config, batch, threads);
  const GainsKey point_key = ev.Add(point);

  auto perturbed = [&](int gain, double value) {
    Gains g = point;
    SetGain(&g, gain, value);
    return g;
  };

  // Elasticity samples and margin scans, queued together.
  struct SampleKeys {
    std::vector<GainsKey> down, up;
  };
  std::vector<SampleKeys> sample_keys;
  std::vector<MarginSearch> searches;
  for (int i : space.free_gains()) {
    GainSensitivity gs;
    gs.gain = i;
    gs.value = GainAt(point, i);
    gs.min = tuner.bounds[i].min;
    gs.max = tuner.bounds[i].max;
    gs.log = tuner.bounds[i].log;
    SampleKeys keys;
    if (gs.value != 0.0 && std::isfinite(gs.value)) {
      for (double s : options.steps) {
        for (int side : {-1, 1}) {
          SensitivitySample smp;
          smp.step = side * s;
          smp.gain = gs.value * (1.0 + smp.step);
          smp.outside_bounds = smp.gain < gs.min || smp.gain > gs.max;
          (side < 0 ? gs.down : gs.up).push_back(smp);
          (side < 0 ? keys.down : keys.up).push_back(ev.Add(perturbed(i, smp.gain)));
        }
      }
      for (int side : {-1, 1}) {
        MarginSearch m;
        m.gain = r.gains.size();
        m.side = side;
        const double bound = side < 0 ? gs.min : gs.max;
        double limit = side < 0 ? (gs.value - bound) / gs.value : (bound - gs.value) / gs.value;
        // A value so small that the distance overflows: the scan still ends (at the largest
        // double), and the limit stays a number.
        if (!std::isfinite(limit)) limit = std::numeric_limits<double>::max();
        (side < 0 ? gs.margin_down : gs.margin_up).limit = std::max(0.0, limit);
        m.scan = ScanChanges(limit);
        for (size_t k = 0; k < m.scan.size(); ++k) {
          const bool at_bound = k + 1 == m.scan.size() && m.scan[k] == limit;
          const double v = at_bound ? bound : gs.value * (1.0 + side * m.scan[k]);
          m.scan_keys.push_back(ev.Add(perturbed(i, v)));
        }
        searches.push_back(std::move(m));
      }
    }
    sample_keys.push_back(std::move(keys));
    r.gains.push_back(std::move(gs));
  }
  ev.Run();

  const Outcome& base = ev.At(point_key);
  r.values = base.objectives;
  r.settled = base.settled;
  r.scenarios = static_cast<long>(batch.size());
  std::vector<bool> held(tuner.constraints.size());
  for (size_t j = 0; j < tuner.constraints.size(); ++j) {
    held[j] = !(scoring.Excess(j, base.constraint_values[j]) > 0.0);
    if (!held[j]) r.feasible = false;
  }

  // Elasticities.
  for (size_t g = 0; g < r.gains.size(); ++g) {
    GainSensitivity& gs = r.gains[g];
    auto fill = [&](std::vector<SensitivitySample>& samples, const std::vector<GainsKey>& keys) {
      for (size_t k = 0; k < samples.size(); ++k) {
        SensitivitySample& smp = samples[k];
        const Outcome& o = ev.At(keys[k]);
        smp.objectives = o.objectives;
        smp.settled = o.settled;
        for (size_t j = 0; j < o.objectives.size(); ++j) {
          smp.elasticity.push_back(Relative(o.objectives[j], base.objectives[j], smp.step));
          const double a = std::fabs(smp.elasticity.back());
          if (std::isfinite(a) && a > gs.sharpness) {
            gs.sharpness = a;
            gs.sharpest_objective = r.objectives[j];
          }
        }
        smp.settled_elasticity = Relative(static_cast<double>(o.settled),
                                          static_cast<double>(base.settled), smp.step);
      }
    };
    fill(gs.down, sample_keys[g].down);
    fill(gs.up, sample_keys[g].up);
    if (gs.sharpness > 0.0 &&
        (r.sharpest < 0 || gs.sharpness > r.gains[static_cast<size_t>(r.sharpest)].sharpness)) {
      r.sharpest = static_cast<long>(g);
    }
  }

  // What breaks at an outcome, or "".
  auto broken = [&](const Outcome& o) -> std::string {
    if (o.settled < base.settled) {
      for (size_t s = 0; s < o.settled_each.size(); ++s) {
        if (base.settled_each[s] && !o.settled_each[s]) {
          return fmt::format("scenario {} no longer settles", batch.scenarios()[s].name);
        }
      }
      return fmt::format("{} of {} scenarios settle (the point: {})", o.settled, r.scenarios,
                         base.settled);
    }
    for (size_t j = 0; j < tuner.constraints.size(); ++j) {
      if (!held[j] || !(scoring.Excess(j, o.constraint_values[j]) > 0.0)) continue;
      const ConstraintSpec& c = tuner.constraints[j];
      std::string rule;
      if (c.has_min) rule = fmt::format("{} <= ", c.min);
      rule += c.metric;
      if (c.has_max) rule += fmt::format(" <= {}", c.max);
      // The value with 6 digits, or, when those read as the bound, the bound and the excess.
      const double v = o.constraint_values[j];
      const double bound = c.has_max && v > c.max ? c.max : c.min;
      std::string value = fmt::format("{:.6g}", v);
      if (value == fmt::format("{:.6g}", bound)) {
        value = fmt::format("{:.6g} {} {:.3g}", bound, v > bound ? "+" : "-", std::fabs(v - bound));
      }
      return fmt::format("constraint {} crossed ({})", rule, value);
    }
    return "";
  };
  auto margin_of = [&](const MarginSearch& m) -> SensitivityMargin& {
    GainSensitivity& gs = r.gains[m.gain];
    return m.side < 0 ? gs.margin_down : gs.margin_up;
  };
  auto value_at = [&](const MarginSearch& m, double change) {
    const GainSensitivity& gs = r.gains[m.gain];
    return gs.value * (1.0 + m.side * change);
  };

  // The scans: the first change that breaks.
  for (MarginSearch& m : searches) {
    double lo = 0.0;
    for (size_t k = 0; k < m.scan.size(); ++k) {
      if (!broken(ev.At(m.scan_keys[k])).empty()) {
        m.lo = lo;
        m.hi = m.scan[k];
        m.hi_key = m.scan_keys[k];
        m.active = true;
        break;
      }
      lo = m.scan[k];
    }
  }
  // Bisection, every active side advancing by one midpoint per batch.
  for (;;) {
    std::vector<std::pair<MarginSearch*, GainsKey>> round;
    for (MarginSearch& m : searches) {
      if (!m.active || !(m.hi - m.lo > options.margin_tolerance * m.hi)) continue;
      const double mid = 0.5 * (m.lo + m.hi);
      if (!(mid > m.lo && mid < m.hi)) continue;  // no double between them
      round.emplace_back(&m, ev.Add(perturbed(r.gains[m.gain].gain, value_at(m, mid))));
    }
    if (round.empty()) break;
    ev.Run();
    for (auto& [m, key] : round) {
      const double mid = 0.5 * (m->lo + m->hi);
      if (!broken(ev.At(key)).empty()) {
        m->hi = mid;
        m->hi_key = key;
      } else {
        m->lo = mid;
      }
    }
  }
  for (MarginSearch& m : searches) {
    if (!m.active) continue;
    SensitivityMargin& margin = margin_of(m);
    margin.broken = true;
    margin.change = m.hi;
    margin.safe = m.lo;
    const bool at_bound = m.hi == margin.limit;
    const GainSensitivity& gs = r.gains[m.gain];
    margin.gain = at_bound ? (m.side < 0 ? gs.min : gs.max) : value_at(m, m.hi);
    margin.what = broken(ev.At(m.hi_key));
  }
  r.evaluations = ev.count();
  return r;
}

}  // namespace ringtune
