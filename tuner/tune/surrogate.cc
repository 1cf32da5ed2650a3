#include "tuner/tune/surrogate.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

namespace ringtune {

namespace {

double Cubed(double r) { return r * r * r; }


/// row[k] -= f[0] from[0][k], then -= f[1] from[1][k], ..., for k in [begin, end): each
/// element's subtractions in that order (so the same bits as one source row at a time), four
/// source rows per pass, so that the element is loaded and stored once per four.
__attribute__((always_inline)) inline void SubtractRows(double* __restrict row, const double* f,
                                                        const double* const* from, int q,
                                                        int begin, int end) {
  int i = 0;
  for (; i + 4 <= q; i += 4) {
    const double f0 = f[i], f1 = f[i + 1], f2 = f[i + 2], f3 = f[i + 3];
    const double* __restrict a0 = from[i];
    const double* __restrict a1 = from[i + 1];
    const double* __restrict a2 = from[i + 2];
    const double* __restrict a3 = from[i + 3];
    for (int k = begin; k < end; ++k) {
      row[k] = (((row[k] - f0 * a0[k]) - f1 * a1[k]) - f2 * a2[k]) - f3 * a3[k];
    }
  }
  for (; i < q; ++i) {
    const double fi = f[i];
    const double* __restrict a = from[i];
    for (int k = begin; k < end; ++k) row[k] -= fi * a[k];
  }
}

/// Builds the system [Phi P; P^T 0] [lambda; c] = [y; 0] (P = [1 x]) of the points x scaled
/// coordinate-wise by `scales` (none: 1), with the m outputs y as right-hand sides and, when
/// `inverse_diagonal` is not null, the identity's first `probes` columns too, and solves it by
/// Gaussian elimination with partial pivoting in a fixed order. `sol` gets the (n + d + 1) x m
/// solution, row-major; `inverse_diagonal` the first `probes` diagonal entries of the system's
/// inverse. False if the system is singular or the solution not finite.
///
/// Cloned for AVX-512 and AVX2, chosen at load time by the CPU: the vectorised loops are
/// element-wise (a row minus a multiple of another, with -ffp-contract=off so never fused) and
/// the sums stay sequential, so the wider vectors change the speed and not one bit of the
/// result. Checked for the unblocked elimination by building it for SSE2, AVX2 and AVX-512;
/// for this one by RbfSurrogate.TheBlockedEliminationGivesThePlainOnesBits, whose plain
/// reference is built without clones, so on an AVX2 or AVX-512 CPU it compares that clone
/// with the baseline instruction set.
///
/// The identity's columns are `lazy` (Solve() below): column j is exactly +0 in every row but
/// row j's 1 until row j becomes a pivot (an earlier pivot row holds +0 there, and
/// a - f * (+0) is a for a finite multiplier f), so it takes part in the elimination only from
/// that step on. Lazily, the columns are stored in the order their rows become pivots, from
/// that step on, and each step updates only those stored so far: the same operations on the
/// same values, less the ones that leave +0 or 1 unchanged. A non-finite multiplier (f * 0 is
/// NaN) returns false with *poisoned set, and Solve() eliminates again without it.
__attribute__((target_clones("avx512f", "avx2", "default")))
bool SolveWith(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y,
               const std::vector<double>* scales, std::vector<double>* sol,
               std::vector<double>* inverse_diagonal, int probes, bool lazy, bool* poisoned) {
  const int n = static_cast<int>(x.size());
  const int d = static_cast<int>(x.front().size());
  const int m = static_cast<int>(y.front().size());
  const int size = n + d + 1;
  const int extra = inverse_diagonal != nullptr ? probes : 0;
  const int cols = size + m + extra;  // the augmented matrix
  std::vector<double> a(static_cast<size_t>(size) * cols, 0.0);
  auto at = [&](int r, int c) -> double& { return a[static_cast<size_t>(r) * cols + c]; };
  std::vector<double> xs(static_cast<size_t>(n) * d);
  for (int r = 0; r < n; ++r) {
    for (int i = 0; i < d; ++i) {
      xs[static_cast<size_t>(r) * d + i] = scales != nullptr ? (*scales)[i] * x[r][i] : x[r][i];
    }
  }
  const double* row = xs.data();
  // The RBF block, row r's entries beyond the diagonal computed and mirrored (|a - b| and
  // |b - a| are the same bits; the diagonal is |0|^3 = +0). Each squared distance sums its
  // coordinates' squares in coordinate order (as Predict() does), over a column of the
  // transposed points at a time.
  {
    std::vector<double> xt(static_cast<size_t>(d) * n), s2(static_cast<size_t>(n));
    for (int r = 0; r < n; ++r) {
      for (int i = 0; i < d; ++i) xt[static_cast<size_t>(i) * n + r] = row[r * d + i];
    }
    for (int r = 0; r < n; ++r) {
      double* __restrict sum = s2.data();
      for (int c = r + 1; c < n; ++c) sum[c] = 0.0;
      for (int i = 0; i < d; ++i) {
        const double* __restrict col = &xt[static_cast<size_t>(i) * n];
        const double xr = col[r];
        for (int c = r + 1; c < n; ++c) {
          const double t = xr - col[c];
          sum[c] += t * t;
        }
      }
      for (int c = r + 1; c < n; ++c) {
        const double v = Cubed(std::sqrt(sum[c]));
        at(r, c) = v;
        at(c, r) = v;
      }
    }
  }
  for (int r = 0; r < n; ++r) {
    at(r, n) = 1.0;
    at(n, r) = 1.0;
    for (int i = 0; i < d; ++i) {
      at(r, n + 1 + i) = row[r * d + i];
      at(n + 1 + i, r) = row[r * d + i];
    }
    for (int j = 0; j < m; ++j) at(r, size + j) = y[r][j];
    if (r < extra && !lazy) at(r, size + m + r) = 1.0;
  }
  // Lazily: row r's original index, the identity column stored for original row j, and how
  // many are stored (the columns beyond are +0 in every row).
  std::vector<int> original(static_cast<size_t>(size));
  for (int r = 0; r < size; ++r) original[static_cast<size_t>(r)] = r;
  std::vector<int> stored_at(static_cast<size_t>(extra), 0);
  int stored = lazy ? 0 : extra;
  auto live = [&] { return size + m + stored; };  // the columns that can be nonzero
  // Gaussian elimination with partial pivoting, then back substitution.
  // The largest |entry|, in eight lanes: the entries are never NaN, so any order gives it.
  double scale = 0.0;
  {
    double lane[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (int r = 0; r < size; ++r) {
      const double* __restrict a_r = &at(r, 0);
      int c = 0;
      for (; c + 8 <= size + m; c += 8) {
        for (int l = 0; l < 8; ++l) {
          const double v = std::fabs(a_r[c + l]);
          lane[l] = v > lane[l] ? v : lane[l];
        }
      }
      for (; c < size + m; ++c) {
        const double v = std::fabs(a_r[c]);
        scale = v > scale ? v : scale;
      }
    }
    for (double v : lane) scale = v > scale ? v : scale;
  }
  const double tiny = 1e-13 * (scale > 0.0 ? scale : 1.0);
  // Blocked by panels of kPanel columns, with every element's sequence of operations that of
  // the plain elimination (for c = 0, 1, ...: a_rk -= f_rc a_ck, skipped where f_rc = 0), so
  // the same bits, with the trailing matrix streamed once per panel instead of once per
  // column. Within a panel, each step updates the panel's own columns at once (the next
  // pivot is chosen from them) and keeps its multiplier f_rc in place of a_rc, which the plain
  // elimination leaves as an unused residual; a row swap moves those multipliers with the
  // row. After the panel, each row's columns beyond it get the panel's updates in step order:
  // the panel's pivot rows first, in order, since a later row's updates read them.
  constexpr int kPanel = 8;
  for (int c0 = 0; c0 < size; c0 += kPanel) {
    const int c1 = std::min(size, c0 + kPanel);
    for (int c = c0; c < c1; ++c) {
      int pivot = c;
      for (int r = c + 1; r < size; ++r) {
        if (std::fabs(at(r, c)) > std::fabs(at(pivot, c))) pivot = r;
      }
      if (!(std::fabs(at(pivot, c)) > tiny)) return false;
      if (pivot != c) {
        for (int k = c0, end = live(); k < end; ++k) std::swap(at(c, k), at(pivot, k));
        std::swap(original[static_cast<size_t>(c)], original[static_cast<size_t>(pivot)]);
      }
      const int o = original[static_cast<size_t>(c)];
      if (lazy && o < extra) {  // row o's identity column joins: its 1, +0 elsewhere
        stored_at[static_cast<size_t>(o)] = stored;
        at(c, size + m + stored) = 1.0;
        ++stored;
      }
      const double inv = 1.0 / at(c, c);
      for (int r = c + 1; r < size; ++r) {
        const double f = at(r, c) * inv;
        at(r, c) = f;
        if (lazy && !std::isfinite(f)) {
          *poisoned = true;
          return false;
        }
        if (f == 0.0) continue;
        for (int k = c + 1; k < c1; ++k) at(r, k) -= f * at(c, k);
      }
    }
    for (int r = c0 + 1; r < size; ++r) {
      double* row_r = &at(r, 0);
      double f[kPanel];
      const double* from[kPanel];
      int q = 0;
      for (int c = c0; c < std::min(r, c1); ++c) {
        if (row_r[c] == 0.0) continue;
        f[q] = row_r[c];
        from[q++] = &at(c, 0);
      }
      SubtractRows(row_r, f, from, q, c1, live());
    }
  }
  const int rhs = m + extra;
  // Row by row from the bottom, every right-hand side at once: for each of them the sum is
  // the same sequence, b_r - a_r,r+1 x_r+1 - a_r,r+2 x_r+2 - ..., as one column at a time.
  std::vector<double> all(static_cast<size_t>(size) * rhs);
  for (int r = size - 1; r >= 0; --r) {
    double* out = &all[static_cast<size_t>(r) * rhs];
    for (int j = 0; j < rhs; ++j) out[j] = at(r, size + j);
    for (int k = r + 1; k < size; k += kPanel) {  // kPanel rows at a time, in order
      double f[kPanel];
      const double* from[kPanel];
      int q = 0;
      for (; q < kPanel && k + q < size; ++q) {
        f[q] = at(r, k + q);
        from[q] = &all[static_cast<size_t>(k + q) * rhs];
      }
      SubtractRows(out, f, from, q, 0, rhs);
    }
    const double pivot = at(r, r);
    for (int j = 0; j < rhs; ++j) out[j] /= pivot;
  }
  for (double v : all) {
    if (!std::isfinite(v)) return false;
  }
  sol->assign(static_cast<size_t>(size) * m, 0.0);
  for (int r = 0; r < size; ++r) {
    for (int j = 0; j < m; ++j) {
      (*sol)[static_cast<size_t>(r) * m + j] = all[static_cast<size_t>(r) * rhs + j];
    }
  }
  if (inverse_diagonal != nullptr) {
    inverse_diagonal->resize(static_cast<size_t>(extra));
    for (int r = 0; r < extra; ++r) {
      const int column = lazy ? stored_at[static_cast<size_t>(r)] : r;
      (*inverse_diagonal)[static_cast<size_t>(r)] =
          all[static_cast<size_t>(r) * rhs + m + column];
    }
  }
  return true;
}

/// SolveWith(), the identity's columns lazily unless a multiplier is not finite.
bool Solve(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y,
           const std::vector<double>* scales, std::vector<double>* sol,
           std::vector<double>* inverse_diagonal, int probes) {
  bool poisoned = false;
  const bool lazy = inverse_diagonal != nullptr && probes > 0;
  if (SolveWith(x, y, scales, sol, inverse_diagonal, probes, lazy, &poisoned)) return true;
  return poisoned && SolveWith(x, y, scales, sol, inverse_diagonal, probes, false, &poisoned);
}

/// Whether Fit() can take these data at all: sizes, finiteness, enough points.
bool Fittable(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y) {
  const size_t n = x.size();
  if (n == 0 || y.size() != n) return false;
  const size_t d = x.front().size();
  const size_t m = y.front().size();
  if (d == 0 || m == 0 || n < d + 2) return false;
  for (size_t k = 0; k < n; ++k) {
    if (x[k].size() != d || y[k].size() != m) return false;
    for (double v : x[k]) {
      if (!std::isfinite(v)) return false;
    }
    for (double v : y[k]) {
      if (!std::isfinite(v)) return false;
    }
  }
  return true;
}

}  // namespace

bool RbfSurrogate::Fit(const std::vector<std::vector<double>>& x,
                       const std::vector<std::vector<double>>& y) {
  return Fit(x, y, std::vector<double>());
}

bool RbfSurrogate::Fit(const std::vector<std::vector<double>>& x,
                       const std::vector<std::vector<double>>& y,
                       const std::vector<double>& scales) {
  *this = RbfSurrogate();
  if (!Fittable(x, y)) return false;
  const int n = static_cast<int>(x.size());
  const int d = static_cast<int>(x.front().size());
  const int m = static_cast<int>(y.front().size());
  if (!scales.empty()) {
    if (static_cast<int>(scales.size()) != d || d > kMaxRbfDimension) return false;
    for (double w : scales) {
      if (!(w > 0.0) || !std::isfinite(w)) return false;
    }
  }
  std::vector<double> sol;
  if (!Solve(x, y, scales.empty() ? nullptr : &scales, &sol, nullptr, 0)) return false;
  n_ = n;
  d_ = d;
  m_ = m;
  scales_ = scales;
  centers_.resize(static_cast<size_t>(n) * d);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < d; ++i) {
      centers_[static_cast<size_t>(k) * d + i] = scales.empty() ? x[k][i] : scales[i] * x[k][i];
    }
  }
  centers_t_.resize(centers_.size());
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < d; ++i) {
      centers_t_[static_cast<size_t>(i) * n + k] = centers_[static_cast<size_t>(k) * d + i];
    }
  }
  lambda_.assign(sol.begin(), sol.begin() + static_cast<long>(n) * m);
  tail_.assign(sol.begin() + static_cast<long>(n) * m, sol.end());
  return true;
}

double RbfSurrogate::LeaveOneOutError(const std::vector<std::vector<double>>& x,
                                      const std::vector<std::vector<double>>& y,
                                      const std::vector<double>& scales, size_t probes) {
  const double inf = std::numeric_limits<double>::infinity();
  if (!Fittable(x, y) || x.size() < x.front().size() + 3) return inf;
  if (!scales.empty() && scales.size() != x.front().size()) return inf;
  const size_t n = probes == 0 ? x.size() : std::min(probes, x.size());
  std::vector<double> sol, diagonal;
  if (!Solve(x, y, scales.empty() ? nullptr : &scales, &sol, &diagonal, static_cast<int>(n))) {
    return inf;
  }
  const size_t m = y.front().size();
  double total = 0.0;
  for (size_t j = 0; j < m; ++j) {
    double mean = 0.0;
    for (size_t k = 0; k < n; ++k) mean += y[k][j];
    mean /= static_cast<double>(n);
    double variance = 0.0, squared = 0.0;
    for (size_t k = 0; k < n; ++k) {
      variance += (y[k][j] - mean) * (y[k][j] - mean);
      // Rippa: the interpolant without point k misses it by lambda_k / (A^-1)_kk.
      const double e = sol[k * m + j] / diagonal[k];
      squared += e * e;
    }
    if (!std::isfinite(squared)) return inf;
    total += squared / std::fmax(variance, 1e-300);
  }
  return total;
}

std::vector<double> LearnRbfScales(const std::vector<std::vector<double>>& x,
                                   const std::vector<std::vector<double>>& y,
                                   std::vector<double> start, const std::vector<double>& steps,
                                   size_t probes) {
  if (x.empty()) return start;
  if (start.size() != x.front().size()) start.assign(x.front().size(), 1.0);
  double best = RbfSurrogate::LeaveOneOutError(x, y, start, probes);
  if (!std::isfinite(best)) return start;
  for (double step : steps) {
    const double up = std::exp2(step);
    for (size_t i = 0; i < start.size(); ++i) {
      for (double f : {up, 1.0 / up}) {
        std::vector<double> trial = start;
        trial[i] *= f;
        if (!(trial[i] >= kMinRbfScale && trial[i] <= kMaxRbfScale)) continue;
        const double e = RbfSurrogate::LeaveOneOutError(x, y, trial, probes);
        if (e < best) {
          best = e;
          start = std::move(trial);
          break;
        }
      }
    }
  }
  return start;
}

void RbfSurrogate::Predict(const double* x_in, double* out) const {
  double scaled[kMaxRbfDimension];
  const double* x = x_in;
  if (!scales_.empty()) {
    for (int i = 0; i < d_; ++i) scaled[i] = scales_[static_cast<size_t>(i)] * x_in[i];
    x = scaled;
  }
  for (int j = 0; j < m_; ++j) out[j] = tail_[j];
  for (int i = 0; i < d_; ++i) {
    for (int j = 0; j < m_; ++j) out[j] += tail_[static_cast<size_t>(1 + i) * m_ + j] * x[i];
  }
  // The centres' |x - x_k|^3 a chunk at a time, each squared distance summed in coordinate
  // order (as the fit's matrix does) over the transposed centres, then added in centre order.
  constexpr int kChunk = 64;
  double phi[kChunk];
  for (int k0 = 0; k0 < n_; k0 += kChunk) {
    const int len = std::min(kChunk, n_ - k0);
    for (int c = 0; c < len; ++c) phi[c] = 0.0;
    for (int i = 0; i < d_; ++i) {
      const double* __restrict col = &centers_t_[static_cast<size_t>(i) * n_ + k0];
      const double xi = x[i];
      for (int c = 0; c < len; ++c) {
        const double t = xi - col[c];
        phi[c] += t * t;
      }
    }
    for (int c = 0; c < len; ++c) phi[c] = Cubed(std::sqrt(phi[c]));
    for (int c = 0; c < len; ++c) {
      const double* lambda = &lambda_[static_cast<size_t>(k0 + c) * m_];
      for (int j = 0; j < m_; ++j) out[j] += lambda[j] * phi[c];
    }
  }
}

std::vector<double> RbfSurrogate::Predict(const std::vector<double>& x) const {
  std::vector<double> out(m_);
  Predict(x.data(), out.data());
  return out;
}

}  // namespace ringtune
