// --simd auto|scalar|avx2|avx512: the SIMD width of every scenario batch the command runs
// (Batch::set_simd, TuneOptions::simd). Results are the same bits at every width, so the choice is not
// written to any report; asking for a width the CPU lacks is a usage error naming it.
#include <string>

#include "ringtune/eval/batch.h"
#include "tuner/cli/commands.h"

namespace ringtune {

void AddSimdOption(CLI::App* cmd, SimdWidth* out) {
  const CLI::Validator width(
      [](std::string& value) -> std::string {
        SimdWidth w;
        if (!ParseSimdWidth(value, &w))
          return "'" + value + "' is not a SIMD width (auto, scalar, avx2, avx512)";
        if (!SimdWidthSupported(w))
          return "this CPU has no " + value + " (it supports: " + SupportedSimdWidths() + ")";
        return "";
      },
      "WIDTH");
  cmd->add_option_function<std::string>(
         "--simd",
         [out](const std::string& value) {
           SimdWidth w = SimdWidth::kAuto;
           ParseSimdWidth(value, &w);
           *out = w;
         },
         "SIMD width of the scenario batches: auto (default: the widest this CPU has), scalar, "
         "avx2, avx512; results are identical at every width")
      ->check(width)
      ->type_name("WIDTH");
}

}  // namespace ringtune
