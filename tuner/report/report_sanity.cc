// The sanity report: the tune report plus the "sanity" block, and the JUnit XML of a sanity run.
#include "ringtune/report/report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "ringtune/config/json.h"
#include "tuner/report/report_common.h"

namespace ringtune {

using internal::ReportedJson;

namespace {

/// Equal up to the rounding of a trip through the search space (a log-scaled gain comes back
/// within a few ulps: the baseline re-evaluated as evaluation 0 has mu1 = 10.000000000000002).
bool SameGains(const Gains& a, const Gains& b) {
  for (int g = 0; g < kNumGains; ++g) {
    const double x = GainAt(a, g), y = GainAt(b, g);
    if (x == y) continue;
    if (!(std::fabs(x - y) <= 1e-12 * std::max(std::fabs(x), std::fabs(y)))) return false;
  }
  return true;
}

}  // namespace

nlohmann::json SanityBlockJson(const SanitySummary& s) {
  nlohmann::json checks = nlohmann::json::array();
  for (const SanityCheck& c : s.checks) {
    checks.push_back({{"name", c.name},
                      {"passed", c.passed},
                      {"warning", c.warning},
                      {"margin", std::isfinite(c.margin) ? nlohmann::json(c.margin)
                                                         : nlohmann::json(nullptr)},
                      {"unit", c.unit},
                      {"detail", c.detail},
                      {"skipped", c.skipped}});
  }
  nlohmann::json point = nullptr;
  if (s.point >= 0 && static_cast<size_t>(s.point) < s.tune.front.size()) {
    const FrontPoint& p = s.tune.front[static_cast<size_t>(s.point)];
    point = {{"index", s.point},
             {"id", p.record.id},
             {"gains", GainsJson(p.record.gains)},
             {"objectives", ReportedJson(s.tune.config.tuner.objectives, p.record.objectives)},
             {"is_baseline_gains", SameGains(p.record.gains, s.tune.baseline.gains)}};
  }
  return {{"passed", s.passed()},
          {"point", point},
          {"checks", checks},
          {"failures", s.failures},
          {"warnings", s.warnings}};
}

nlohmann::json SanityReportJson(const SanitySummary& s) {
  nlohmann::json r = TuneReportJson(s.tune);
  r["sanity"] = SanityBlockJson(s);
  return r;
}

std::string SanityJunitXml(const SanitySummary& s, const std::string& suite) {
  long failures = 0, skipped = 0;
  for (const SanityCheck& c : s.checks) {
    failures += (!c.passed && !c.warning && !c.skipped) ? 1 : 0;
    skipped += c.skipped ? 1 : 0;
  }
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += fmt::format("<testsuites name=\"ringtune sanity\" tests=\"{}\" failures=\"{}\" errors=\"0\" "
                   "time=\"{:.3f}\">\n",
                   s.checks.size(), failures, s.tune.wall_time_s);
  x += fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" "
                   "skipped=\"{}\" time=\"{:.3f}\">\n",
                   MarkupEscape(suite), s.checks.size(), failures, skipped, s.tune.wall_time_s);
  for (const SanityCheck& c : s.checks) {
    const std::string margin =
        std::isfinite(c.margin) ? fmt::format("; margin {} {}", HumanNumber(c.margin), c.unit) : "";
    x += fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"0\"", MarkupEscape(suite),
                     MarkupEscape(c.name));
    if (c.skipped) {
      x += ">\n      <skipped message=\"" + MarkupEscape(c.detail) + "\"/>\n";
    } else if (c.passed) {
      x += ">\n      <system-out>" + MarkupEscape(c.detail + margin) + "</system-out>\n";
    } else if (c.warning) {
      x += ">\n      <system-out>" + MarkupEscape("warning: " + c.detail + margin) +
           "</system-out>\n";
    } else {
      x += ">\n      <failure message=\"" + MarkupEscape(c.detail + margin) + "\" type=\"" +
           MarkupEscape(c.name) + "\">" + MarkupEscape(c.detail + margin) + "</failure>\n";
    }
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

std::string MarkupEscape(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 allows no control characters but tab, newline and carriage return.
        if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
          out += '?';
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out;
}

}  // namespace ringtune
