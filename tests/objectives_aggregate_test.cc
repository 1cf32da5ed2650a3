// Tests of objectives/aggregate: hand-computed aggregations and the parser's messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "ringtune/objectives/aggregate.h"

namespace ringtune {
namespace {

Aggregation Mean() { return Aggregation{AggregationKind::kMean, 1.0}; }
Aggregation Max() { return Aggregation{AggregationKind::kMax, 1.0}; }
Aggregation Cvar(double alpha) { return Aggregation{AggregationKind::kCvar, alpha}; }

// Eight distinct values: sorted descending 8 7 6 5 4 3 2 1, sum 36.
const std::vector<double> kEight = {3.0, 8.0, 1.0, 7.0, 5.0, 6.0, 2.0, 4.0};

TEST(Aggregate, MeanAndMax) {
  EXPECT_EQ(Aggregate(Mean(), kEight), 4.5);
  EXPECT_EQ(Aggregate(Max(), kEight), 8.0);
  EXPECT_EQ(Aggregate(Mean(), std::vector<double>{-2.0}), -2.0);
  EXPECT_EQ(Aggregate(Max(), std::vector<double>{-3.0, -1.0, -2.0}), -1.0);
}

TEST(Aggregate, MeanSumsInIndexOrder) {
  // 1e16 + 1 rounds back to 1e16 (the spacing there is 2), so the sum depends on the order:
  // {1e16, 1, -1e16, 1} in index order is ((1e16+1)-1e16)+1 = 1, a mean of 0.25.
  const std::vector<double> v = {1e16, 1.0, -1e16, 1.0};
  EXPECT_EQ(Aggregate(Mean(), v), 0.25);
  const std::vector<double> w = {1.0, 1e16, -1e16, 1.0};  // ((1+1e16)-1e16)+1 = 1 too
  EXPECT_EQ(Aggregate(Mean(), w), 0.25);
  const std::vector<double> x = {1e16, -1e16, 1.0, 1.0};  // = 2
  EXPECT_EQ(Aggregate(Mean(), x), 0.5);
}

TEST(Aggregate, CvarQuarterOfEight) {
  // ceil(0.25 * 8) = 2 worst values: 8 and 7.
  EXPECT_EQ(Aggregate(Cvar(0.25), kEight), 7.5);
  // ceil(0.3 * 8) = ceil(2.4) = 3: 8, 7, 6.
  EXPECT_EQ(Aggregate(Cvar(0.3), kEight), 7.0);
  // ceil(0.126 * 8) = 2; ceil(0.125 * 8) = 1.
  EXPECT_EQ(Aggregate(Cvar(0.126), kEight), 7.5);
  EXPECT_EQ(Aggregate(Cvar(0.125), kEight), 8.0);
  // ceil(0.5 * 8) = 4: (8+7+6+5)/4.
  EXPECT_EQ(Aggregate(Cvar(0.5), kEight), 6.5);
}

TEST(Aggregate, CvarOneIsTheMeanBitForBit) {
  EXPECT_EQ(Aggregate(Cvar(1.0), kEight), Aggregate(Mean(), kEight));
  // Values whose sum depends on the order: cvar:1 must use the mean's index order.
  const std::vector<double> v = {0.1, 0.7, 0.2, 1e-17, 0.3, 0.6};
  EXPECT_EQ(Aggregate(Cvar(1.0), v), Aggregate(Mean(), v));
  const std::vector<double> big = {1e16, 1.0, -1e16, 1.0};  // mean 0.25 in index order
  EXPECT_EQ(Aggregate(Cvar(1.0), big), 0.25);
}

TEST(Aggregate, SmallAlphaIsTheMax) {
  EXPECT_EQ(Aggregate(Cvar(0.01), kEight), 8.0);
  EXPECT_EQ(Aggregate(Cvar(1e-300), kEight), 8.0);
  EXPECT_EQ(Aggregate(Cvar(0.5), std::vector<double>{4.0}), 4.0);
}

TEST(Aggregate, CvarTies) {
  // ceil(0.75 * 4) = 3 worst of {2, 9, 9, 1}: 9, 9, 2.
  EXPECT_EQ(Aggregate(Cvar(0.75), std::vector<double>{2.0, 9.0, 9.0, 1.0}), 20.0 / 3.0);
  // All equal.
  EXPECT_EQ(Aggregate(Cvar(0.5), std::vector<double>{5.0, 5.0, 5.0, 5.0}), 5.0);
  // A tie straddling the cut: worst 2 of {3, 5, 5, 5} are 5, 5.
  EXPECT_EQ(Aggregate(Cvar(0.5), std::vector<double>{3.0, 5.0, 5.0, 5.0}), 5.0);
}

TEST(Aggregate, CvarIgnoresInputOrder) {
  std::vector<double> v = kEight;
  const double a = Aggregate(Cvar(0.375), v);  // ceil(3) = 3: (8+7+6)/3 = 7
  EXPECT_EQ(a, 7.0);
  std::reverse(v.begin(), v.end());
  EXPECT_EQ(Aggregate(Cvar(0.375), v), a);
  EXPECT_EQ(Aggregate(Max(), v), 8.0);
}

TEST(Aggregate, CvarCountCeilRule) {
  EXPECT_EQ(CvarCount(0.25, 8), 2u);
  EXPECT_EQ(CvarCount(0.3, 8), 3u);
  EXPECT_EQ(CvarCount(1.0, 8), 8u);
  EXPECT_EQ(CvarCount(1e-9, 8), 1u);
  EXPECT_EQ(CvarCount(0.5, 1), 1u);
  // Decimal alphas that are exact fractions are not pushed up by binary rounding.
  EXPECT_EQ(CvarCount(0.35, 20), 7u);
  EXPECT_EQ(CvarCount(0.28, 25), 7u);   // 0.28 * 25 is 7.000000000000001 in binary
  EXPECT_EQ(CvarCount(0.56, 25), 14u);  // 14.000000000000002
  EXPECT_EQ(CvarCount(0.7, 10), 7u);
  EXPECT_EQ(CvarCount(0.1, 30), 3u);
  EXPECT_EQ(CvarCount(0.3, 10), 3u);
  // ... but anything genuinely above a multiple rounds up.
  EXPECT_EQ(CvarCount(0.3001, 10), 4u);
}

// ---- parsing ------------------------------------------------------------------------------

TEST(ParseAggregation, AcceptsTheThreeForms) {
  Aggregation a;
  std::string error;
  ASSERT_TRUE(ParseAggregation("mean", &a, &error));
  EXPECT_EQ(a.kind, AggregationKind::kMean);
  ASSERT_TRUE(ParseAggregation("max", &a, &error));
  EXPECT_EQ(a.kind, AggregationKind::kMax);
  ASSERT_TRUE(ParseAggregation("cvar:0.25", &a, &error));
  EXPECT_EQ(a.kind, AggregationKind::kCvar);
  EXPECT_EQ(a.alpha, 0.25);
  ASSERT_TRUE(ParseAggregation("cvar:1", &a, &error));
  EXPECT_EQ(a.alpha, 1.0);
  ASSERT_TRUE(ParseAggregation("cvar:5e-2", &a, nullptr));
  EXPECT_EQ(a.alpha, 0.05);
  EXPECT_TRUE(error.empty());
}

void ExpectParseError(const std::string& text, const std::string& message) {
  Aggregation a{AggregationKind::kMax, 0.5};
  std::string error;
  EXPECT_FALSE(ParseAggregation(text, &a, &error)) << text;
  EXPECT_EQ(error, message) << text;
  EXPECT_EQ(a.kind, AggregationKind::kMax) << "untouched on error: " << text;
  EXPECT_EQ(a.alpha, 0.5);
  EXPECT_FALSE(ParseAggregation(text, &a, nullptr));  // a null error is allowed
}

TEST(ParseAggregation, AlphaOutOfRange) {
  ExpectParseError("cvar:1.5", "cvar alpha 1.5 must be in (0, 1]");
  ExpectParseError("cvar:0", "cvar alpha 0 must be in (0, 1]");
  ExpectParseError("cvar:-0.1", "cvar alpha -0.1 must be in (0, 1]");
  ExpectParseError("cvar:1.0000001", "cvar alpha 1.0000001 must be in (0, 1]");
  ExpectParseError("cvar:nan", "cvar alpha nan must be in (0, 1]");
  ExpectParseError("cvar:inf", "cvar alpha inf must be in (0, 1]");
}

TEST(ParseAggregation, AlphaNotANumber) {
  ExpectParseError("cvar:abc",
                   "cvar alpha 'abc' is not a number (expected cvar:ALPHA with 0 < ALPHA <= 1)");
  ExpectParseError("cvar:",
                   "cvar alpha '' is not a number (expected cvar:ALPHA with 0 < ALPHA <= 1)");
  ExpectParseError("cvar:0.5x",
                   "cvar alpha '0.5x' is not a number (expected cvar:ALPHA with 0 < ALPHA <= 1)");
  ExpectParseError("cvar: 0.5",
                   "cvar alpha ' 0.5' is not a number (expected cvar:ALPHA with 0 < ALPHA <= 1)");
}

TEST(ParseAggregation, UnknownKind) {
  const std::string rule = "' (expected mean, max or cvar:ALPHA with 0 < ALPHA <= 1)";
  ExpectParseError("median", "unknown aggregation 'median" + rule);
  ExpectParseError("Mean", "unknown aggregation 'Mean" + rule);
  ExpectParseError("", "unknown aggregation '" + rule);
  ExpectParseError("cvar", "unknown aggregation 'cvar" + rule);
  ExpectParseError("mean ", "unknown aggregation 'mean " + rule);
}

TEST(AggregationName, RoundTrips) {
  for (const char* text : {"mean", "max", "cvar:0.25", "cvar:1", "cvar:0.1", "cvar:0.05"}) {
    Aggregation a;
    ASSERT_TRUE(ParseAggregation(text, &a, nullptr)) << text;
    EXPECT_EQ(AggregationName(a), text);
  }
  const Aggregation third = Cvar(1.0 / 3.0);
  Aggregation back;
  ASSERT_TRUE(ParseAggregation(AggregationName(third), &back, nullptr));
  EXPECT_EQ(back.kind, AggregationKind::kCvar);
  EXPECT_EQ(back.alpha, 1.0 / 3.0);
  EXPECT_EQ(AggregationName(Mean()), "mean");
  EXPECT_EQ(AggregationName(Max()), "max");
}

}  // namespace
}  // namespace ringtune
