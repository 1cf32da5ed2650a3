/// \file
/// Observers for `ringtune simulate`: the CSV time series and the series extremes.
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
  /// Writes rows for k % every == 0 (every >= 1) and for k == last_step (`ringtune simulate`
  /// passes N = SimSettings::Steps()). `out` must outlive the recorder.
  CsvRecorder(long every, long last_step, AtomicFile* out);
  /// Simulate() observer: formats the row of `s` when its k is recorded. Throws IoError
  /// from `out`.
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
  double f1_min = kInf, f1_max = -kInf;  ///< range of f1, m^2
  double f2_min = kInf, f2_max = -kInf;  ///< range of f2, m^2
  Vec3 u_min = Vec3::Constant(kInf), u_max = Vec3::Constant(-kInf);  ///< per-axis range of u, m/s^2

  /// Widens the ranges by the sample's f1, f2 and u.
  void operator()(const Sample& s);
  /// Whether some finite value gave this (min, max) pair.
  static bool Seen(double min, double max) { return min <= max; }
};

/// \var SeriesExtremes::f1_min
/// The least f1, m^2.
/// \var SeriesExtremes::f2_min
/// The least f2, m^2.
/// \var SeriesExtremes::u_min
/// The least u per axis, m/s^2.

}  // namespace ringtune
