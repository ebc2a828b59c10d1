#include "core/assets/polygon.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/assets/sweep_triangulation.h"

namespace toponav::assets {

namespace {

constexpr double kPointEps = 1e-6;  // metres: points closer than this are the same point

double dist(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.z - b.z); }

// Closed point-in-triangle test for a triangle wound with orientation `sign`.
bool inTriangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c, double sign) {
  const double eps = 1e-12;
  return sign * cross2(a, b, p) >= -eps && sign * cross2(b, c, p) >= -eps &&
         sign * cross2(c, a, p) >= -eps;
}

bool collinear(const Vec2& a, const Vec2& b, const Vec2& c) {
  return std::abs(cross2(a, b, c)) <= 1e-12 + 1e-9 * dist(a, b) * dist(b, c);
}

// Large outlines: drop collinear corners, then the O(n log n) sweep. False if not simple.
bool sweepTriangulation(const std::vector<Vec2>& poly, const std::vector<int>& idx, double sign,
                        std::vector<std::array<int, 3>>* out) {
  std::vector<int> keep;  // a dropped corner can make its neighbours collinear: hence the stack
  for (int i : idx) {
    keep.push_back(i);
    while (keep.size() >= 3 &&
           collinear(poly[keep[keep.size() - 3]], poly[keep[keep.size() - 2]], poly[keep.back()]))
      keep.erase(keep.end() - 2);
  }
  for (bool changed = true; changed && keep.size() >= 3;) {  // the same across the closing edge
    const std::size_t n = keep.size();
    changed = true;
    if (collinear(poly[keep[n - 2]], poly[keep[n - 1]], poly[keep[0]]))
      keep.pop_back();
    else if (collinear(poly[keep[n - 1]], poly[keep[0]], poly[keep[1]]))
      keep.erase(keep.begin());
    else
      changed = false;
  }
  if (keep.size() < 3) return false;
  if (sign < 0) std::reverse(keep.begin(), keep.end());
  std::vector<Vec2> pts;
  for (int i : keep) pts.push_back(poly[i]);
  std::vector<std::array<int, 3>> local;
  if (!triangulateSimplePolygon(pts, &local)) return false;
  for (const auto& t : local) {
    std::array<int, 3> g{keep[t[0]], keep[t[1]], keep[t[2]]};
    if (sign < 0) std::swap(g[1], g[2]);  // wound like the polygon
    out->push_back(g);
  }
  return true;
}

}  // namespace

double signedArea(const std::vector<Vec2>& poly) {
  double a = 0.0;
  for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
    const Vec2& p = poly[i];
    const Vec2& q = poly[(i + 1) % n];
    a += p.x * q.z - q.x * p.z;
  }
  return 0.5 * a;
}

double cross2(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x - a.x) * (c.z - a.z) - (b.z - a.z) * (c.x - a.x);
}

std::vector<std::array<int, 3>> triangulatePolygon(const std::vector<Vec2>& poly,
                                                   std::uint64_t* budget, Triangulator how) {
  // One unit per corner or point test; running out abandons the outline.
  auto spend = [budget]() {
    if (!budget) return true;
    if (*budget == 0) return false;
    --*budget;
    return true;
  };
  std::vector<int> idx;
  for (int i = 0; i < static_cast<int>(poly.size()); ++i) {
    if (!std::isfinite(poly[i].x) || !std::isfinite(poly[i].z)) continue;
    if (idx.empty() || dist(poly[i], poly[idx.back()]) > kPointEps) idx.push_back(i);
  }
  while (idx.size() > 1 && dist(poly[idx.front()], poly[idx.back()]) <= kPointEps) idx.pop_back();
  std::vector<std::array<int, 3>> out;
  if (idx.size() < 3) return out;
  std::vector<Vec2> clean;
  for (int i : idx) clean.push_back(poly[i]);
  const double area = signedArea(clean);
  if (std::abs(area) < 1e-12) return out;
  const double sign = area > 0 ? 1.0 : -1.0;
  if (how == Triangulator::Auto && idx.size() > kEarClippingMaxPoints &&
      sweepTriangulation(poly, idx, sign, &out))
    return out;
  auto at = [&](std::size_t k) -> const Vec2& { return poly[idx[k]]; };

  while (idx.size() > 3) {
    const std::size_t n = idx.size();
    bool changed = false;
    for (std::size_t i = 0; i < n && !changed; ++i) {
      if (!spend()) return {};
      if (collinear(at((i + n - 1) % n), at(i), at((i + 1) % n))) {
        idx.erase(idx.begin() + static_cast<long>(i));
        changed = true;
      }
    }
    if (changed) continue;
    std::size_t best = n;
    double bestCross = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t ip = (i + n - 1) % n, in = (i + 1) % n;
      const Vec2 &a = at(ip), &b = at(i), &c = at(in);
      const double cr = sign * cross2(a, b, c);
      if (cr > bestCross) {
        bestCross = cr;
        best = i;
      }
      if (cr <= 0) continue;  // reflex corner
      bool empty = true;
      for (std::size_t j = 0; j < n && empty; ++j) {
        if (j == ip || j == i || j == in) continue;
        if (!spend()) return {};
        const Vec2& p = at(j);
        if (dist(p, a) <= kPointEps || dist(p, b) <= kPointEps || dist(p, c) <= kPointEps) continue;
        if (inTriangle(p, a, b, c, sign)) empty = false;
      }
      if (empty) {
        out.push_back({idx[ip], idx[i], idx[in]});
        idx.erase(idx.begin() + static_cast<long>(i));
        changed = true;
        break;
      }
    }
    if (!changed) {  // no ear (self-intersecting outline): cut the most convex corner
      const std::size_t i = best;
      out.push_back({idx[(i + n - 1) % n], idx[i], idx[(i + 1) % n]});
      idx.erase(idx.begin() + static_cast<long>(i));
    }
  }
  if (sign * cross2(at(0), at(1), at(2)) > 1e-12) out.push_back({idx[0], idx[1], idx[2]});
  return out;
}

std::vector<Vec2> clipConvex(const std::vector<Vec2>& subject, const std::vector<Vec2>& clip) {
  if (subject.size() < 3 || clip.size() < 3) return {};
  const double sign = signedArea(clip) >= 0 ? 1.0 : -1.0;
  std::vector<Vec2> out = subject;
  for (std::size_t e = 0; e < clip.size() && !out.empty(); ++e) {
    const Vec2& a = clip[e];
    const Vec2& b = clip[(e + 1) % clip.size()];
    std::vector<Vec2> in = std::move(out);
    out.clear();
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Vec2& p = in[i];
      const Vec2& q = in[(i + 1) % in.size()];
      const double dp = sign * cross2(a, b, p), dq = sign * cross2(a, b, q);
      if (dp >= 0) out.push_back(p);
      if ((dp >= 0) != (dq >= 0)) {
        const double t = dp / (dp - dq);
        out.push_back({p.x + t * (q.x - p.x), p.z + t * (q.z - p.z)});
      }
    }
  }
  if (out.size() < 3) out.clear();
  return out;
}

bool insidePolygon(const std::vector<Vec2>& poly, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.z > p.z) != (b.z > p.z) && p.x < (b.x - a.x) * (p.z - a.z) / (b.z - a.z) + a.x) in = !in;
  }
  return in;
}

}  // namespace toponav::assets
