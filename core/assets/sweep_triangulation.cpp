#include "core/assets/sweep_triangulation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <utility>

#include "core/assets/polygon.h"

namespace toponav::assets {

namespace {

// The sweep runs from high z to low z; ties go to the smaller x, then the smaller index, so no
// two corners share a place in the order (a symbolic tilt of the sweep line).
struct Sweep {
  const std::vector<Vec2>& p;
  std::vector<int> rank;   // rank[i]: place of corner i in the sweep (0 = first)
  std::vector<int> order;  // order[k]: the corner at place k

  explicit Sweep(const std::vector<Vec2>& pts) : p(pts), rank(pts.size()), order(pts.size()) {
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      if (p[a].z != p[b].z) return p[a].z > p[b].z;
      if (p[a].x != p[b].x) return p[a].x < p[b].x;
      return a < b;
    });
    for (int k = 0; k < n(); ++k) rank[order[k]] = k;
  }
  int n() const { return static_cast<int>(p.size()); }
  int next(int i) const { return i + 1 == n() ? 0 : i + 1; }
  int prev(int i) const { return i == 0 ? n() - 1 : i - 1; }
  bool above(int a, int b) const { return rank[a] < rank[b]; }
  // Edge e runs from corner e to corner e + 1.
  int upper(int e) const { return above(e, next(e)) ? e : next(e); }
  int lower(int e) const { return above(e, next(e)) ? next(e) : e; }
  // > 0 when q lies left of edge e, seen from its lower end towards its upper end.
  double side(int e, const Vec2& q) const { return cross2(p[lower(e)], p[upper(e)], q); }
};

struct Corner {
  int v;
};

// Left-to-right order of the edges crossing the sweep line. The edge that entered later has its
// upper end on the line: it is placed by the side of the older edge that end lies on.
struct EdgeOrder {
  using is_transparent = void;
  const Sweep* s;
  bool operator()(int a, int b) const {
    if (a == b) return false;
    if (!s->above(s->upper(a), s->upper(b))) {
      double d = s->side(b, s->p[s->upper(a)]);
      if (d == 0) d = s->side(b, s->p[s->lower(a)]);
      return d > 0;
    }
    double d = s->side(a, s->p[s->upper(b)]);
    if (d == 0) d = s->side(a, s->p[s->lower(b)]);
    return d < 0;
  }
  bool operator()(int e, Corner c) const { return s->side(e, s->p[c.v]) < 0; }
  bool operator()(Corner c, int e) const { return s->side(e, s->p[c.v]) > 0; }
};

using Status = std::set<int, EdgeOrder>;

int orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double v = cross2(a, b, c);
  return (v > 0) - (v < 0);
}

bool onSegment(const Vec2& a, const Vec2& b, const Vec2& q) {  // q collinear with a, b
  return std::min(a.x, b.x) <= q.x && q.x <= std::max(a.x, b.x) && std::min(a.z, b.z) <= q.z &&
         q.z <= std::max(a.z, b.z);
}

bool segmentsMeet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) ||
         (o3 == 0 && onSegment(c, d, a)) || (o4 == 0 && onSegment(c, d, b));
}

// Edges e and f meet anywhere but at a corner they share.
bool edgesMeet(const Sweep& s, int e, int f) {
  if (e == f) return false;
  if (s.next(f) == e) std::swap(e, f);
  if (s.next(e) == f) {  // neighbours: they meet elsewhere only if they overlap along a line
    const Vec2 &a = s.p[e], &m = s.p[f], &b = s.p[s.next(f)];
    return orient(a, m, b) == 0 && (onSegment(a, m, b) || onSegment(m, b, a));
  }
  return segmentsMeet(s.p[e], s.p[s.next(e)], s.p[f], s.p[s.next(f)]);
}

// Shamos-Hoey: the first crossing in sweep order is between edges that are neighbours on the
// sweep line at some event before it.
bool isSimple(const Sweep& s) {
  Status status(EdgeOrder{&s});
  std::vector<Status::iterator> where(s.n(), status.end());
  for (int v : s.order) {
    for (int e : {s.prev(v), v}) {
      if (s.lower(e) != v) continue;
      const auto it = where[e];
      if (it == status.end()) return false;
      const auto after = std::next(it);
      if (it != status.begin() && after != status.end() && edgesMeet(s, *std::prev(it), *after))
        return false;
      status.erase(it);
    }
    for (int e : {s.prev(v), v}) {
      if (s.upper(e) != v) continue;
      const auto [it, fresh] = status.insert(e);
      if (!fresh) return false;
      where[e] = it;
      if (it != status.begin() && edgesMeet(s, *std::prev(it), e)) return false;
      const auto after = std::next(it);
      if (after != status.end() && edgesMeet(s, e, *after)) return false;
    }
  }
  return true;
}

enum class Kind { Start, Split, End, Merge, Regular };

// Diagonals that split the (counter-clockwise, simple) outline into z-monotone pieces.
bool monotoneDiagonals(const Sweep& s, std::vector<std::pair<int, int>>* diagonals) {
  const int n = s.n();
  std::vector<Kind> kind(n);
  for (int v = 0; v < n; ++v) {
    const int a = s.prev(v), b = s.next(v);
    const bool convex = cross2(s.p[a], s.p[v], s.p[b]) > 0;
    if (s.above(v, a) && s.above(v, b))
      kind[v] = convex ? Kind::Start : Kind::Split;
    else if (s.above(a, v) && s.above(b, v))
      kind[v] = convex ? Kind::End : Kind::Merge;
    else
      kind[v] = Kind::Regular;
  }
  // Only edges that run downwards (the interior on their right) enter the status.
  Status status(EdgeOrder{&s});
  std::vector<Status::iterator> where(n, status.end());
  std::vector<int> helper(n, -1);
  auto insert = [&](int e, int v) {
    const auto [it, fresh] = status.insert(e);
    where[e] = it;
    helper[e] = v;
    return fresh;
  };
  auto closeAt = [&](int e, int v) {  // edge e ends at v; a merge helper gets its diagonal
    if (where[e] == status.end()) return false;
    if (kind[helper[e]] == Kind::Merge) diagonals->push_back({v, helper[e]});
    status.erase(where[e]);
    where[e] = status.end();
    return true;
  };
  auto passLeft = [&](int v) {  // the edge left of v: a merge helper gets its diagonal
    const auto it = status.lower_bound(Corner{v});
    if (it == status.begin()) return false;
    const int e = *std::prev(it);
    if (kind[helper[e]] == Kind::Merge) diagonals->push_back({v, helper[e]});
    helper[e] = v;
    return true;
  };
  for (int v : s.order) {
    const int in = s.prev(v);  // edge in runs prev(v) -> v; edge v runs v -> next(v)
    bool ok = true;
    switch (kind[v]) {
      case Kind::Start:
        ok = insert(v, v);
        break;
      case Kind::End:
        ok = closeAt(in, v);
        break;
      case Kind::Split: {
        const auto it = status.lower_bound(Corner{v});
        if (it == status.begin()) return false;
        const int e = *std::prev(it);
        diagonals->push_back({v, helper[e]});
        helper[e] = v;
        ok = insert(v, v);
        break;
      }
      case Kind::Merge:
        ok = closeAt(in, v) && passLeft(v);
        break;
      case Kind::Regular:
        ok = s.above(in, v) ? closeAt(in, v) && insert(v, v) : passLeft(v);
        break;
    }
    if (!ok) return false;
  }
  return true;
}

// The pieces the diagonals cut the outline into, each a counter-clockwise cycle of corners.
bool pieces(const Sweep& s, const std::vector<std::pair<int, int>>& diagonals,
            std::vector<std::vector<int>>* out) {
  struct Half {
    int from, to;
    double angle;
  };
  std::vector<Half> h;
  auto add = [&](int a, int b) {
    h.push_back({a, b, std::atan2(s.p[b].z - s.p[a].z, s.p[b].x - s.p[a].x)});
  };
  for (int i = 0; i < s.n(); ++i) add(i, s.next(i)), add(s.next(i), i);
  for (const auto& [a, b] : diagonals) add(a, b), add(b, a);
  std::sort(h.begin(), h.end(), [](const Half& a, const Half& b) {
    return a.from != b.from ? a.from < b.from : a.angle < b.angle;
  });
  std::vector<int> first(s.n() + 1, 0);
  for (const Half& e : h) ++first[e.from + 1];
  for (int v = 0; v < s.n(); ++v) first[v + 1] += first[v];
  std::map<std::pair<int, int>, int> id;
  for (int k = 0; k < static_cast<int>(h.size()); ++k)
    if (!id.emplace(std::make_pair(h[k].from, h[k].to), k).second) return false;
  std::vector<char> used(h.size(), 0);
  for (int i = 0; i < s.n(); ++i) used[id.at({s.next(i), i})] = 1;  // the outside
  for (int start = 0; start < static_cast<int>(h.size()); ++start) {
    if (used[start]) continue;
    std::vector<int> cycle;
    for (int k = start; !used[k];) {
      used[k] = 1;
      cycle.push_back(h[k].from);
      // Arriving at w from u, the piece on the left continues with the edge next clockwise
      // from w -> u.
      const int w = h[k].to, back = id.at({w, h[k].from});
      const int deg = first[w + 1] - first[w];
      k = first[w] + (back - first[w] + deg - 1) % deg;
    }
    if (cycle.size() < 3) return false;
    out->push_back(std::move(cycle));
  }
  return true;
}

// Linear-time triangulation of one z-monotone piece (counter-clockwise corners).
bool triangulateMonotone(const Sweep& s, const std::vector<int>& piece,
                         std::vector<std::array<int, 3>>* out) {
  const int m = static_cast<int>(piece.size());
  auto emit = [&](int a, int b, int c) {
    if (cross2(s.p[a], s.p[b], s.p[c]) < 0) std::swap(b, c);
    out->push_back({a, b, c});
  };
  int top = 0, bottom = 0;
  for (int k = 1; k < m; ++k) {
    if (s.above(piece[k], piece[top])) top = k;
    if (s.above(piece[bottom], piece[k])) bottom = k;
  }
  // Forward from the top runs down the left chain, backward down the right one.
  std::vector<std::pair<int, bool>> u{{piece[top], true}};  // corner, on the left chain
  int l = (top + 1) % m, r = (top + m - 1) % m, lastL = piece[top], lastR = piece[top];
  while (l != bottom || r != bottom) {
    const bool takeLeft = r == bottom || (l != bottom && s.above(piece[l], piece[r]));
    const int v = takeLeft ? piece[l] : piece[r];
    int& last = takeLeft ? lastL : lastR;
    if (!s.above(last, v)) return false;  // not monotone
    last = v;
    u.push_back({v, takeLeft});
    if (takeLeft)
      l = (l + 1) % m;
    else
      r = (r + m - 1) % m;
  }
  if (!s.above(lastL, piece[bottom]) || !s.above(lastR, piece[bottom])) return false;
  std::vector<std::pair<int, bool>> stack{u[0], u[1]};
  for (std::size_t j = 2; j < u.size(); ++j) {
    const auto [v, left] = u[j];
    if (left != stack.back().second) {
      for (std::size_t i = 0; i + 1 < stack.size(); ++i)
        emit(v, stack[i].first, stack[i + 1].first);
      stack = {u[j - 1], u[j]};
      continue;
    }
    auto last = stack.back();
    stack.pop_back();
    while (!stack.empty()) {
      const int t = stack.back().first;
      const double turn =
          left ? cross2(s.p[t], s.p[last.first], s.p[v]) : cross2(s.p[v], s.p[last.first], s.p[t]);
      if (turn <= 0) break;
      emit(t, last.first, v);
      last = stack.back();
      stack.pop_back();
    }
    stack.push_back(last);
    stack.push_back(u[j]);
  }
  for (std::size_t i = 0; i + 1 < stack.size(); ++i)
    emit(piece[bottom], stack[i].first, stack[i + 1].first);
  return true;
}

/// Enough finite corners to sort: what every sweep needs before it is built.
bool sweepable(const std::vector<Vec2>& poly) {
  if (poly.size() < 3) return false;
  for (const Vec2& q : poly)
    if (!std::isfinite(q.x) || !std::isfinite(q.z)) return false;
  return true;
}

}  // namespace

bool isSimplePolygon(const std::vector<Vec2>& poly) {
  return sweepable(poly) && isSimple(Sweep(poly));
}

bool triangulateSimplePolygon(const std::vector<Vec2>& poly, std::vector<std::array<int, 3>>* out) {
  if (!sweepable(poly)) return false;
  const Sweep s(poly);  // one sort serves the simplicity test and the triangulation
  if (!isSimple(s)) return false;
  const double area = signedArea(poly);
  if (!(area > 0)) return false;
  std::vector<std::pair<int, int>> diagonals;
  std::vector<std::vector<int>> parts;
  if (!monotoneDiagonals(s, &diagonals) || !pieces(s, diagonals, &parts)) return false;
  std::vector<std::array<int, 3>> tris;
  for (const auto& piece : parts)
    if (!triangulateMonotone(s, piece, &tris)) return false;
  // The triangles must tile the outline: n - 2 of them, none reversed, the same area.
  if (tris.size() != poly.size() - 2) return false;
  double sum = 0.0;
  for (const auto& t : tris) {
    const double a = 0.5 * cross2(poly[t[0]], poly[t[1]], poly[t[2]]);
    if (a < -1e-9 * area) return false;
    sum += std::abs(a);
  }
  if (std::abs(sum - area) > 1e-7 * area) return false;
  out->insert(out->end(), tris.begin(), tris.end());
  return true;
}

}  // namespace toponav::assets
