// A cubic radial-basis surrogate of the objectives, the refinement's screen for candidates.
//
//   s(x) = sum_k lambda_k |x - x_k|^3 + c_0 + c . x,
// with sum_k lambda_k = 0 and sum_k lambda_k x_k = 0 (Powell's cubic RBF with a linear tail,
// the surrogate of Regis and Shoemaker's stochastic RBF search). It interpolates its points
// exactly, reproduces linear functions exactly, and needs no hyperparameter. Several outputs
// share one factorisation of the (n + d + 1)-square system, solved by Gaussian elimination
// with partial pivoting in a fixed order: the fit is bit-identical wherever it runs.
//
// The distance may be anisotropic: Fit(x, y, scales) interpolates over the coordinates
// scales_i * x_i, and LearnRbfScales picks those scales by the leave-one-out error (Rippa's
// closed form, one factorisation per trial), a cheap stand-in for the length scales a Gaussian
// process would fit by its likelihood.
#pragma once

#include <cstddef>
#include <vector>

namespace ringtune {

/// Largest dimension Predict() handles with scales (the tuner has at most 6 gains).
constexpr int kMaxRbfDimension = 16;
/// The range LearnRbfScales keeps each scale in.
constexpr double kMinRbfScale = 1.0 / 64.0;
constexpr double kMaxRbfScale = 64.0;

class RbfSurrogate {
 public:
  /// Fits the n points x (each of dimension d) to the values y (each of m outputs). False, with
  /// the surrogate left empty, when there are fewer than d + 2 points, the sizes disagree, a
  /// value is not finite, or the system is singular (e.g. repeated or affinely dependent
  /// points).
  bool Fit(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y);
  /// Fit() over the coordinates scales_i * x_i (scales empty: all 1; else d positive finite
  /// factors, at most kMaxRbfDimension of them). Predict() takes unscaled points.
  bool Fit(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y,
           const std::vector<double>& scales);

  /// The sum over outputs of the mean squared leave-one-out error, each divided by its
  /// output's variance, of the interpolant over scales_i * x_i: for point k and output j the
  /// error is lambda_kj / (A^-1)_kk (Rippa 1999), A the fitted system. Only the first `probes`
  /// points are left out in turn (0: all), each from the fit to all the others, which spares
  /// the rest of A^-1's columns. Infinity if the data cannot be fitted (see Fit()) or have
  /// fewer than d + 3 points.
  static double LeaveOneOutError(const std::vector<std::vector<double>>& x,
                                 const std::vector<std::vector<double>>& y,
                                 const std::vector<double>& scales, size_t probes = 0);

  bool empty() const { return n_ == 0; }
  int dimension() const { return d_; }
  int outputs() const { return m_; }

  /// The m predicted outputs at x (of dimension d), into out. Requires a fitted surrogate.
  void Predict(const double* x, double* out) const;
  std::vector<double> Predict(const std::vector<double>& x) const;

 private:
  int n_ = 0, d_ = 0, m_ = 0;
  std::vector<double> scales_;   ///< empty, or d factors of the coordinates
  std::vector<double> centers_;    ///< n * d, row-major
  std::vector<double> centers_t_;  ///< the same, transposed: d * n
  std::vector<double> lambda_;   ///< n * m: the RBF weights of each output
  std::vector<double> tail_;     ///< (d + 1) * m: c_0, then c, of each output
};

/// Coordinate scales that lower RbfSurrogate::LeaveOneOutError(x, y, .), by a coordinate
/// search from `start` (wrong size: all 1): for each step h in `steps`, in turn, every
/// coordinate's scale is multiplied by 2^h or else 2^-h when that lowers the error, within
/// [kMinRbfScale, kMaxRbfScale]. The error is LeaveOneOutError(x, y, ., probes).
/// Deterministic; returns `start` if nothing lowers the error.
std::vector<double> LearnRbfScales(const std::vector<std::vector<double>>& x,
                                   const std::vector<std::vector<double>>& y,
                                   std::vector<double> start, const std::vector<double>& steps,
                                   size_t probes = 0);

}  // namespace ringtune
