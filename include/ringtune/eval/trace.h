// Observers for `ringtune simulate`: the CSV time series and the series extremes.
#pragma once

#include <string>

#include "ringtune/core/simulate.h"

namespace ringtune {

/// The CSV header, with the exact column names of the simulate command.
const char* CsvHeader();

/// Records every `every`-th sample (and always the last one) as a CSV row in memory.
class CsvRecorder {
 public:
  explicit CsvRecorder(long every, long last_step) : every_(every), last_(last_step) {}
  void operator()(const Sample& s);
  /// Header plus rows. Numbers are written with 12 significant digits.
  std::string Text() const;

 private:
  long every_;
  long last_;
  std::string rows_;
};

/// Extremes of f1, f2 and u over a run.
struct SeriesExtremes {
  double f1_min = kInf, f1_max = -kInf;
  double f2_min = kInf, f2_max = -kInf;
  Vec3 u_min = Vec3::Constant(kInf), u_max = Vec3::Constant(-kInf);

  void operator()(const Sample& s);
};

}  // namespace ringtune
