#include "ringtune/tune/pareto.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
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

// ---------------------------------------------------------------------------------------------
// ParetoArchive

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

// ---------------------------------------------------------------------------------------------
// Hypervolume

namespace {

using P4 = std::array<double, 4>;

// Total order used for every sort: the key coordinate first, then all coordinates in order.
// Equal keys are equal values, so the sorted sequence is independent of the input order.
struct KeyLess {
  int key;
  int d;
  bool operator()(const P4& a, const P4& b) const {
    if (a[key] != b[key]) return a[key] < b[key];
    for (int i = 0; i < d; ++i) {
      if (a[i] != b[i]) return a[i] < b[i];
    }
    return false;
  }
};

double Hv1(const std::vector<P4>& pts, const double* ref) {
  double lo = ref[0];
  for (const P4& p : pts) lo = std::min(lo, p[0]);
  return ref[0] - lo;
}

// pts sorted by (f1, f2).
double Hv2Sorted(const std::vector<P4>& pts, const double* ref) {
  double area = 0.0;
  double floor = ref[1];
  for (const P4& p : pts) {
    if (p[1] < floor) {
      area += (ref[0] - p[0]) * (floor - p[1]);
      floor = p[1];
    }
  }
  return area;
}

// The non-dominated (f1, f2) staircase of a growing point set and the area it dominates up to
// (rx, ry). Keys f1 increase, values f2 strictly decrease.
class Staircase {
 public:
  Staircase(double rx, double ry) : rx_(rx), ry_(ry) {}

  double area() const { return area_; }

  // Adds (x, y), x < rx, y < ry, updating the area. Amortised O(log n).
  void Add(double x, double y) {
    auto it = front_.upper_bound(x);
    if (it != front_.begin() && std::prev(it)->second <= y) return;  // weakly dominated
    it = front_.lower_bound(x);
    double floor = (it == front_.begin()) ? ry_ : std::prev(it)->second;  // > y
    double cur_x = x;
    double added = 0.0;
    while (it != front_.end() && it->second >= y) {  // points dominated by (x, y)
      added += (it->first - cur_x) * (floor - y);
      cur_x = it->first;
      floor = it->second;
      it = front_.erase(it);
    }
    const double next_x = (it == front_.end()) ? rx_ : it->first;
    added += (next_x - cur_x) * (floor - y);
    front_.emplace_hint(it, x, y);
    area_ += added;
  }

 private:
  double rx_, ry_;
  double area_ = 0.0;
  std::map<double, double> front_;
};

// pts sorted by f3 (KeyLess{2, ...}).
double Hv3Sorted(const std::vector<P4>& pts, const double* ref) {
  Staircase stairs(ref[0], ref[1]);
  double volume = 0.0;
  double z_prev = 0.0;
  for (const P4& p : pts) {
    if (stairs.area() > 0.0) volume += stairs.area() * (p[2] - z_prev);
    z_prev = p[2];
    stairs.Add(p[0], p[1]);
  }
  if (!pts.empty()) volume += stairs.area() * (ref[2] - z_prev);
  return volume;
}

bool WeaklyDominates3(const P4& a, const P4& b) {
  return a[0] <= b[0] && a[1] <= b[1] && a[2] <= b[2];
}

// pts sorted by f4 (KeyLess{3, ...}).
double Hv4Sorted(const std::vector<P4>& pts, const double* ref) {
  const KeyLess by_f3{2, 4};
  std::vector<P4> front;  // 3D-non-dominated projections of the prefix, sorted by_f3
  double vol3 = 0.0;      // 3D volume of front
  double volume = 0.0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const P4& p = pts[k];
    bool dominated = false;
    for (const P4& q : front) {
      if (WeaklyDominates3(q, p)) {
        dominated = true;
        break;
      }
    }
    if (!dominated) {
      front.erase(std::remove_if(front.begin(), front.end(),
                                 [&p](const P4& q) { return WeaklyDominates3(p, q); }),
                  front.end());
      front.insert(std::upper_bound(front.begin(), front.end(), p, by_f3), p);
      vol3 = Hv3Sorted(front, ref);
    }
    const double next_w = (k + 1 < pts.size()) ? pts[k + 1][3] : ref[3];
    volume += vol3 * (next_w - p[3]);
  }
  return volume;
}

}  // namespace

double Hypervolume(const std::vector<std::vector<double>>& points,
                   const std::vector<double>& ref) {
  const std::size_t d = ref.size();
  if (d == 0 || d > static_cast<std::size_t>(kMaxHypervolumeDimension)) {
    throw InvalidArgument("Hypervolume: exact computation supports 1 to " +
                                std::to_string(kMaxHypervolumeDimension) +
                                " objectives, got " + std::to_string(d));
  }
  for (double r : ref) {
    if (!std::isfinite(r)) throw InvalidArgument("Hypervolume: reference point not finite");
  }
  std::vector<P4> pts;
  pts.reserve(points.size());
  for (const std::vector<double>& p : points) {
    if (p.size() != d) {
      throw InvalidArgument("Hypervolume: point of size " + std::to_string(p.size()) +
                                  " with a reference point of size " + std::to_string(d));
    }
    bool used = true;
    for (std::size_t i = 0; i < d; ++i) used = used && p[i] < ref[i];  // false on NaN
    if (!used) continue;
    P4 q{0.0, 0.0, 0.0, 0.0};
    for (std::size_t i = 0; i < d; ++i) {
      if (std::isinf(p[i])) {
        throw InvalidArgument("Hypervolume: point with a -inf coordinate (unbounded)");
      }
      q[i] = p[i];
    }
    pts.push_back(q);
  }
  if (pts.empty()) return 0.0;

  // Sweep key: f1 for the 2D staircase, the last objective for the 3D and 4D sweeps.
  const int di = static_cast<int>(d);
  std::sort(pts.begin(), pts.end(), KeyLess{di == 2 ? 0 : di - 1, di});
  switch (di) {
    case 1:
      return Hv1(pts, ref.data());
    case 2:
      return Hv2Sorted(pts, ref.data());
    case 3:
      return Hv3Sorted(pts, ref.data());
    default:
      return Hv4Sorted(pts, ref.data());
  }
}

double HypervolumeImprovement(const std::vector<std::vector<double>>& points,
                              const std::vector<double>& p, const std::vector<double>& ref) {
  const std::size_t d = ref.size();
  if (p.size() != d) {
    throw InvalidArgument("HypervolumeImprovement: point of size " +
                                std::to_string(p.size()) + " with a reference point of size " +
                                std::to_string(d));
  }
  bool used = true;
  for (std::size_t i = 0; i < d; ++i) used = used && p[i] < ref[i];
  if (!used) return 0.0;
  // The used points projected onto [p, ref]; a point that weakly dominates p leaves nothing.
  std::vector<std::vector<double>> projected;
  for (const std::vector<double>& q : points) {
    if (q.size() != d) {
      throw InvalidArgument("HypervolumeImprovement: point of size " +
                                  std::to_string(q.size()) + " with a reference point of size " +
                                  std::to_string(d));
    }
    bool q_used = true, covers = true;
    std::vector<double> m(d);
    for (std::size_t i = 0; i < d; ++i) {
      q_used = q_used && q[i] < ref[i];
      covers = covers && q[i] <= p[i];
      m[i] = std::max(p[i], q[i]);
    }
    if (!q_used) continue;
    if (covers) return 0.0;
    projected.push_back(std::move(m));
  }
  // Keep the non-dominated projections (a dominated one adds nothing to the volume). In the
  // order of their sums (then lexicographic), a dominator comes before what it dominates, so
  // a projection is dominated iff one already kept weakly dominates it.
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t a = 0; a < projected.size(); ++a) {
    double s = 0.0;
    for (double v : projected[a]) s += v;
    order.emplace_back(s, a);
  }
  std::sort(order.begin(), order.end(), [&](const auto& x, const auto& y) {
    if (x.first != y.first) return x.first < y.first;
    return projected[x.second] < projected[y.second];
  });
  std::vector<std::vector<double>> kept;
  for (const auto& [s, a] : order) {
    bool dominated = false;
    for (const std::vector<double>& k : kept) {
      bool le = true;
      for (std::size_t i = 0; i < d && le; ++i) le = k[i] <= projected[a][i];
      if (le) {
        dominated = true;
        break;
      }
    }
    if (!dominated) kept.push_back(projected[a]);
  }
  double box = 1.0;
  for (std::size_t i = 0; i < d; ++i) box *= ref[i] - p[i];
  return std::max(0.0, box - Hypervolume(kept, ref));
}

std::vector<double> ExclusiveContributions(const std::vector<std::vector<double>>& points,
                                           const std::vector<double>& ref) {
  std::vector<double> out(points.size(), 0.0);
  std::vector<std::vector<double>> others;
  for (std::size_t k = 0; k < points.size(); ++k) {
    others.clear();
    for (std::size_t j = 0; j < points.size(); ++j) {
      if (j != k) others.push_back(points[j]);
    }
    out[k] = HypervolumeImprovement(others, points[k], ref);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Normalisation

Normalization NormalizationOf(const std::vector<std::vector<double>>& points) {
  if (points.empty()) throw InvalidArgument("NormalizationOf: empty set of points");
  const std::size_t m = points.front().size();
  if (m == 0) throw InvalidArgument("NormalizationOf: empty objective vector");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Normalization norm{std::vector<double>(m, nan), std::vector<double>(m, nan)};
  for (const std::vector<double>& p : points) {
    if (p.size() != m) throw InvalidArgument("NormalizationOf: vectors of different sizes");
    for (std::size_t i = 0; i < m; ++i) {
      if (std::isnan(p[i])) continue;
      if (std::isnan(norm.ideal[i]) || p[i] < norm.ideal[i]) norm.ideal[i] = p[i];
      if (std::isnan(norm.nadir[i]) || p[i] > norm.nadir[i]) norm.nadir[i] = p[i];
    }
  }
  return norm;
}

std::vector<double> Normalize(const std::vector<double>& f, const Normalization& norm) {
  if (f.size() != norm.ideal.size() || f.size() != norm.nadir.size()) {
    throw InvalidArgument("Normalize: sizes of f (" + std::to_string(f.size()) +
                                "), ideal (" + std::to_string(norm.ideal.size()) +
                                ") and nadir (" + std::to_string(norm.nadir.size()) +
                                ") differ");
  }
  std::vector<double> out(f.size(), 0.0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double width = norm.nadir[i] - norm.ideal[i];
    if (!std::isfinite(width) || width < 0.0) {
      throw InvalidArgument("Normalize: objective " + std::to_string(i) +
                                  " has a negative or non-finite range (ideal " +
                                  std::to_string(norm.ideal[i]) + ", nadir " +
                                  std::to_string(norm.nadir[i]) + ")");
    }
    out[i] = (width == 0.0) ? 0.0 : (f[i] - norm.ideal[i]) / width;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Scalarisation

std::vector<std::vector<double>> SimplexLatticeWeights(int m, int h) {
  if (m < 1 || h < 1) {
    throw InvalidArgument("SimplexLatticeWeights: need m >= 1 and h >= 1, got m = " +
                                std::to_string(m) + ", h = " + std::to_string(h));
  }
  // count = C(h + m - 1, m - 1), computed incrementally with an overflow guard.
  long double count = 1.0L;
  for (int j = 1; j < m; ++j) {
    count = count * static_cast<long double>(h + j) / static_cast<long double>(j);
    if (count > static_cast<long double>(kMaxLatticeWeights) + 0.5L) {
      throw InvalidArgument("SimplexLatticeWeights: more than " +
                                  std::to_string(kMaxLatticeWeights) + " weight vectors for m = " +
                                  std::to_string(m) + ", h = " + std::to_string(h));
    }
  }
  std::vector<std::vector<double>> out;
  out.reserve(static_cast<std::size_t>(count + 0.5L));
  // Enumerate compositions k of h in lexicographically decreasing order.
  std::vector<int> k(static_cast<std::size_t>(m), 0);
  k[0] = h;
  const double hd = static_cast<double>(h);
  while (true) {
    std::vector<double> w(static_cast<std::size_t>(m));
    for (int i = 0; i < m; ++i) w[i] = static_cast<double>(k[i]) / hd;
    out.push_back(std::move(w));
    // Next: the rightmost position i < m-1 with k[i] > 0 gives one unit to position i+1, and
    // everything to the right of i+1 is gathered into i+1.
    int i = m - 2;
    while (i >= 0 && k[i] == 0) --i;
    if (i < 0) break;
    --k[i];
    int rest = 1;
    for (int j = i + 1; j < m; ++j) {
      rest += k[j];
      k[j] = 0;
    }
    k[i + 1] = rest;
  }
  return out;
}

double AugmentedChebyshev(const std::vector<double>& fnorm, const std::vector<double>& w,
                          double rho) {
  if (fnorm.empty() || fnorm.size() != w.size()) {
    throw InvalidArgument("AugmentedChebyshev: sizes of f (" +
                                std::to_string(fnorm.size()) + ") and w (" +
                                std::to_string(w.size()) + ") must be equal and non-zero");
  }
  double max_term = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (std::size_t i = 0; i < fnorm.size(); ++i) {
    const double t = w[i] * fnorm[i];
    if (t > max_term || std::isnan(t)) max_term = t;
    sum += t;
  }
  return max_term + rho * sum;
}

// ---------------------------------------------------------------------------------------------
// Knee

int KneeIndex(const std::vector<std::vector<double>>& normalized_front) {
  int best = -1;
  double best_d2 = 0.0;
  for (std::size_t i = 0; i < normalized_front.size(); ++i) {
    const std::vector<double>& p = normalized_front[i];
    if (p.size() != normalized_front.front().size()) {
      throw InvalidArgument("KneeIndex: points of different sizes");
    }
    double d2 = 0.0;  // squared distance: same minimiser, no sqrt
    for (double v : p) d2 += v * v;
    if (std::isnan(d2)) continue;
    if (best < 0 || d2 < best_d2) {
      best = static_cast<int>(i);
      best_d2 = d2;
    }
  }
  return best;
}

}  // namespace ringtune
