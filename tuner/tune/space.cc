#include "ringtune/tune/space.h"

#include <algorithm>
#include <cmath>

namespace ringtune {


SearchSpace::SearchSpace(const TunerSpec& t, const Gains& config_gains) : base_(config_gains) {
  for (int i = 0; i < kNumGains; ++i) {
    if (t.is_fixed[i]) {
      SetGain(&base_, i, t.fixed[i]);
      continue;
    }
    if (!t.has_bounds[i]) continue;
    const GainBounds& b = t.bounds[i];
    if (b.min == b.max) {
      SetGain(&base_, i, b.min);
      continue;
    }
    free_.push_back(i);
    log_.push_back(b.log);
    lower_.push_back(b.log ? std::log(b.min) : b.min);
    upper_.push_back(b.log ? std::log(b.max) : b.max);
  }
}

Gains SearchSpace::Decode(const double* y) const {
  Gains g = base_;
  for (int j = 0; j < dim(); ++j) {
    const double v = std::min(std::max(y[j], lower_[j]), upper_[j]);
    SetGain(&g, free_[j], log_[j] ? std::exp(v) : v);
  }
  return g;
}

std::vector<double> SearchSpace::Encode(const Gains& g) const {
  std::vector<double> y(dim());
  for (int j = 0; j < dim(); ++j) {
    const double x = GainAt(g, free_[j]);
    double v = log_[j] ? std::log(std::max(x, 1e-300)) : x;
    if (!std::isfinite(v)) v = upper_[j];
    y[j] = std::min(std::max(v, lower_[j]), upper_[j]);
  }
  return y;
}

}  // namespace ringtune
