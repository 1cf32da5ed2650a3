/// \file
/// The reports and text of the checks of a chosen point: `ringtune sensitivity` (schema
/// ringtune.sensitivity/1, schemas/sensitivity.schema.json) and `ringtune verify` (schema
/// ringtune.verify/1, schemas/verify.schema.json). Neither report holds a time or a thread
/// count: the same inputs give the same bytes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "ringtune/tune/sensitivity.h"
#include "ringtune/tune/verify.h"

namespace ringtune {

/// Where a checked point comes from.
struct CheckedPoint {
  std::string report;  ///< the report's path
  std::string label;   ///< "pareto[3] (evaluation 117)", "the baseline"
  long id = -1;        ///< the evaluation id, -1 for none
};

/// The ringtune.sensitivity/1 report of a Sensitivity() result (NaN elasticities as null).
nlohmann::json SensitivityReportJson(const SensitivityResult& result, const CheckedPoint& from);

/// The text of a Sensitivity() result: a header, one table per step (a row per gain, sharpest
/// first, with each objective's down/up elasticity, the settled count at -step and +step, and
/// the margins down and up), what broke at each margin, and which gain the point is sharpest
/// in.
std::string SensitivityText(const SensitivityResult& result, const CheckedPoint& from);

/// The ringtune.verify/1 report of a Verify() result.
nlohmann::json VerifyReportJson(const VerifyResult& result, const CheckedPoint& from);

/// The text of a Verify() result: the point against the baseline objective by objective, the
/// settled counts, the constraints, the worst scenario per objective and the verdict.
std::string VerifyText(const VerifyResult& result, const CheckedPoint& from);

}  // namespace ringtune
