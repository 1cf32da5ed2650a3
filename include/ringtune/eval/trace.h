// Observers for `ringtune simulate`: the CSV time series and the series extremes.
#pragma once

#include <string>

#include "ringtune/config/io.h"
#include "ringtune/core/simulate.h"

namespace ringtune {

/// The CSV header, with the exact column names of the simulate command.
const char* CsvHeader();

/// Streams every `every`-th sample (and always the last one) as a CSV row into `out`, with
/// the header first. Numbers are written with 12 significant digits. Rows are formatted into a
/// reused buffer and handed to `out` in 1 MiB pieces, so memory does not grow with the run.
class CsvRecorder {
 public:
  CsvRecorder(long every, long last_step, AtomicFile* out);
  void operator()(const Sample& s);
  /// Hands the buffered rows to `out` (call before out->Commit()).
  void Finish();

 private:
  long every_;
  long last_;
  AtomicFile* out_;
  std::string rows_;
};

/// Extremes of f1, f2 and u over a run, of their finite values: a run that diverges keeps the
/// extremes of the samples before its state overflowed. A quantity with no finite sample (a
/// run that diverged at t = 0, or whose f1 overflows from the start) keeps min = +inf and
/// max = -inf; Seen() tells, and a report writes such a pair as [0, 0] beside its diverged
/// flag.
struct SeriesExtremes {
  double f1_min = kInf, f1_max = -kInf;
  double f2_min = kInf, f2_max = -kInf;
  Vec3 u_min = Vec3::Constant(kInf), u_max = Vec3::Constant(-kInf);

  void operator()(const Sample& s);
  /// Whether some finite value gave this (min, max) pair.
  static bool Seen(double min, double max) { return min <= max; }
};

}  // namespace ringtune
