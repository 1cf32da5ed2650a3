// Exact hypervolume (1 to 4 objectives), the hypervolume improvement of one point and every
// point's exclusive contribution.
#include "ringtune/tune/pareto.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <map>
#include <vector>
#include <string>
#include <utility>

#include "ringtune/config/errors.h"
#include "tuner/tune/contribution_cache.h"

namespace ringtune {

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
// (rx, ry). Keys f1 increase, values f2 strictly decrease. The steps are held in a sorted
// vector (the staircases here have at most a few hundred steps).
class Staircase {
 public:
  Staircase(double rx, double ry) : rx_(rx), ry_(ry) {}

  double area() const { return area_; }

  // Adds (x, y), x < rx, y < ry, updating the area.
  void Add(double x, double y) {
    using Step = std::pair<double, double>;
    auto it = std::upper_bound(front_.begin(), front_.end(), x,
                               [](double v, const Step& s) { return v < s.first; });
    if (it != front_.begin() && std::prev(it)->second <= y) return;  // weakly dominated
    it = std::lower_bound(front_.begin(), front_.end(), x,
                          [](const Step& s, double v) { return s.first < v; });
    double floor = (it == front_.begin()) ? ry_ : std::prev(it)->second;  // > y
    double cur_x = x;
    double added = 0.0;
    auto last = it;
    while (last != front_.end() && last->second >= y) {  // points dominated by (x, y)
      added += (last->first - cur_x) * (floor - y);
      cur_x = last->first;
      floor = last->second;
      ++last;
    }
    const double next_x = (last == front_.end()) ? rx_ : last->first;
    added += (next_x - cur_x) * (floor - y);
    if (it == last) {
      front_.insert(it, Step(x, y));
    } else {  // (x, y) replaces the steps it dominates
      *it = Step(x, y);
      front_.erase(it + 1, last);
    }
    area_ += added;
  }

 private:
  double rx_, ry_;
  double area_ = 0.0;
  std::vector<std::pair<double, double>> front_;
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

namespace {

/// The points of a list but one (ExclusiveContributions' "others", without copying them).
struct AllBut {
  const std::vector<std::vector<double>>& all;
  std::size_t skip;  // all.size(): none
  std::size_t size() const { return skip < all.size() ? all.size() - 1 : all.size(); }
  const std::vector<double>& operator[](std::size_t i) const { return all[i < skip ? i : i + 1]; }
};

void CheckSize(const std::vector<double>& q, std::size_t d) {
  if (q.size() != d) {
    throw InvalidArgument("HypervolumeImprovement: point of size " + std::to_string(q.size()) +
                          " with a reference point of size " + std::to_string(d));
  }
}

/// What MinimalProjections() found: p unused, p weakly dominated by a used point, or the rows.
enum class Projected { kUnused, kCovered, kRows };

/// The used points projected onto [p, ref] (max(p, q) componentwise), of which only the
/// non-dominated ones, once each, into *rows (d values a row). Which are kept does not depend on
/// the order they are found in: they are the minimal elements of the projections, as a set.
Projected MinimalProjections(const AllBut& points, const std::vector<double>& p,
                             const std::vector<double>& ref, std::vector<double>* rows) {
  const std::size_t d = ref.size();
  CheckSize(p, d);
  rows->clear();
  bool used = true;
  for (std::size_t i = 0; i < d; ++i) used = used && p[i] < ref[i];
  if (!used) return Projected::kUnused;
  // The used points projected onto [p, ref]; a point that weakly dominates p leaves nothing.
  std::vector<double> projected;  // row a: projected[a * d .. a * d + d)
  projected.reserve(points.size() * d);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::vector<double>& q = points[k];
    CheckSize(q, d);
    bool q_used = true, covers = true;
    for (std::size_t i = 0; i < d; ++i) {
      q_used = q_used && q[i] < ref[i];
      covers = covers && q[i] <= p[i];
    }
    if (!q_used) continue;
    if (covers) return Projected::kCovered;
    for (std::size_t i = 0; i < d; ++i) projected.push_back(std::max(p[i], q[i]));
  }
  const std::size_t count = d > 0 ? projected.size() / d : 0;
  auto row = [&](std::size_t a) { return projected.data() + a * d; };
  // Keep the non-dominated projections, once each (a dominated one adds nothing to the
  // volume). Which are kept does not depend on the order they are found in, and Hypervolume()
  // sorts them in its own total order: the same set gives the same bits.
  std::vector<std::size_t> kept_rows;
  if (d == 3) {
    // In lexicographic order, a dominator comes before what it dominates: a projection is
    // dominated iff a kept one has f2 <= and f3 <=, which the kept ones' (f2, f3) staircase
    // (f2 increasing, f3 strictly decreasing) answers with one search.
    std::vector<std::size_t> lex(count);
    for (std::size_t a = 0; a < count; ++a) lex[a] = a;
    std::sort(lex.begin(), lex.end(), [&](std::size_t x, std::size_t y) {
      return std::lexicographical_compare(row(x), row(x) + 3, row(y), row(y) + 3);
    });
    using Step = std::pair<double, double>;
    std::vector<Step> stairs;
    for (std::size_t a : lex) {
      const double y1 = row(a)[1], y2 = row(a)[2];
      auto it = std::upper_bound(stairs.begin(), stairs.end(), y1,
                                 [](double v, const Step& t) { return v < t.first; });
      if (it != stairs.begin() && std::prev(it)->second <= y2) continue;  // weakly dominated
      kept_rows.push_back(a);
      auto lo = std::lower_bound(stairs.begin(), stairs.end(), y1,
                                 [](const Step& t, double v) { return t.first < v; });
      auto hi = lo;
      while (hi != stairs.end() && hi->second >= y2) ++hi;  // the steps it dominates
      if (lo == hi) {
        stairs.insert(lo, Step(y1, y2));
      } else {
        *lo = Step(y1, y2);
        stairs.erase(lo + 1, hi);
      }
    }
  } else {
    // In the order of their sums (then lexicographic), a dominator comes before what it
    // dominates, so a projection is dominated iff one already kept weakly dominates it.
    std::vector<std::pair<double, std::size_t>> order;
    order.reserve(count);
    for (std::size_t a = 0; a < count; ++a) {
      double s = 0.0;
      for (std::size_t i = 0; i < d; ++i) s += row(a)[i];
      order.emplace_back(s, a);
    }
    std::sort(order.begin(), order.end(), [&](const auto& x, const auto& y) {
      if (x.first != y.first) return x.first < y.first;
      return std::lexicographical_compare(row(x.second), row(x.second) + d, row(y.second),
                                          row(y.second) + d);
    });
    for (const auto& [s, a] : order) {
      bool dominated = false;
      for (std::size_t k : kept_rows) {
        bool le = true;
        for (std::size_t i = 0; i < d && le; ++i) le = row(k)[i] <= row(a)[i];
        if (le) {
          dominated = true;
          break;
        }
      }
      if (!dominated) kept_rows.push_back(a);
    }
  }
  rows->reserve(kept_rows.size() * d);
  for (std::size_t a : kept_rows) rows->insert(rows->end(), row(a), row(a) + d);
  return Projected::kRows;
}

/// The volume of [p, ref] less the hypervolume of MinimalProjections()' rows: p's improvement.
double ImprovementOfRows(const std::vector<double>& rows, const std::vector<double>& p,
                         const std::vector<double>& ref) {
  const std::size_t d = ref.size();
  std::vector<std::vector<double>> kept;
  kept.reserve(d > 0 ? rows.size() / d : 0);
  for (std::size_t a = 0; a < rows.size(); a += d) {
    kept.emplace_back(rows.begin() + static_cast<long>(a), rows.begin() + static_cast<long>(a + d));
  }
  double box = 1.0;
  for (std::size_t i = 0; i < d; ++i) box *= ref[i] - p[i];
  return std::max(0.0, box - Hypervolume(kept, ref));
}

/// HypervolumeImprovement() of p over `points` (AllBut).
double ImprovementOver(const AllBut& points, const std::vector<double>& p,
                       const std::vector<double>& ref) {
  std::vector<double> rows;
  if (MinimalProjections(points, p, ref, &rows) != Projected::kRows) return 0.0;
  return ImprovementOfRows(rows, p, ref);
}

}  // namespace

double HypervolumeImprovement(const std::vector<std::vector<double>>& points,
                              const std::vector<double>& p, const std::vector<double>& ref) {
  return ImprovementOver(AllBut{points, points.size()}, p, ref);
}

std::vector<double> ExclusiveContributions(const std::vector<std::vector<double>>& points,
                                           const std::vector<double>& ref) {
  std::vector<double> out(points.size(), 0.0);
  for (std::size_t k = 0; k < points.size(); ++k) {
    out[k] = ImprovementOver(AllBut{points, k}, points[k], ref);
  }
  return out;
}

std::vector<double> ContributionCache::Contributions(
    const std::vector<long>& keys, const std::vector<std::vector<double>>& points,
    const std::vector<double>& ref) {
  if (keys.size() != points.size()) {
    throw InvalidArgument("ContributionCache: " + std::to_string(keys.size()) + " keys for " +
                          std::to_string(points.size()) + " points");
  }
  const std::size_t d = ref.size();
  for (const std::vector<double>& q : points) CheckSize(q, d);
  std::map<long, std::size_t> index;  // key -> position in points
  for (std::size_t k = 0; k < keys.size(); ++k) {
    if (!index.emplace(keys[k], k).second) {
      throw InvalidArgument("ContributionCache: key " + std::to_string(keys[k]) + " repeated");
    }
  }
  if (ref != ref_) {
    entries_.clear();
    ref_ = ref;
  }
  auto used = [&](const std::vector<double>& q) {
    bool u = true;
    for (std::size_t i = 0; i < d; ++i) u = u && q[i] < ref[i];
    return u;
  };
  // What changed since the last call: the points gone (or moved) and the points new (or moved).
  std::vector<const std::vector<double>*> gone, added;
  for (const auto& [key, entry] : entries_) {
    const auto it = index.find(key);
    if ((it == index.end() || points[it->second] != entry.point) && used(entry.point)) {
      gone.push_back(&entry.point);
    }
  }
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const auto it = entries_.find(keys[k]);
    if ((it == entries_.end() || it->second.point != points[k]) && used(points[k])) {
      added.push_back(&points[k]);
    }
  }
  std::vector<double> projection(d);
  // Whether row set `rows` (MinimalProjections() of p) holds a row equal to / weakly
  // dominating `projection`.
  auto holds = [&](const std::vector<double>& rows, bool equal) {
    for (std::size_t a = 0; a < rows.size(); a += d) {
      bool match = true;
      for (std::size_t i = 0; i < d && match; ++i) {
        match = equal ? rows[a + i] == projection[i] : rows[a + i] <= projection[i];
      }
      if (match) return true;
    }
    return false;
  };
  std::map<long, Entry> next;
  std::vector<double> out(points.size(), 0.0);
  reused_ = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::vector<double>& p = points[k];
    const auto it = entries_.find(keys[k]);
    bool valid = it != entries_.end() && it->second.point == p &&
                 it->second.state != static_cast<int>(Projected::kCovered);
    if (valid && it->second.state == static_cast<int>(Projected::kRows)) {
      const std::vector<double>& rows = it->second.rows;
      // A point gone changes the minimal projections only if its projection was one of them.
      for (const std::vector<double>* q : gone) {
        if (!valid) break;
        for (std::size_t i = 0; i < d; ++i) projection[i] = std::max(p[i], (*q)[i]);
        valid = !holds(rows, true);
      }
      // A new point changes them only if it covers p or its projection is not weakly
      // dominated by one of them.
      for (const std::vector<double>* q : added) {
        if (!valid) break;
        bool covers = true;
        for (std::size_t i = 0; i < d; ++i) {
          covers = covers && (*q)[i] <= p[i];
          projection[i] = std::max(p[i], (*q)[i]);
        }
        valid = !covers && holds(rows, false);
      }
    }
    Entry entry;
    if (valid) {
      entry = std::move(it->second);
      ++reused_;
    } else {
      entry.point = p;
      entry.state = static_cast<int>(MinimalProjections(AllBut{points, k}, p, ref, &entry.rows));
      entry.value = entry.state == static_cast<int>(Projected::kRows)
                        ? ImprovementOfRows(entry.rows, p, ref)
                        : 0.0;
    }
    out[k] = entry.value;
    next.emplace(keys[k], std::move(entry));
  }
  entries_ = std::move(next);
  return out;
}

}  // namespace ringtune
