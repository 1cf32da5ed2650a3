#include "ringtune/objectives/residuals.h"

#include "core/lane_math.h"

#include <algorithm>
#include <cmath>

namespace ringtune {

namespace {
long StrideOf(const ResidualSettings& rs, const SimSettings& sim) {
  return std::max(1L, std::lround(rs.sample_every / sim.dt));
}
}  // namespace

int ResidualCount(const ResidualSettings& rs, const SimSettings& sim) {
  return static_cast<int>(sim.Steps() / StrideOf(rs, sim) + 1) + 2;
}

ResidualAccumulator::ResidualAccumulator(const ResidualSettings& rs, const Plant& plant,
                                         double* out)
    : rs_(rs),
      dt_(plant.sim.dt),
      T_(plant.sim.T),
      radius_(plant.ring.radius),
      stride_(StrideOf(rs, plant.sim)),
      k_count_(ResidualCount(rs, plant.sim) - 2),
      ubar_(plant.controller.ubar),
      out_(out) {
  std::fill(out_, out_ + k_count_ + 2, 0.0);
}

long ResidualAccumulator::saturation_steps() const { return std::lround(T_ / dt_); }

void ResidualAccumulator::operator()(const Sample& s) {
  if (s.k % stride_ == 0) {
    const long j = s.k / stride_;
    if (j < k_count_) out_[j] = s.ring_error;
  }
  if (s.k < saturation_steps()) {
    for (int i = 0; i < 3; ++i) {
      const double excess = std::max(0.0, std::fabs(s.out.ud[i]) / ubar_[i] - 1.0);
      sat_sum_ += excess * excess;
    }
  }
  if (!std::isfinite(s.ring_error)) finite_ = false;
}

void ResidualAccumulator::Finish(const SimStatus& status, const Metrics& metrics) {
  // Tracking: sample j at t_j = (j stride) dt against e(0) exp(-t_j / tau).
  const double e0 = out_[0];
  for (long j = 0; j < k_count_; ++j) {
    const double t = static_cast<double>(j * stride_) * dt_;
    const double desired = e0 * lane::Exp(-t / rs_.decay_time);
    out_[j] = rs_.weight_tracking * std::max(0.0, out_[j] - desired) /
              (radius_ * std::sqrt(static_cast<double>(k_count_)));
  }
  double* sat = out_ + k_count_;
  double* f2 = out_ + k_count_ + 1;
  *sat = rs_.weight_saturation * std::sqrt(dt_ / T_ * sat_sum_);
  *f2 = rs_.weight_f2 * std::sqrt(metrics.f2_oscillation_energy / T_) / (radius_ * radius_);
  bool ok = finite_ && !status.diverged() && !metrics.diverged;
  for (int j = 0; j < k_count_ + 2 && ok; ++j) ok = std::isfinite(out_[j]);
  if (ok) return;
  for (int j = 0; j < k_count_; ++j) out_[j] = rs_.weight_tracking * kResidualPenalty;
  *sat = rs_.weight_saturation * kResidualPenalty;
  *f2 = rs_.weight_f2 * kResidualPenalty;
}

}  // namespace ringtune
