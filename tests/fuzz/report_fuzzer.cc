// libFuzzer target: the Pareto report reader behind pick, evaluate --from-report and simulate
// --from-report (ringtune::ParsePointReport).
//
// The input is a report's text. The contract: it is read, or ParsePointReport throws
// ringtune::UsageError naming the report, at most 600 bytes and valid UTF-8. Any other
// exception, a crash, a sanitizer report or a hang is a finding. What is read must be what
// tune or sanity could have written: a config object, every point with every gain finite and
// by the gain rules, objectives finite and >= 0 (one per objective name), settled within
// [0, scenarios], ids of evaluations, a knee that indexes the front.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ringtune/config/config.h"
#include "tuner/cli/commands.h"
#include "tuner/cli/pick.h"
#include "tuner/config/json_text.h"

namespace {

[[noreturn]] void Finding(const char* what) {
  std::fprintf(stderr, "report_fuzzer: %s\n", what);
  std::abort();
}

void CheckPoint(const ringtune::PointReport& r, const ringtune::ReportPoint& p, bool counted) {
  for (int i = 0; i < ringtune::kNumGains; ++i) {
    const double g = ringtune::GainAt(p.gains, i);
    if (std::isnan(g)) Finding("a NaN gain was read");
    if (std::isinf(g) && std::string(ringtune::GainName(i)) != "vref_max") {
      Finding("an infinite gain other than vref_max was read");
    }
  }
  if (p.objectives.size() != r.objectives.size()) Finding("objectives of the wrong count");
  for (double x : p.objectives) {
    if (!std::isfinite(x) || x < 0.0) Finding("an objective that is not finite and >= 0");
  }
  if (p.settled < 0 || p.settled > r.scenarios) Finding("settled outside [0, scenarios]");
  if (counted && (p.id < 0 || p.id > 999999999)) Finding("an id outside [0, 1e9)");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  ringtune::PointReport r;
  try {
    r = ringtune::ParsePointReport(text, "fuzz.json");
  } catch (const ringtune::UsageError& e) {
    const std::string msg = e.what();
    if (msg.rfind("report 'fuzz.json'", 0) != 0) Finding("a refusal that does not name the report");
    if (msg.size() > 600) Finding("a refusal longer than 600 bytes");
    if (ringtune::ValidUtf8(msg) != msg) Finding("a refusal that is not valid UTF-8");
    return 0;  // the documented way to refuse a report
  }
  if (!r.config.is_object()) Finding("a config that is not an object was read");
  if (r.scenarios < 1) Finding("a report of no scenarios was read");
  CheckPoint(r, r.baseline, false);
  for (const ringtune::ReportPoint& p : r.front) CheckPoint(r, p, true);
  if (r.knee < -1 || r.knee >= static_cast<long>(r.front.size())) Finding("a knee outside the front");
  return 0;
}
