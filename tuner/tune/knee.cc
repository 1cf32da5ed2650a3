// Normalisation, simplex-lattice weights, augmented Chebyshev scalarisation and the knee-point
// rule: what picks points of a front.
#include "ringtune/tune/pareto.h"

#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "ringtune/config/errors.h"

namespace ringtune {

// ---------------------------------------------------------------------------------------------
// Normalisation

Normalization NormalizationOf(const std::vector<std::vector<double>>& points) {
  if (points.empty()) throw InvalidArgument("NormalizationOf: empty set of points");
  const std::size_t m = points.front().size();
  if (m == 0) throw InvalidArgument("NormalizationOf: empty objective vector");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Normalization norm{std::vector<double>(m, nan), std::vector<double>(m, nan)};
  for (const std::vector<double>& p : points) {
    if (p.size() != m) throw InvalidArgument("NormalizationOf: vectors of different sizes");
    for (std::size_t i = 0; i < m; ++i) {
      if (std::isnan(p[i])) continue;
      if (std::isnan(norm.ideal[i]) || p[i] < norm.ideal[i]) norm.ideal[i] = p[i];
      if (std::isnan(norm.nadir[i]) || p[i] > norm.nadir[i]) norm.nadir[i] = p[i];
    }
  }
  return norm;
}

std::vector<double> Normalize(const std::vector<double>& f, const Normalization& norm) {
  if (f.size() != norm.ideal.size() || f.size() != norm.nadir.size()) {
    throw InvalidArgument("Normalize: sizes of f (" + std::to_string(f.size()) +
                                "), ideal (" + std::to_string(norm.ideal.size()) +
                                ") and nadir (" + std::to_string(norm.nadir.size()) +
                                ") differ");
  }
  std::vector<double> out(f.size(), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double width = norm.nadir[i] - norm.ideal[i];
    if (!std::isfinite(width) || width < 0.0) {
      throw InvalidArgument("Normalize: objective " + std::to_string(i) +
                                  " has a negative or non-finite range (ideal " +
                                  std::to_string(norm.ideal[i]) + ", nadir " +
                                  std::to_string(norm.nadir[i]) + ")");
    }
    out[i] = (width == 0.0) ? 0.0 : (f[i] - norm.ideal[i]) / width;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Scalarisation

std::vector<std::vector<double>> SimplexLatticeWeights(int m, int h) {
  if (m < 1 || h < 1) {
    throw InvalidArgument("SimplexLatticeWeights: need m >= 1 and h >= 1, got m = " +
                                std::to_string(m) + ", h = " + std::to_string(h));
  }
  // count = C(h + m - 1, m - 1), computed incrementally with an overflow guard.
  long double count = 1.0L;
  for (int j = 1; j < m; ++j) {
    count = count * static_cast<long double>(h + j) / static_cast<long double>(j);
    if (count > static_cast<long double>(kMaxLatticeWeights) + 0.5L) {
      throw InvalidArgument("SimplexLatticeWeights: more than " +
                                  std::to_string(kMaxLatticeWeights) + " weight vectors for m = " +
                                  std::to_string(m) + ", h = " + std::to_string(h));
    }
  }
  std::vector<std::vector<double>> out;
  out.reserve(static_cast<std::size_t>(count + 0.5L));
  // Enumerate compositions k of h in lexicographically decreasing order.
  std::vector<int> k(static_cast<std::size_t>(m), 0);
  k[0] = h;
  const double hd = static_cast<double>(h);
  while (true) {
    std::vector<double> w(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) w[i] = static_cast<double>(k[i]) / hd;
    out.push_back(std::move(w));
    // Next: the rightmost position i < m-1 with k[i] > 0 gives one unit to position i+1, and
    // everything to the right of i+1 is gathered into i+1.
    int i = m - 2;
    while (i >= 0 && k[i] == 0) --i;
    if (i < 0) break;
    --k[i];
    int rest = 1;
    for (int j = i + 1; j < m; ++j) {
      rest += k[j];
      k[j] = 0;
    }
    k[i + 1] = rest;
  }
  return out;
}

double AugmentedChebyshev(const std::vector<double>& fnorm, const std::vector<double>& w,
                          double rho) {
  if (fnorm.empty() || fnorm.size() != w.size()) {
    throw InvalidArgument("AugmentedChebyshev: sizes of f (" +
                                std::to_string(fnorm.size()) + ") and w (" +
                                std::to_string(w.size()) + ") must be equal and non-zero");
  }
  double max_term = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t i = 0; i < fnorm.size(); ++i) {
    const double t = w[i] * fnorm[i];
    if (t > max_term || std::isnan(t)) max_term = t;
    sum += t;
  }
  return max_term + rho * sum;
}

// ---------------------------------------------------------------------------------------------
// Knee

int KneeIndex(const std::vector<std::vector<double>>& normalized_front) {
  int best = -1;
  double best_d2 = 0.0;
  for (std::size_t i = 0; i < normalized_front.size(); ++i) {
    const std::vector<double>& p = normalized_front[i];
    if (p.size() != normalized_front.front().size()) {
      throw InvalidArgument("KneeIndex: points of different sizes");
    }
    double d2 = 0.0;  // squared distance: same minimiser, no sqrt
    for (double v : p) d2 += v * v;
    if (std::isnan(d2)) continue;
    if (best < 0 || d2 < best_d2) {
      best = static_cast<int>(i);
      best_d2 = d2;
    }
  }
  return best;
}

}  // namespace ringtune
