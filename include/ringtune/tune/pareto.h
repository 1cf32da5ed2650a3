/// \file
/// Multi-objective toolkit of the tuner: Pareto dominance, an exact non-dominated archive,
/// exact hypervolume (1 to 4 objectives), normalisation, simplex-lattice weights, augmented
/// Chebyshev scalarisation and a knee-point rule.
///
/// Conventions:
/// \code{.unparsed}
///   * every objective is MINIMISED;
///   * everything is deterministic: no randomness, no hash containers, ties broken by fixed
///     documented rules, so a rerun is bit-identical;
///   * pure functions of their arguments (the archive only depends on the set of entries it was
///     given, not on their order -- see ParetoArchive).
/// \endcode
///
/// Only the C++ standard library is used, but for the error thrown on a broken precondition,
/// ringtune::InvalidArgument (ringtune/config/errors.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ringtune {

/// Pareto dominance for minimisation: true iff a[i] <= b[i] for every i and a[i] < b[i] for at
/// least one i. Equal vectors do not dominate each other. A NaN component makes every comparison
/// involving it false, so a vector containing NaN neither dominates nor is dominated.
/// Throws InvalidArgument if the sizes differ.
bool Dominates(const std::vector<double>& a, const std::vector<double>& b);

/// One evaluated design as stored in a ParetoArchive.
struct ArchiveEntry {
  std::vector<double> x;            ///< decision vector (gains); may be empty
  std::vector<double> f;            ///< objective vector, minimised; non-empty, no NaN
  long id = -1;                     ///< evaluation index (lower = earlier)
  bool feasible = true;             ///< all constraints satisfied
  std::vector<std::string> flags;   ///< free-form annotations, carried along untouched
  double violation = 0.0;           ///< total constraint violation, >= 0; used only if !feasible
};

/// Constrained dominance, the strict partial order the archive keeps the maxima of
/// (Deb's feasibility rules, refined by Pareto dominance among equally infeasible points):
///   * a feasible entry dominates every infeasible one;
///   * between two feasible entries: Dominates(a.f, b.f);
///   * between two infeasible entries: a.violation < b.violation, or equal violation and
///     Dominates(a.f, b.f).
/// x, id and flags play no part.
bool ConstrainedDominates(const ArchiveEntry& a, const ArchiveEntry& b);

/// An exact archive of the non-dominated entries under ConstrainedDominates().
///
/// Consequences of the rule:
///   * once any feasible entry has been inserted, the archive holds exactly the Pareto set of the
///     feasible entries, and infeasible entries are rejected whatever their objectives;
///   * while no feasible entry exists, it holds the Pareto set (by objectives) of the infeasible
///     entries with the LEAST violation (all archived infeasible entries share that violation).
///
/// Duplicates: among entries not dominating each other, two are duplicates if their objective
/// vectors are equal (operator==, so 0.0 == -0.0) or their decision vectors are equal and
/// non-empty. Only the one with the lower id is kept (on equal ids, the one already stored).
///
/// Order invariance: for a consistent evaluation (equal x always gives equal f, feasibility and
/// violation), the final set -- including which id represents a duplicated objective vector --
/// is the same for every insertion order: it is the set of maxima of a strict partial order
/// with duplicates collapsed to their lowest id. If the same x is inserted with different
/// outcomes (a noisy evaluation), the x-duplicate rule still keeps the archive free of repeated
/// decision vectors but the result may then depend on the order.
///
/// Cost: Insert() is O(n * (m + d)) for n stored entries, m objectives, d decision variables.
class ParetoArchive {
 public:
  /// Offers an entry; returns true iff it entered the archive (entries it dominates, and
  /// duplicates with a higher id, are then removed).
  /// Rejected (returns false): entries constrained-dominated by a stored one, and duplicates of a
  /// stored entry with an id <= theirs.
  /// Throws InvalidArgument for an empty f, an f containing NaN, an f whose size differs
  /// from the stored entries', or an infeasible entry whose violation is NaN or negative.
  bool Insert(ArchiveEntry e);

  /// The stored entries, sorted by objective vector (lexicographically), then by id.
  const std::vector<ArchiveEntry>& entries() const { return entries_; }

  /// The objective vectors of entries(), in the same order (e.g. for Hypervolume()).
  std::vector<std::vector<double>> Objectives() const;

  std::size_t size() const { return entries_.size(); }  ///< the number of stored entries
  bool empty() const { return entries_.empty(); }       ///< true if nothing is stored
  /// True iff the stored entries are feasible (and the archive is non-empty).
  bool has_feasible() const { return !entries_.empty() && entries_.front().feasible; }
  void Clear() { entries_.clear(); }  ///< removes every entry

 private:
  std::vector<ArchiveEntry> entries_;  // sorted as documented for entries()
};

/// Largest number of objectives Hypervolume() handles.
constexpr int kMaxHypervolumeDimension = 4;

/// Exact hypervolume (Lebesgue measure) of the union of the boxes [p, ref] over the points p,
/// i.e. of the region dominated by the points and bounded by the reference point.
///
/// A point is used iff every coordinate is strictly less than the corresponding ref coordinate;
/// others (including points with a NaN) are ignored -- they are not clipped. Dominated and
/// repeated points add nothing. An empty (or fully ignored) set gives 0.
///
/// Algorithms, for n used points:
///   d = 1: ref - min, O(n);
///   d = 2: sort + staircase sweep, O(n log n);
///   d = 3: dimension sweep along f3 with a balanced-tree staircase of the (f1, f2) front
///          (Fonseca/Paquete/Lopez-Ibanez 2006, Beume et al. 2009), O(n log n);
///   d = 4: slicing along f4: the 4D volume is the sum over consecutive f4 levels of the 3D
///          volume of the points below the level times the level gap; the 3D front of the
///          prefix is maintained incrementally (3D-dominated points are dropped) and its
///          volume recomputed only when it changes, O(n * s log s) with s <= n the largest 3D
///          front, i.e. O(n^2 log n) in the worst case.
/// The points are sorted by a total order of their values, so the result is bit-identical for
/// every permutation of the input.
///
/// Throws InvalidArgument if ref is empty, longer than kMaxHypervolumeDimension, not
/// finite, if a point's size differs from ref's, or if a used point has a -inf coordinate.
double Hypervolume(const std::vector<std::vector<double>>& points, const std::vector<double>& ref);

/// Hypervolume improvement of adding `p` to `points`: HV(points + {p}) - HV(points), with the
/// same reference point and the same rules for unused points. Computed as the volume of
/// [p, ref] minus the hypervolume of the points projected onto it (max(p, q) componentwise),
/// of which only the non-dominated ones are kept, so that it costs a small hypervolume rather
/// than one of the whole set. 0 when p is unused or dominated (weakly) by a point.
double HypervolumeImprovement(const std::vector<std::vector<double>>& points,
                              const std::vector<double>& p, const std::vector<double>& ref);

/// Exclusive contribution of every point: HypervolumeImprovement of point k over the others
/// (the volume only it dominates). Equal points share their volume, so each contributes 0.
std::vector<double> ExclusiveContributions(const std::vector<std::vector<double>>& points,
                                           const std::vector<double>& ref);

/// Ideal and nadir points of a normalisation: Normalize() maps ideal to 0 and nadir to 1.
struct Normalization {
  std::vector<double> ideal;  ///< per-objective best value
  std::vector<double> nadir;  ///< per-objective worst value (of the front)
};

/// Componentwise minimum (ideal) and maximum (nadir) of a set of objective vectors, e.g. of a
/// Pareto front. Throws InvalidArgument if the set is empty, a vector is empty or the
/// sizes differ. NaN components are skipped (a column of NaN only gives NaN).
Normalization NormalizationOf(const std::vector<std::vector<double>>& points);

/// Affine normalisation, per objective: (f_i - ideal_i) / (nadir_i - ideal_i).
/// A zero-width range (nadir_i == ideal_i) maps every value of that objective to 0 (no division
/// by zero). Values outside [ideal, nadir] map outside [0, 1]: nothing is clipped.
/// Throws InvalidArgument if the sizes of f, ideal and nadir differ, or if a range is
/// negative (nadir_i < ideal_i) or not finite.
std::vector<double> Normalize(const std::vector<double>& f, const Normalization& norm);

/// Largest number of weight vectors SimplexLatticeWeights() will generate.
constexpr long kMaxLatticeWeights = 10'000'000;

/// Das-Dennis simplex-lattice weights: every w with w_i in {0, 1/h, ..., h/h} and sum 1,
/// i.e. w = k / h for each composition k of h into m non-negative integer parts;
/// C(h + m - 1, m - 1) vectors. w_i is computed as double(k_i) / double(h), so the sum is 1 up to
/// rounding. Order: the integer vectors k in lexicographically DECREASING order, so the first
/// vector is (1, 0, ..., 0) and the last (0, ..., 0, 1).
/// Throws InvalidArgument if m < 1, h < 1 or the count exceeds kMaxLatticeWeights.
std::vector<std::vector<double>> SimplexLatticeWeights(int m, int h);

/// Augmented Chebyshev scalarisation with the reference point at the ideal (0 after
/// normalisation):
///   s(f; w, rho) = max_i (w_i * f_i) + rho * sum_i (w_i * f_i).
/// Minimising it over a front reaches, for a suitable w, every Pareto point whose trade-offs are
/// bounded (roughly by 1/rho), including points in non-convex parts of the front that no
/// weighted sum can reach; for rho -> 0 the minimiser lies where the w_i * f_i balance. The
/// small augmentation rho > 0 (e.g. 1e-3) rules out weakly dominated minimisers.
/// Throws InvalidArgument if the sizes differ or are zero.
double AugmentedChebyshev(const std::vector<double>& fnorm, const std::vector<double>& w,
                          double rho);

/// Knee point of a normalised front: the index of the point with the smallest Euclidean distance
/// to the ideal point (0, ..., 0); ties go to the lowest index. Points whose distance is NaN are
/// skipped. Returns -1 if the front is empty (or no point has a comparable distance).
/// Throws InvalidArgument if the points' sizes differ.
int KneeIndex(const std::vector<std::vector<double>>& normalized_front);

}  // namespace ringtune
