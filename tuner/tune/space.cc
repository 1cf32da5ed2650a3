#include "ringtune/tune/space.h"

#include <algorithm>
#include <cmath>
#include <cstring>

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
    min_.push_back(b.min);
    max_.push_back(b.max);
  }
}

Gains SearchSpace::Decode(const double* y) const {
  Gains g = base_;
  for (int j = 0; j < dim(); ++j) {
    double x;
    if (!(y[j] > lower_[j])) {
      x = min_[j];  // also a NaN coordinate
    } else if (!(y[j] < upper_[j])) {
      x = max_[j];
    } else {
      // exp(log(max)) may round past max: clamp in the gain's units too.
      x = std::min(std::max(log_[j] ? std::exp(y[j]) : y[j], min_[j]), max_[j]);
    }
    SetGain(&g, free_[j], x);
  }
  return g;
}

bool SearchSpace::Contains(const Gains& g) const {
  size_t next = 0;
  for (int i = 0; i < kNumGains; ++i) {
    const double x = GainAt(g, i);
    if (next < free_.size() && free_[next] == i) {
      if (!(x >= min_[next] && x <= max_[next])) return false;
      ++next;
      continue;
    }
    const double b = GainAt(base_, i);
    if (std::memcmp(&x, &b, sizeof x) != 0) return false;
  }
  return true;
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
