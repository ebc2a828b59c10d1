#include "core/assets/wall_geometry.h"

#include <algorithm>
#include <cmath>

#include "core/assets/polygon.h"

namespace toponav::assets {

namespace {

Vec2 add(const Vec2& a, const Vec2& b, double s = 1.0) { return {a.x + s * b.x, a.z + s * b.z}; }
Vec2 sub(const Vec2& a, const Vec2& b) { return {a.x - b.x, a.z - b.z}; }
Vec2 lerp(const Vec2& a, const Vec2& b, double t) { return add(a, sub(b, a), t); }
double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.z * b.z; }
double len(const Vec2& a) { return std::hypot(a.x, a.z); }
Vec2 leftOf(const Vec2& d) { return {d.z, -d.x}; }

using Interval = std::pair<double, double>;

// Union of intervals, sorted.
std::vector<Interval> merged(std::vector<Interval> v) {
  std::sort(v.begin(), v.end());
  std::vector<Interval> out;
  for (const auto& i : v) {
    if (i.second <= i.first) continue;
    if (!out.empty() && i.first <= out.back().second + 1e-9)
      out.back().second = std::max(out.back().second, i.second);
    else
      out.push_back(i);
  }
  return out;
}

// [lo, hi] minus the (merged) intervals in `cut`.
std::vector<Interval> complement(double lo, double hi, const std::vector<Interval>& cut) {
  std::vector<Interval> out;
  double y = lo;
  for (const auto& c : cut) {
    if (c.first > y + 1e-6) out.push_back({y, std::min(c.first, hi)});
    y = std::max(y, c.second);
    if (y >= hi) break;
  }
  if (hi > y + 1e-6) out.push_back({y, hi});
  return out;
}

// a minus b (both merged).
std::vector<Interval> difference(const std::vector<Interval>& a, const std::vector<Interval>& b) {
  std::vector<Interval> out;
  for (const auto& i : a)
    for (const auto& piece : complement(i.first, i.second, b)) out.push_back(piece);
  return out;
}

// A solid run of a slab: from y0 up to y1, or up to the (sloped) wall top.
struct Solid {
  double y0, y1;
  bool toTop;
};

}  // namespace

double WallSegment::length() const { return len(sub(c1, c0)); }

Vec2 WallSegment::direction() const {
  const double l = length();
  return l > 0 ? Vec2{(c1.x - c0.x) / l, (c1.z - c0.z) / l} : Vec2{1, 0};
}

std::vector<WallSegment> wallSegments(const WallInput& w, double maxArcStep) {
  std::vector<WallSegment> out;
  const Vec2 chord = sub(w.end, w.start);
  const double L = len(chord);
  if (L < 1e-9) return out;
  const double half = 0.5 * w.thickness;
  const Vec2 dir{chord.x / L, chord.z / L};
  const double ext = w.arcExtent;
  if (std::abs(ext) < 1e-6) {
    WallSegment s;
    s.c0 = add(w.start, dir, -w.extendStart);
    s.c1 = add(w.end, dir, w.extendEnd);
    const Vec2 n = leftOf(dir);
    s.l0 = add(s.c0, n, half), s.l1 = add(s.c1, n, half);
    s.r0 = add(s.c0, n, -half), s.r1 = add(s.c1, n, -half);
    s.h0 = w.heightStart, s.h1 = w.heightEnd;
    s.s0 = -w.extendStart;
    s.capStart = !w.joinedStart, s.capEnd = !w.joinedEnd;
    out.push_back(s);
    return out;
  }
  // Circle through both ends; the arc bulges to the left for a positive extent.
  const Vec2 mid = lerp(w.start, w.end, 0.5);
  const Vec2 left = leftOf(dir);
  const double dc = 0.5 * L / std::tan(0.5 * ext);
  const Vec2 centre = add(mid, left, -dc);
  const double r = std::hypot(0.5 * L, dc);
  const double a0 = std::atan2(w.start.z - centre.z, w.start.x - centre.x);
  double sweep = std::abs(ext);
  {
    const double am = a0 + 0.5 * sweep;
    const Vec2 m{centre.x + r * std::cos(am), centre.z + r * std::sin(am)};
    if ((dot(sub(m, mid), left) > 0) != (ext > 0)) sweep = -sweep;
  }
  const int n = std::max(1, static_cast<int>(std::ceil(std::abs(ext) / maxArcStep - 1e-4)));
  const double sgn = sweep > 0 ? 1.0 : -1.0;
  auto point = [&](double a) {
    return Vec2{centre.x + r * std::cos(a), centre.z + r * std::sin(a)};
  };
  auto tangent = [&](double a) { return Vec2{-sgn * std::sin(a), sgn * std::cos(a)}; };
  double s = 0.0;
  for (int k = 0; k < n; ++k) {
    const double aa = a0 + sweep * k / n, ab = a0 + sweep * (k + 1) / n;
    WallSegment seg;
    seg.c0 = point(aa), seg.c1 = point(ab);
    if (k == 0) seg.c0 = w.start;
    if (k == n - 1) seg.c1 = w.end;
    const Vec2 na = leftOf(tangent(aa)), nb = leftOf(tangent(ab));
    seg.l0 = add(seg.c0, na, half), seg.r0 = add(seg.c0, na, -half);
    seg.l1 = add(seg.c1, nb, half), seg.r1 = add(seg.c1, nb, -half);
    seg.h0 = w.heightStart + (w.heightEnd - w.heightStart) * k / n;
    seg.h1 = w.heightStart + (w.heightEnd - w.heightStart) * (k + 1) / n;
    seg.s0 = s;
    s += seg.length();
    if (k == 0) {
      const Vec2 t = tangent(aa);
      seg.c0 = add(seg.c0, t, -w.extendStart);
      seg.l0 = add(seg.l0, t, -w.extendStart);
      seg.r0 = add(seg.r0, t, -w.extendStart);
      seg.s0 -= w.extendStart;
      seg.capStart = !w.joinedStart;
    }
    if (k == n - 1) {
      const Vec2 t = tangent(ab);
      seg.c1 = add(seg.c1, t, w.extendEnd);
      seg.l1 = add(seg.l1, t, w.extendEnd);
      seg.r1 = add(seg.r1, t, w.extendEnd);
      seg.capEnd = !w.joinedEnd;
    }
    out.push_back(seg);
  }
  return out;
}

bool openingInterval(const WallSegment& seg, const WallOpening& o, double& f0, double& f1) {
  const Vec2 d = seg.direction();
  const double l = seg.length();
  if (l < 1e-9) return false;
  if (std::abs(d.x * o.widthAxis.z - d.z * o.widthAxis.x) > std::sin(deg2rad(30.0))) return false;
  const std::vector<Vec2> quad{seg.l0, seg.l1, seg.r1, seg.r0};
  const auto inter = clipConvex(o.outline, quad);
  if (inter.empty() || std::abs(signedArea(inter)) < 1e-6) return false;
  double lo = 1e300, hi = -1e300;
  for (const auto& p : inter) {
    const double f = dot(sub(p, seg.c0), d) / l;
    lo = std::min(lo, f), hi = std::max(hi, f);
  }
  f0 = std::clamp(lo, 0.0, 1.0), f1 = std::clamp(hi, 0.0, 1.0);
  return (f1 - f0) * l > 1e-3;
}

WallMeshBuilder::Bucket& WallMeshBuilder::bucket(int material) {
  for (auto& b : buckets_)
    if (b.material == material) return b;
  buckets_.push_back({material, {}});
  return buckets_.back();
}

void WallMeshBuilder::quad(int material, const float (*p)[3], const float (*uv)[2],
                           const float* outward) {
  auto sub3 = [](const float* a, const float* b) {
    return std::array<double, 3>{double(a[0]) - b[0], double(a[1]) - b[1], double(a[2]) - b[2]};
  };
  auto cross = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                 a[0] * b[1] - a[1] * b[0]};
  };
  auto n = cross(sub3(p[1], p[0]), sub3(p[2], p[0]));
  const auto n2 = cross(sub3(p[2], p[0]), sub3(p[3], p[0]));
  for (int k = 0; k < 3; ++k) n[k] += n2[k];
  const double area = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (area < 1e-10) return;
  const bool reverse = n[0] * outward[0] + n[1] * outward[1] + n[2] * outward[2] < 0;
  const double sgn = reverse ? -1.0 : 1.0;
  const auto base = static_cast<std::uint32_t>(mesh_.vertices.size());
  for (int k = 0; k < 4; ++k) {
    Vertex v;
    v.px = p[k][0], v.py = p[k][1], v.pz = p[k][2];
    v.nx = float(sgn * n[0] / area), v.ny = float(sgn * n[1] / area),
    v.nz = float(sgn * n[2] / area);
    v.u = uv[k][0], v.v = uv[k][1];
    mesh_.vertices.push_back(v);
  }
  auto& idx = bucket(material).indices;
  const std::uint32_t order[2][6] = {{0, 1, 2, 0, 2, 3}, {0, 2, 1, 0, 3, 2}};
  for (std::uint32_t k : order[reverse ? 1 : 0]) idx.push_back(base + k);
}

namespace {

/// The slabs of a wall segment between the hole edges (fractions along it) and, per slab, its
/// solid runs from the floor up; a run marked toTop reaches the segment's sloping top.
void solidSlabs(const WallSegment& seg, const std::vector<WallHole>& holes,
                std::vector<std::pair<double, double>>& slabs,
                std::vector<std::vector<Solid>>& solids) {
  auto top = [&](double f) { return seg.h0 + (seg.h1 - seg.h0) * f; };
  std::vector<double> breaks{0.0, 1.0};
  for (const auto& h : holes) {
    breaks.push_back(std::clamp(h.f0, 0.0, 1.0));
    breaks.push_back(std::clamp(h.f1, 0.0, 1.0));
  }
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               breaks.end());
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double fa = breaks[i], fb = breaks[i + 1];
    if (fb - fa < 1e-9) continue;
    const double fm = 0.5 * (fa + fb);
    const double topMin = std::min(top(fa), top(fb));
    std::vector<Interval> cut;
    for (const auto& h : holes)
      if (h.f0 <= fm && fm <= h.f1) cut.push_back({std::max(0.0, h.y0), h.y1});
    cut = merged(cut);
    std::vector<Solid> run;
    double y = 0.0;
    bool reachedTop = false;
    for (const auto& c : cut) {
      if (c.first > y + 1e-6) run.push_back({y, std::min(c.first, topMin), false});
      y = std::max(y, c.second);
      if (y >= topMin - 1e-6) {
        reachedTop = true;
        break;
      }
    }
    if (!reachedTop) run.push_back({y, topMin, true});
    slabs.push_back({fa, fb});
    solids.push_back(run);
  }
}

}  // namespace

void WallMeshBuilder::addSegment(const WallSegment& seg, const std::vector<WallHole>& holes) {
  const double l = seg.length();
  if (l < 1e-9) return;
  const Vec2 d = seg.direction();
  const Vec2 nl = leftOf(d);
  auto top = [&](double f) { return seg.h0 + (seg.h1 - seg.h0) * f; };
  // Solid runs per slab.
  std::vector<std::pair<double, double>> slabs;
  std::vector<std::vector<Solid>> solids;
  solidSlabs(seg, holes, slabs, solids);
  auto at = [&](const std::vector<Solid>& run, double f) {
    std::vector<Interval> v;
    for (const auto& s : run) v.push_back({s.y0, s.toTop ? top(f) : s.y1});
    return merged(v);
  };
  auto sideUv = [&](double f, double y, bool leftSide) {
    const double w = leftSide ? wall_.leftTexWidth : wall_.rightTexWidth;
    const double h = leftSide ? wall_.leftTexHeight : wall_.rightTexHeight;
    return std::array<float, 2>{float((seg.s0 + f * l) / w), float(y / h)};
  };
  auto P = [](const Vec2& q, double y) {
    return std::array<float, 3>{float(q.x), float(y), float(q.z)};
  };
  auto emit = [&](int mat, const std::array<std::array<float, 3>, 4>& p,
                  const std::array<std::array<float, 2>, 4>& uv, std::array<float, 3> out) {
    float pp[4][3], uu[4][2];
    for (int k = 0; k < 4; ++k) {
      for (int j = 0; j < 3; ++j) pp[k][j] = p[k][j];
      uu[k][0] = uv[k][0], uu[k][1] = uv[k][1];
    }
    quad(mat, pp, uu, out.data());
  };
  const std::array<float, 3> outL{float(nl.x), 0.f, float(nl.z)}, outR{-outL[0], 0.f, -outL[2]};
  const std::array<std::array<float, 2>, 4> noUv{};
  auto endFace = [&](double f, const std::vector<Interval>& ys, double sign) {
    const Vec2 L = lerp(seg.l0, seg.l1, f), R = lerp(seg.r0, seg.r1, f);
    for (const auto& y : ys)
      emit(wall_.edgeMaterial, {P(L, y.first), P(R, y.first), P(R, y.second), P(L, y.second)}, noUv,
           {float(sign * d.x), 0.f, float(sign * d.z)});
  };
  for (std::size_t i = 0; i < slabs.size(); ++i) {
    const auto [fa, fb] = slabs[i];
    const Vec2 La = lerp(seg.l0, seg.l1, fa), Lb = lerp(seg.l0, seg.l1, fb);
    const Vec2 Ra = lerp(seg.r0, seg.r1, fa), Rb = lerp(seg.r0, seg.r1, fb);
    for (const auto& s : solids[i]) {
      const double ya = s.toTop ? top(fa) : s.y1, yb = s.toTop ? top(fb) : s.y1;
      emit(wall_.leftMaterial, {P(La, s.y0), P(Lb, s.y0), P(Lb, yb), P(La, ya)},
           {sideUv(fa, s.y0, true), sideUv(fb, s.y0, true), sideUv(fb, yb, true),
            sideUv(fa, ya, true)},
           outL);
      emit(wall_.rightMaterial, {P(Ra, s.y0), P(Rb, s.y0), P(Rb, yb), P(Ra, ya)},
           {sideUv(fa, s.y0, false), sideUv(fb, s.y0, false), sideUv(fb, yb, false),
            sideUv(fa, ya, false)},
           outR);
      emit(s.toTop ? wall_.topMaterial : wall_.edgeMaterial,
           {P(La, ya), P(Lb, yb), P(Rb, yb), P(Ra, ya)}, noUv, {0.f, 1.f, 0.f});
      if (s.y0 > 1e-6)
        emit(wall_.edgeMaterial, {P(La, s.y0), P(Lb, s.y0), P(Rb, s.y0), P(Ra, s.y0)}, noUv,
             {0.f, -1.f, 0.f});
    }
    // End faces: where this slab is solid and its neighbour is not.
    const auto here0 = at(solids[i], fa), here1 = at(solids[i], fb);
    if (i == 0) {
      if (seg.capStart || fa > 1e-9) endFace(fa, here0, -1.0);
    } else {
      endFace(fa, difference(here0, at(solids[i - 1], fa)), -1.0);
    }
    if (i + 1 == slabs.size()) {
      if (seg.capEnd || fb < 1 - 1e-9) endFace(fb, here1, 1.0);
    } else {
      endFace(fb, difference(here1, at(solids[i + 1], fb)), 1.0);
    }
  }
}

Mesh WallMeshBuilder::finish() {
  Mesh out = std::move(mesh_);
  out.indices.clear();
  out.parts.clear();
  for (const auto& b : buckets_) {
    if (b.indices.empty()) continue;
    SubMesh sm;
    sm.material = b.material;
    sm.firstIndex = static_cast<std::uint32_t>(out.indices.size());
    sm.indexCount = static_cast<std::uint32_t>(b.indices.size());
    out.indices.insert(out.indices.end(), b.indices.begin(), b.indices.end());
    out.parts.push_back(sm);
  }
  mesh_ = Mesh{};
  buckets_.clear();
  return out;
}

std::vector<Footprint> wallFootprints(const WallSegment& seg, double thickness,
                                      const std::vector<WallHole>& holes) {
  std::vector<Footprint> out;
  const double l = seg.length();
  if (l < 1e-9) return out;
  std::vector<Interval> gaps;
  for (const auto& h : holes)
    if (h.passable) gaps.push_back({h.f0, h.f1});
  const double sideLen = std::max({l, len(sub(seg.l1, seg.l0)), len(sub(seg.r1, seg.r0))});
  const Vec2 d = seg.direction();
  for (const auto& [fa, fb] : complement(0.0, 1.0, merged(gaps))) {
    if ((fb - fa) * l < 1e-4) continue;
    Footprint f;
    const Vec2 c = lerp(seg.c0, seg.c1, 0.5 * (fa + fb));
    f.cx = c.x, f.cz = c.z;
    f.halfWidth = 0.5 * (fb - fa) * sideLen;
    f.halfDepth = 0.5 * thickness;
    f.angle = std::atan2(-d.z, d.x);
    f.yMin = 0.0;
    f.yMax = std::max(seg.h0, seg.h1);
    out.push_back(f);
  }
  return out;
}

}  // namespace toponav::assets
