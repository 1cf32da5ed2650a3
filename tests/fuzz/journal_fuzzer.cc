// libFuzzer target: the journal reader behind --resume (ringtune::ParseJournalText).
//
// The input is a journal's text. Its first line is compared with a fixed header, so an input
// whose first line is kHeader below reaches the record checks. The contract: the text either
// replays, or ParseJournalText throws ringtune::ResumeError naming the line. Any other
// exception, a crash, a sanitizer report or a hang is a finding. What replays must be sound:
// ids 0, 1, 2, ... and aggregates of kNumMetrics finite values.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ringtune/tune/journal.h"

namespace {

const char* const kHeader = R"({"journal":"fuzz/1"})";

[[noreturn]] void Finding(const char* what) {
  std::fprintf(stderr, "journal_fuzzer: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const nlohmann::json header = nlohmann::json::parse(kHeader);
  const std::string text(reinterpret_cast<const char*>(data), size);
  size_t good = 0;
  std::vector<ringtune::Evaluation> replay;
  try {
    replay = ringtune::ParseJournalText(text, header, "fuzz.journal", &good);
  } catch (const ringtune::ResumeError&) {
    return 0;  // the documented way to refuse a journal
  }
  if (good > text.size()) Finding("intact prefix longer than the text");
  for (size_t i = 0; i < replay.size(); ++i) {
    if (replay[i].id != static_cast<long>(i)) Finding("replayed ids out of order");
    if (replay[i].aggregate.size() != static_cast<size_t>(ringtune::kNumMetrics)) {
      Finding("replayed aggregate of the wrong size");
    }
    for (double x : replay[i].aggregate) {
      if (!std::isfinite(x)) Finding("replayed a non-finite aggregate");
    }
  }
  return 0;
}
