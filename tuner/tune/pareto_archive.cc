// Pareto dominance, constrained dominance and the exact non-dominated archive (ParetoArchive).
#include "ringtune/tune/pareto.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "ringtune/config/errors.h"

namespace ringtune {

bool Dominates(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) {
    throw InvalidArgument("Dominates: vectors of different sizes (" +
                                std::to_string(a.size()) + " vs " + std::to_string(b.size()) +
                                ")");
  }
  bool strictly = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i] <= b[i])) return false;  // also false on NaN
    if (a[i] < b[i]) strictly = true;
  }
  return strictly;
}

bool ConstrainedDominates(const ArchiveEntry& a, const ArchiveEntry& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (a.feasible) return Dominates(a.f, b.f);
  if (a.violation < b.violation) return true;
  if (a.violation == b.violation) return Dominates(a.f, b.f);
  return false;
}

namespace {

// Sort order of entries(): objectives lexicographically, then id.
bool EntryLess(const ArchiveEntry& a, const ArchiveEntry& b) {
  if (a.f != b.f) return std::lexicographical_compare(a.f.begin(), a.f.end(), b.f.begin(),
                                                      b.f.end());
  return a.id < b.id;
}

// Duplicate relation, applied only to entries that do not dominate each other.
bool IsDuplicate(const ArchiveEntry& a, const ArchiveEntry& b) {
  if (a.f == b.f) return true;
  return !a.x.empty() && a.x == b.x;
}

}  // namespace

bool ParetoArchive::Insert(ArchiveEntry e) {
  if (e.f.empty()) throw InvalidArgument("ParetoArchive::Insert: empty objective vector");
  for (double v : e.f) {
    if (std::isnan(v)) {
      throw InvalidArgument("ParetoArchive::Insert: NaN objective (entry id " +
                                  std::to_string(e.id) + "); mark the evaluation infeasible "
                                  "with finite objectives instead");
    }
  }
  if (!entries_.empty() && entries_.front().f.size() != e.f.size()) {
    throw InvalidArgument("ParetoArchive::Insert: entry has " + std::to_string(e.f.size()) +
                                " objectives, the archive " +
                                std::to_string(entries_.front().f.size()));
  }
  if (!e.feasible && !(e.violation >= 0.0)) {
    throw InvalidArgument("ParetoArchive::Insert: infeasible entry id " +
                                std::to_string(e.id) + " has a negative or NaN violation");
  }

  // 1. Rejected if any stored entry dominates it.
  for (const ArchiveEntry& g : entries_) {
    if (ConstrainedDominates(g, e)) return false;
  }
  // 2. Rejected if it duplicates a stored entry that is not younger (by id).
  for (const ArchiveEntry& g : entries_) {
    if (!ConstrainedDominates(e, g) && IsDuplicate(e, g) && g.id <= e.id) return false;
  }
  // 3. It enters: drop what it dominates and its younger duplicates.
  entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                [&e](const ArchiveEntry& g) {
                                  return ConstrainedDominates(e, g) || IsDuplicate(e, g);
                                }),
                 entries_.end());
  const auto pos = std::lower_bound(entries_.begin(), entries_.end(), e, EntryLess);
  entries_.insert(pos, std::move(e));
  return true;
}

std::vector<std::vector<double>> ParetoArchive::Objectives() const {
  std::vector<std::vector<double>> out;
  out.reserve(entries_.size());
  for (const ArchiveEntry& g : entries_) out.push_back(g.f);
  return out;
}

}  // namespace ringtune
