// Shared by the tests of tune/pareto.h (tune_pareto_*_test.cc): the vector aliases, NaN and
// infinity, and Feasible(), a feasible archive entry.
#pragma once

#include <limits>
#include <utility>
#include <vector>

#include "ringtune/tune/pareto.h"

namespace ringtune {
namespace {

using Vec = std::vector<double>;
using Points = std::vector<Vec>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfD = std::numeric_limits<double>::infinity();

inline ArchiveEntry Feasible(Vec f, long id) {
  ArchiveEntry e;
  e.x = {static_cast<double>(id)};
  e.f = std::move(f);
  e.id = id;
  return e;
}

}  // namespace
}  // namespace ringtune
