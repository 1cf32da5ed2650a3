/// \file
/// The search space: which gains are searched, in which coordinates, within which bounds.
#pragma once

#include <vector>

#include "ringtune/config/config.h"

namespace ringtune {

/// The searched gains and their bounds. y is the optimiser's coordinate: log(gain) for a
/// log-scale gain, the gain itself otherwise.
class SearchSpace {
 public:
  /// The space of a tuner section: gain i is searched if it has bounds with min < max and is
  /// not fixed; a fixed gain takes its fixed value, a gain with min == max that value, and
  /// the others keep `config_gains`' (see base()).
  SearchSpace(const TunerSpec& tuner, const Gains& config_gains);

  /// The number of searched gains, in [0, kNumGains].
  int dim() const { return static_cast<int>(free_.size()); }
  /// The searched gains' indices (GainName() order), ascending; dim() entries.
  const std::vector<int>& free_gains() const { return free_; }
  /// The lower bound of each coordinate y (log(min) for a log-scale gain).
  const std::vector<double>& lower() const { return lower_; }
  /// The upper bound of each coordinate y (log(max) for a log-scale gain).
  const std::vector<double>& upper() const { return upper_; }
  /// The gains of y, clamped into the bounds in the gains' own units, so that a decoded gain
  /// never lies outside [min, max] by a rounding error, and a coordinate at (or past) a bound
  /// gives that bound's exact value. Gains not searched are fixed or the config's.
  Gains Decode(const double* y) const;
  /// True if g is a point of the space: every searched gain within its bounds and every other
  /// gain equal to base()'s (bit for bit).
  bool Contains(const Gains& g) const;
  /// y of the given gains, clipped into the bounds.
  std::vector<double> Encode(const Gains& g) const;
  /// The gains every point starts from (fixed values applied to the config's gains).
  const Gains& base() const { return base_; }

 private:
  Gains base_;
  std::vector<int> free_;
  std::vector<bool> log_;
  std::vector<double> lower_, upper_;
  std::vector<double> min_, max_;  ///< the bounds in the gains' units
};

}  // namespace ringtune
