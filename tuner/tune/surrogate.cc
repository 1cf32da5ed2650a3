#include "ringtune/tune/surrogate.h"

#include <cmath>
#include <cstddef>
#include <utility>

namespace ringtune {

namespace {

double Cubed(double r) { return r * r * r; }

double Distance(const double* a, const double* b, int d) {
  double s = 0.0;
  for (int i = 0; i < d; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(s);
}

}  // namespace

bool RbfSurrogate::Fit(const std::vector<std::vector<double>>& x,
                       const std::vector<std::vector<double>>& y) {
  *this = RbfSurrogate();
  const int n = static_cast<int>(x.size());
  if (n == 0 || y.size() != x.size()) return false;
  const int d = static_cast<int>(x.front().size());
  const int m = static_cast<int>(y.front().size());
  if (d == 0 || m == 0 || n < d + 2) return false;
  for (int k = 0; k < n; ++k) {
    if (static_cast<int>(x[k].size()) != d || static_cast<int>(y[k].size()) != m) return false;
    for (double v : x[k]) {
      if (!std::isfinite(v)) return false;
    }
    for (double v : y[k]) {
      if (!std::isfinite(v)) return false;
    }
  }
  // The system [Phi P; P^T 0] [lambda; c] = [y; 0], with P = [1 x], and m right-hand sides.
  const int size = n + d + 1;
  const int cols = size + m;  // the augmented matrix
  std::vector<double> a(static_cast<size_t>(size) * cols, 0.0);
  auto at = [&](int r, int c) -> double& { return a[static_cast<size_t>(r) * cols + c]; };
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) at(r, c) = Cubed(Distance(x[r].data(), x[c].data(), d));
    at(r, n) = 1.0;
    at(n, r) = 1.0;
    for (int i = 0; i < d; ++i) {
      at(r, n + 1 + i) = x[r][i];
      at(n + 1 + i, r) = x[r][i];
    }
    for (int j = 0; j < m; ++j) at(r, size + j) = y[r][j];
  }
  // Gaussian elimination with partial pivoting, then back substitution.
  double scale = 0.0;
  for (double v : a) scale = std::fmax(scale, std::fabs(v));
  const double tiny = 1e-13 * (scale > 0.0 ? scale : 1.0);
  for (int c = 0; c < size; ++c) {
    int pivot = c;
    for (int r = c + 1; r < size; ++r) {
      if (std::fabs(at(r, c)) > std::fabs(at(pivot, c))) pivot = r;
    }
    if (!(std::fabs(at(pivot, c)) > tiny)) return false;
    if (pivot != c) {
      for (int k = c; k < cols; ++k) std::swap(at(c, k), at(pivot, k));
    }
    const double inv = 1.0 / at(c, c);
    for (int r = c + 1; r < size; ++r) {
      const double f = at(r, c) * inv;
      if (f == 0.0) continue;
      for (int k = c; k < cols; ++k) at(r, k) -= f * at(c, k);
    }
  }
  std::vector<double> sol(static_cast<size_t>(size) * m);
  for (int j = 0; j < m; ++j) {
    for (int r = size - 1; r >= 0; --r) {
      double s = at(r, size + j);
      for (int k = r + 1; k < size; ++k) s -= at(r, k) * sol[static_cast<size_t>(k) * m + j];
      sol[static_cast<size_t>(r) * m + j] = s / at(r, r);
    }
  }
  for (double v : sol) {
    if (!std::isfinite(v)) return false;
  }
  n_ = n;
  d_ = d;
  m_ = m;
  centers_.resize(static_cast<size_t>(n) * d);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < d; ++i) centers_[static_cast<size_t>(k) * d + i] = x[k][i];
  }
  lambda_.assign(sol.begin(), sol.begin() + static_cast<long>(n) * m);
  tail_.assign(sol.begin() + static_cast<long>(n) * m, sol.end());
  return true;
}

void RbfSurrogate::Predict(const double* x, double* out) const {
  for (int j = 0; j < m_; ++j) out[j] = tail_[j];
  for (int i = 0; i < d_; ++i) {
    for (int j = 0; j < m_; ++j) out[j] += tail_[static_cast<size_t>(1 + i) * m_ + j] * x[i];
  }
  for (int k = 0; k < n_; ++k) {
    const double phi = Cubed(Distance(x, &centers_[static_cast<size_t>(k) * d_], d_));
    for (int j = 0; j < m_; ++j) out[j] += lambda_[static_cast<size_t>(k) * m_ + j] * phi;
  }
}

std::vector<double> RbfSurrogate::Predict(const std::vector<double>& x) const {
  std::vector<double> out(m_);
  Predict(x.data(), out.data());
  return out;
}

}  // namespace ringtune
