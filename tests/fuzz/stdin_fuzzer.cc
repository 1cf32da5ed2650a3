// libFuzzer target: one `evaluate --stdin` line (ringtune::GainsFromJsonText).
//
// The contract: a line gives gains that satisfy the gain rules, or GainsFromJsonText throws
// ringtune::ConfigError whose message starts with the line's name and is valid JSON text when
// embedded (it becomes an "error" line). Any other exception, a crash, a sanitizer report or a
// hang is a finding.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ringtune/config/config.h"

namespace {

[[noreturn]] void Finding(const char* what) {
  std::fprintf(stderr, "stdin_fuzzer: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string line(reinterpret_cast<const char*>(data), size);
  const ringtune::Gains base{10.0, 2.0, 0.5, 2.0, 1.0, ringtune::kInf};
  try {
    const ringtune::Gains g = ringtune::GainsFromJsonText(line, base, "stdin line 1");
    if (!(g.mu1 > 0) || !(g.k > 0) || !(g.k2 > 0) || !(g.mu2 >= 0) || !(g.k3 >= 0) ||
        !(g.vref_max > 0) || !std::isfinite(g.mu1)) {
      Finding("accepted gains that break the gain rules");
    }
  } catch (const ringtune::ConfigError& e) {
    const std::string what = e.what();
    if (what.rfind("stdin line 1: ", 0) != 0) Finding("message without the line's name");
    if (what.size() > 400) Finding("message longer than 400 bytes");
    (void)nlohmann::json(what).dump();  // throws on invalid UTF-8: a finding
  }
  return 0;
}
