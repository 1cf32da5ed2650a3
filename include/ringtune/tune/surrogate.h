// A cubic radial-basis surrogate of the objectives, the refinement's screen for candidates.
//
//   s(x) = sum_k lambda_k |x - x_k|^3 + c_0 + c . x,
// with sum_k lambda_k = 0 and sum_k lambda_k x_k = 0 (Powell's cubic RBF with a linear tail,
// the surrogate of Regis and Shoemaker's stochastic RBF search). It interpolates its points
// exactly, reproduces linear functions exactly, and needs no hyperparameter. Several outputs
// share one factorisation of the (n + d + 1)-square system, solved by Gaussian elimination
// with partial pivoting in a fixed order: the fit is bit-identical wherever it runs.
#pragma once

#include <vector>

namespace ringtune {

class RbfSurrogate {
 public:
  /// Fits the n points x (each of dimension d) to the values y (each of m outputs). False, with
  /// the surrogate left empty, when there are fewer than d + 2 points, the sizes disagree, a
  /// value is not finite, or the system is singular (e.g. repeated or affinely dependent
  /// points).
  bool Fit(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y);

  bool empty() const { return n_ == 0; }
  int dimension() const { return d_; }
  int outputs() const { return m_; }

  /// The m predicted outputs at x (of dimension d), into out. Requires a fitted surrogate.
  void Predict(const double* x, double* out) const;
  std::vector<double> Predict(const std::vector<double>& x) const;

 private:
  int n_ = 0, d_ = 0, m_ = 0;
  std::vector<double> centers_;  ///< n * d, row-major
  std::vector<double> lambda_;   ///< n * m: the RBF weights of each output
  std::vector<double> tail_;     ///< (d + 1) * m: c_0, then c, of each output
};

}  // namespace ringtune
