#include "ringtune/tune/compare.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ringtune {

const char* VerdictName(Verdict v) {
  switch (v) {
    case Verdict::kGradient: return "gradient";
    case Verdict::kDamped: return "damped";
    case Verdict::kNoneFeasible: return "none feasible";
    case Verdict::kTie: break;
  }
  return "tie";
}

Verdict Winner(double gradient, double damped) {
  const double scale = std::max({std::fabs(gradient), std::fabs(damped), 1e-300});
  if (std::fabs(gradient - damped) <= 1e-9 * scale) return Verdict::kTie;
  return damped < gradient ? Verdict::kDamped : Verdict::kGradient;
}

Config FamilyConfig(const Config& base, bool gradient) {
  Config c = base;
  TunerSpec& t = c.tuner;
  const TunerSpec defaults;
  constexpr int kMu2 = 1, kVrefMax = 5;
  if (gradient) {
    // mu2 fixed at 0 (its bounds back to the default), the cap searched.
    t.has_bounds[kMu2] = defaults.has_bounds[kMu2];
    t.bounds[kMu2] = defaults.bounds[kMu2];
    t.is_fixed[kMu2] = true;
    t.fixed[kMu2] = 0.0;
    t.is_fixed[kVrefMax] = false;
    t.fixed[kVrefMax] = defaults.fixed[kVrefMax];
    t.has_bounds[kVrefMax] = true;
    t.bounds[kVrefMax] = base.compare.gradient_vref_max;
  } else {
    // No cap: vref_max fixed at +inf.
    t.has_bounds[kVrefMax] = defaults.has_bounds[kVrefMax];
    t.bounds[kVrefMax] = defaults.bounds[kVrefMax];
    t.is_fixed[kVrefMax] = true;
    t.fixed[kVrefMax] = kInf;
  }
  Resolve(&c);
  return c;
}

namespace {

ConfiguredPoint Configured(const Config& config, const Batch& batch, const Gains& g, int threads) {
  const Evaluation e = Evaluate(batch, config.aggregation, g, threads);
  ConfiguredPoint p;
  p.gains = g;
  Evaluation scored = e;
  Scoring(config.tuner).Score(&scored);
  p.objectives = scored.objectives;
  p.settled = e.settled;
  p.diverged = e.diverged;
  return p;
}

void BestOfFront(FamilySummary* f, size_t objectives) {
  f->best.assign(objectives, std::numeric_limits<double>::quiet_NaN());
  f->best_index.assign(objectives, -1);
  for (size_t i = 0; i < objectives; ++i) {
    double b = kInf;
    for (size_t k = 0; k < f->tuned.front.size(); ++k) {
      const FrontPoint& p = f->tuned.front[k];
      if (p.record.feasible && p.record.objectives[i] < b) {
        b = p.record.objectives[i];
        f->best_index[i] = static_cast<int>(k);
      }
    }
    if (std::isfinite(b)) f->best[i] = b;
  }
}

}  // namespace

CompareSummary Compare(
    const Config& config, const TuneOptions& options,
    const std::function<void(const Config& family_config, const char* name)>& on_family) {
  CompareSummary s;
  s.config = config;
  s.threads = options.threads > 0 ? options.threads : DefaultThreads();
  const size_t m = config.tuner.objectives.size();

  // 1. At the configured gains.
  const Batch batch(config);
  s.scenarios = static_cast<long>(batch.size());
  s.gradient.name = "gradient";
  s.damped.name = "damped";
  s.gradient.configured = Configured(config, batch, config.compare.gradient, s.threads);
  s.damped.configured = Configured(config, batch, config.compare.damped, s.threads);
  for (size_t i = 0; i < m; ++i) {
    s.configured_verdict.push_back(
        Winner(s.gradient.configured.objectives[i], s.damped.configured.objectives[i]));
  }

  // 2. Each family tuned with the same budget and seed.
  TuneOptions family_options = options;
  family_options.threads = s.threads;
  family_options.journal = nullptr;
  for (FamilySummary* f : {&s.gradient, &s.damped}) {
    const Config fc = FamilyConfig(config, f == &s.gradient);
    if (on_family) on_family(fc, f->name.c_str());
    f->tuned = Tune(fc, family_options);
    BestOfFront(f, m);
    if (f->tuned.partial) break;
  }
  for (size_t i = 0; i < m; ++i) {
    const double g = s.gradient.best.empty() ? std::nan("") : s.gradient.best[i];
    const double d = s.damped.best.empty() ? std::nan("") : s.damped.best[i];
    if (std::isnan(g) || std::isnan(d)) {
      s.tuned_verdict.push_back(std::isnan(g) && std::isnan(d)
                                    ? Verdict::kNoneFeasible
                                    : (std::isnan(g) ? Verdict::kDamped : Verdict::kGradient));
    } else {
      s.tuned_verdict.push_back(Winner(g, d));
    }
  }
  s.hypervolume_verdict = Winner(-s.gradient.tuned.hypervolume, -s.damped.tuned.hypervolume);
  return s;
}

}  // namespace ringtune
