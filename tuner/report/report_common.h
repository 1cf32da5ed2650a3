// The JSON pieces of a tune summary that the tune, compare and sanity reports share (defined in
// report_tune.cc). Private to ringtune::report.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ringtune/tune/tune.h"

namespace ringtune {
namespace internal {

/// The objective values a report shows: a maximised objective's value itself, not 1 - value.
nlohmann::json ReportedJson(const std::vector<std::string>& names, const std::vector<double>& f);
nlohmann::json BaselineJson(const TuneSummary& s);
nlohmann::json FrontJson(const TuneSummary& s);
nlohmann::json KneeJson(const TuneSummary& s);
nlohmann::json HypervolumeJson(const TuneSummary& s);
nlohmann::json RunsJson(const TuneSummary& s);

}  // namespace internal
}  // namespace ringtune
