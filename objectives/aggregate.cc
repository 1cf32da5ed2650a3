#include "ringtune/objectives/aggregate.h"

#include <algorithm>
#include <cassert>
#include <charconv>
#include <cmath>
#include <functional>
#include <system_error>
#include <utility>

namespace ringtune {
namespace {

constexpr std::string_view kCvarPrefix = "cvar:";

bool ValidAlpha(double alpha) { return alpha > 0.0 && alpha <= 1.0; }  // false for NaN

void SetError(std::string* error, std::string message) {
  if (error != nullptr) *error = std::move(message);
}

double Mean(const double* values, size_t n) {
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) sum += values[i];
  return sum / static_cast<double>(n);
}

}  // namespace

bool ParseAggregation(std::string_view text, Aggregation* out, std::string* error) {
  if (text == "mean") {
    *out = Aggregation{AggregationKind::kMean, 1.0};
    return true;
  }
  if (text == "max") {
    *out = Aggregation{AggregationKind::kMax, 1.0};
    return true;
  }
  if (text.substr(0, kCvarPrefix.size()) == kCvarPrefix) {
    const std::string_view number = text.substr(kCvarPrefix.size());
    double alpha = 0.0;
    const char* first = number.data();
    const char* last = number.data() + number.size();
    const std::from_chars_result r = std::from_chars(first, last, alpha);
    if (number.empty() || r.ec != std::errc() || r.ptr != last) {
      SetError(error, "cvar alpha '" + std::string(number) + "' is not a number (expected " +
                          "cvar:ALPHA with 0 < ALPHA <= 1)");
      return false;
    }
    if (!ValidAlpha(alpha)) {
      SetError(error, "cvar alpha " + std::string(number) + " must be in (0, 1]");
      return false;
    }
    *out = Aggregation{AggregationKind::kCvar, alpha};
    return true;
  }
  SetError(error, "unknown aggregation '" + std::string(text) +
                      "' (expected mean, max or cvar:ALPHA with 0 < ALPHA <= 1)");
  return false;
}

std::string AggregationName(const Aggregation& aggregation) {
  switch (aggregation.kind) {
    case AggregationKind::kMean:
      return "mean";
    case AggregationKind::kMax:
      return "max";
    case AggregationKind::kCvar: {
      char buffer[64];
      const std::to_chars_result r =
          std::to_chars(buffer, buffer + sizeof(buffer), aggregation.alpha);
      return std::string(kCvarPrefix) + std::string(buffer, r.ptr);
    }
  }
  return "?";
}

size_t CvarCount(double alpha, size_t n) {
  assert(n > 0);
  const double x = alpha * static_cast<double>(n);
  const double m = std::ceil(x - 1e-9 * x);
  if (!(m >= 1.0)) return 1;  // also NaN
  if (m >= static_cast<double>(n)) return n;
  return static_cast<size_t>(m);
}

double Aggregate(const Aggregation& aggregation, const double* values, size_t n) {
  assert(n > 0 && "Aggregate over no values");
  if (n == 0) return 0.0;
  switch (aggregation.kind) {
    case AggregationKind::kMean:
      return Mean(values, n);
    case AggregationKind::kMax: {
      double m = values[0];
      for (size_t i = 1; i < n; ++i) m = std::max(m, values[i]);
      return m;
    }
    case AggregationKind::kCvar: {
      assert(ValidAlpha(aggregation.alpha));
      const size_t m = CvarCount(aggregation.alpha, n);
      if (m == n) return Mean(values, n);
      std::vector<double> sorted(values, values + n);
      std::stable_sort(sorted.begin(), sorted.end(), std::greater<double>());
      double sum = 0.0;
      for (size_t i = 0; i < m; ++i) sum += sorted[i];
      return sum / static_cast<double>(m);
    }
  }
  return 0.0;
}

double Aggregate(const Aggregation& aggregation, const std::vector<double>& values) {
  return Aggregate(aggregation, values.data(), values.size());
}

}  // namespace ringtune
