// Exclusive hypervolume contributions of a point set that changes a little between calls, each
// reused from the last call when the changes cannot alter it.
#pragma once

#include <cstddef>
#include <map>
#include <vector>

#include "ringtune/tune/pareto.h"

namespace ringtune {

/// ExclusiveContributions() of a set of points named by keys, bit for bit, recomputing only the
/// contributions the points gone or new since the last call can change.
///
/// Point p's contribution is the volume of [p, ref] less the hypervolume of the others'
/// projections onto it (max(p, q)), of which only the minimal ones, as a set, enter that
/// hypervolume (which sorts them in a total order of their values). A point gone leaves that
/// set unchanged unless its projection is in it; a new point, unless it weakly dominates p or
/// its projection is not weakly dominated by one in the set. Otherwise the last value is exact.
class ContributionCache {
 public:
  /// ExclusiveContributions(points, ref); keys[k] names points[k] (distinct; a key whose point
  /// differs from the last call's counts as gone and new). Throws InvalidArgument for sizes
  /// that disagree or a repeated key, and as ExclusiveContributions does.
  std::vector<double> Contributions(const std::vector<long>& keys,
                                    const std::vector<std::vector<double>>& points,
                                    const std::vector<double>& ref);
  /// How many of the last call's contributions were the cached values.
  std::size_t reused() const { return reused_; }

 private:
  struct Entry {
    std::vector<double> point;
    int state = 0;             ///< how MinimalProjections() ended
    std::vector<double> rows;  ///< the minimal projections of the others onto [point, ref]
    double value = 0.0;
  };
  std::vector<double> ref_;
  std::map<long, Entry> entries_;  ///< the last call's points
  std::size_t reused_ = 0;
};

}  // namespace ringtune
