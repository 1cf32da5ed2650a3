/// \file
/// Aggregation of one metric over a batch of scenarios.
///
/// Every metric is minimised, so the largest values are the worst. Three aggregations:
///
/// \code{.unparsed}
///   mean        sum of the values in index order, divided by n.
///   max         the largest value.
///   cvar:ALPHA  0 < ALPHA <= 1: the mean of the worst m = ceil(ALPHA * n) values (conditional
///               value at risk of the upper tail). m is clamped to [1, n], and the ceil is
///               taken with a relative tolerance of 1e-9, so a decimal ALPHA that is an exact
///               fraction of n in decimal is not pushed up by binary rounding (cvar:0.35 over
///               20 values uses 7 of them, not 8). The values are copied and sorted descending
///               with a stable sort; the m first are summed in that sorted order and divided by
///               m. Tied values are equal, so which of them is picked never changes the result.
///               When m == n the result is the mean, computed exactly as `mean` is (index
///               order), so cvar:1 == mean bit for bit; and cvar with m == 1 is the max.
/// \endcode
///
/// All sums are sequential and in a fixed order (no parallel reduction): a batch aggregates to
/// the same bits whatever the thread count that produced it.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace ringtune {

/// The reduction of one metric over a batch (see the file comment for the exact arithmetic).
enum class AggregationKind {
  kMean,  ///< "mean": the sum in index order over n
  kMax,   ///< "max": the largest value
  kCvar   ///< "cvar:ALPHA": the mean of the ceil(ALPHA n) worst values
};

/// An aggregation as the config writes it ("mean", "max", "cvar:ALPHA"): ParseAggregation()
/// reads one, AggregationName() writes it.
struct Aggregation {
  AggregationKind kind = AggregationKind::kMean;  ///< which reduction
  double alpha = 1.0;  ///< cvar tail fraction, in (0, 1]; ignored by mean and max
};

/// Parses "mean", "max" or "cvar:ALPHA" (exact spelling, no spaces; ALPHA a decimal number
/// with 0 < ALPHA <= 1). On failure returns false, leaves *out untouched and, if error is not
/// null, writes a message naming the value and the rule, e.g. "cvar alpha 1.5 must be in (0, 1]".
bool ParseAggregation(std::string_view text, Aggregation* out, std::string* error);

/// The text ParseAggregation() reads back to the same Aggregation: "mean", "max" or
/// "cvar:ALPHA" with ALPHA in its shortest round-trip decimal form (e.g. "cvar:0.25").
std::string AggregationName(const Aggregation& aggregation);

/// Aggregates values[0..n-1]. @pre n > 0 and a valid alpha: both are programmer errors,
/// asserted in debug builds (a release build returns 0 for n == 0). The values are expected
/// finite (the metrics guarantee it).
double Aggregate(const Aggregation& aggregation, const double* values, size_t n);

/// Convenience overload for a vector. @pre !values.empty().
double Aggregate(const Aggregation& aggregation, const std::vector<double>& values);

/// The number of worst values cvar:alpha averages over n values: ceil(alpha*n) (with the
/// tolerance above), clamped to [1, n]. @pre n > 0.
size_t CvarCount(double alpha, size_t n);

}  // namespace ringtune
