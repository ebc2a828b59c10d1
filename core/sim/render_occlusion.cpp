#include "core/sim/render_occlusion.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/common/check.h"

namespace toponav::sim {

namespace {
constexpr double kInset = 1.0 / 64;  // pixels, see the header

// ceil for 0 <= x < 2^31, without a libm call.
int ceilNonNegative(double x) {
  const int i = int(x);
  return i + (double(i) < x);
}
}  // namespace

namespace {

using V3 = std::array<double, 3>;
using Point = std::array<float, 3>;
/// (sorted endpoints, triangle * 3 + edge)
using EdgeKey = std::pair<std::pair<Point, Point>, std::size_t>;

/// Every edge of the triangle soup `xyz` (9 floats per triangle) whose bit is not set in
/// `skip` (bit e of skip[t] for edge e of triangle t; null: none skipped), sorted by endpoints.
std::vector<EdgeKey> sortedEdges(const std::vector<float>& xyz,
                                 const std::vector<std::uint8_t>* skip) {
  const std::size_t n = xyz.size() / 9;
  std::vector<EdgeKey> edges;
  edges.reserve(n * 3);
  for (std::size_t t = 0; t < n; ++t)
    for (int e = 0; e < 3; ++e) {
      if (skip && (((*skip)[t] >> e) & 1u)) continue;
      const float* p = &xyz[t * 9 + std::size_t(e) * 3];
      const float* q = &xyz[t * 9 + std::size_t((e + 1) % 3) * 3];
      Point a{p[0], p[1], p[2]}, b{q[0], q[1], q[2]};
      if (b < a) std::swap(a, b);
      edges.push_back({{a, b}, t * 3 + std::size_t(e)});
    }
  std::sort(edges.begin(), edges.end());
  return edges;
}

V3 sub(const V3& p, const V3& q) { return V3{p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }
V3 cross(const V3& p, const V3& q) {
  return V3{p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
}
double dot(const V3& p, const V3& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; }

/// The quad A, D, B, C (from triangles A, B, C and A, B, D) is planar and strictly convex.
bool planarConvexQuad(const V3 (&quad)[4]) {
  const V3 &A = quad[0], &D = quad[1], &B = quad[2], &C = quad[3];
  const V3 normal = cross(sub(B, A), sub(C, A));
  const double len = std::sqrt(dot(normal, normal));
  bool ok = len > 1e-12 && std::abs(dot(normal, sub(D, A))) <= 1e-5 * len;
  for (int c = 0; ok && c < 4; ++c) {
    const V3 d0 = sub(quad[(c + 1) % 4], quad[c]), d1 = sub(quad[(c + 2) % 4], quad[(c + 1) % 4]);
    const double turn = dot(cross(d0, d1), normal);
    ok = turn > 1e-6 * std::sqrt(dot(d0, d0) * dot(d1, d1)) * len;
  }
  return ok;
}

}  // namespace

std::vector<std::uint8_t> outlineEdges(const std::vector<float>& xyz) {
  const std::vector<EdgeKey> edges = sortedEdges(xyz, nullptr);
  std::vector<std::uint8_t> mask(xyz.size() / 9, 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i == 1) mask[edges[i].second / 3] |= std::uint8_t(1u << (edges[i].second % 3));
    i = j;
  }
  return mask;
}

std::vector<OccluderPolygon> occluderPolygons(const std::vector<float>& xyz) {
  const std::size_t n = xyz.size() / 9;
  const std::vector<std::uint8_t> outline = outlineEdges(xyz);
  const auto at = [&](std::size_t t, int i) {
    const float* q = &xyz[t * 9 + std::size_t(i % 3) * 3];
    return V3{q[0], q[1], q[2]};
  };
  // Inner edges shared by exactly two triangles.
  const std::vector<EdgeKey> edges = sortedEdges(xyz, &outline);
  std::vector<char> merged(n, 0);
  std::vector<OccluderPolygon> out;
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    const std::size_t t1 = edges[i].second / 3, t2 = j - i == 2 ? edges[i + 1].second / 3 : t1;
    if (j - i == 2 && t1 != t2 && !merged[t1] && !merged[t2]) {
      const int e1 = int(edges[i].second % 3), e2 = int(edges[i + 1].second % 3);
      // Quad A, D, B, C from t1 = (A, B, C) and t2 = (A, B, D) or (B, A, D).
      const V3 A = at(t1, e1), B = at(t1, e1 + 1), C = at(t1, e1 + 2), D = at(t2, e2 + 2);
      const V3 quad[4] = {A, D, B, C};
      if (planarConvexQuad(quad)) {
        // t2's edge leaving the shared edge's end in its own order, and the one after it.
        const bool sameOrder = at(t2, e2 + 1) == B;  // t2 = (A, B, D)
        const bool f21 = (outline[t2] >> ((e2 + 1) % 3)) & 1u;
        const bool f22 = (outline[t2] >> ((e2 + 2) % 3)) & 1u;
        const bool fAD = sameOrder ? f22 : f21, fDB = sameOrder ? f21 : f22;
        const bool fBC = (outline[t1] >> ((e1 + 1) % 3)) & 1u;
        const bool fCA = (outline[t1] >> ((e1 + 2) % 3)) & 1u;
        OccluderPolygon q;
        q.count = 4;
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 3; ++r) q.p[std::size_t(c)][std::size_t(r)] = float(quad[c][r]);
        q.outline = std::uint8_t(fAD | fDB << 1 | fBC << 2 | fCA << 3);
        out.push_back(q);
        merged[t1] = merged[t2] = 1;
      }
    }
    i = j;
  }
  for (std::size_t t = 0; t < n; ++t) {
    if (merged[t]) continue;
    OccluderPolygon q;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 3; ++r)
        q.p[std::size_t(c)][std::size_t(r)] = xyz[t * 9 + std::size_t(c) * 3 + std::size_t(r)];
    q.outline = outline[t];
    out.push_back(q);
  }
  return out;
}

void OcclusionBuffer::begin(const RenderCamera& cam, const Intrinsics& k, double nearClip,
                            int cellPixels) {
  TOPONAV_ASSERT(cellPixels >= 1 && (cellPixels & (cellPixels - 1)) == 0);
  for (int i = 0; i < 3; ++i) {
    pos_[i] = cam.position[i];
    right_[i] = cam.right[i];
    forward_[i] = cam.forward[i];
  }
  fx_ = k.fx, fy_ = k.fy, cx_ = k.cx, cy_ = k.cy, near_ = nearClip;
  int shift = 0;
  while ((1 << shift) < cellPixels) ++shift;
  if (k.width != width_ || k.height != height_ || shift != shift_) {
    width_ = k.width;
    height_ = k.height;
    shift_ = shift;
    levelWidth_.clear();
    levelHeight_.clear();
    pyramid_.clear();
    const int cell = 1 << shift_;
    for (int w = (width_ + cell - 1) >> shift_, h = (height_ + cell - 1) >> shift_;;
         w = (w + 1) / 2, h = (h + 1) / 2) {
      levelWidth_.push_back(w);
      levelHeight_.push_back(h);
      pyramid_.emplace_back(std::size_t(w) * h);
      if (w == 1 && h == 1) break;
    }
  }
  std::fill(pyramid_[0].begin(), pyramid_[0].end(), 0.0f);
  any_ = false;
}

OcclusionBuffer::CameraPoint OcclusionBuffer::toCamera(const float* p) const {
  const double d[3] = {p[0] - pos_[0], p[1] - pos_[1], p[2] - pos_[2]};
  return {d[0] * right_[0] + d[1] * right_[1] + d[2] * right_[2], -d[1],
          d[0] * forward_[0] + d[1] * forward_[1] + d[2] * forward_[2]};
}

void OcclusionBuffer::addOccluders(const std::vector<OccluderPolygon>& polygons) {
  for (const OccluderPolygon& poly : polygons) {
    CameraPoint in[4];
    // Outside the image if all vertices lie beyond one side plane through the eye (the planes
    // of the pixel-centre box [-0.5, w - 0.5] x [-0.5, h - 0.5]; valid behind the eye too).
    unsigned outside = 15;
    for (int i = 0; i < poly.count; ++i) {
      const CameraPoint c = toCamera(poly.p[std::size_t(i)].data());
      in[i] = c;
      outside &= unsigned(fx_ * c.x + (cx_ + 0.5) * c.z < 0) |
                 unsigned((width_ - 0.5 - cx_) * c.z - fx_ * c.x < 0) << 1 |
                 unsigned(fy_ * c.y + (cy_ + 0.5) * c.z < 0) << 2 |
                 unsigned((height_ - 0.5 - cy_) * c.z - fy_ * c.y < 0) << 3;
    }
    if (outside) continue;
    // Clip against the near plane as GL does; each kept vertex carries the outline flag of the
    // edge leaving it, and the cut along the plane counts as outline.
    CameraPoint out[8];
    bool flag[8];
    int n = 0;
    for (int e = 0; e < poly.count; ++e) {
      const CameraPoint& a = in[e];
      const CameraPoint& b = in[(e + 1) % poly.count];
      const bool ina = a.z >= near_, inb = b.z >= near_;
      const bool edgeFlag = (poly.outline >> e) & 1u;
      if (ina) out[n] = a, flag[n++] = edgeFlag;
      if (ina != inb) {
        const double s = (near_ - a.z) / (b.z - a.z);
        out[n] = {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), near_};
        flag[n++] = ina ? true : edgeFlag;
      }
    }
    if (n >= 3) rasterise(out, n, flag);
  }
}

namespace {

/// Edge i of the polygon (vertex i to i+1) as a x + b y + c >= 0 inside (`sign`: +1 for a
/// positive signed area); an outline edge needs a pixel centre kInset inside.
void edgeEquations(const double* u, const double* v, int n, double sign, const bool* outline,
                   double* a, double* b, double* c) {
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    a[i] = -sign * (v[j] - v[i]);
    b[i] = sign * (u[j] - u[i]);
    c[i] = -(a[i] * u[i] + b[i] * v[i]);
    if (outline[i]) c[i] -= kInset * std::sqrt(a[i] * a[i] + b[i] * b[i]);
  }
}

/// 1/z = za x + zb y + zc over the polygon's plane, solved on its fan triangle of largest area;
/// false if that triangle is degenerate.
bool inverseDepthPlane(const double* u, const double* v, const double* iz, int n, double& za,
                       double& zb, double& zc) {
  int k = 1;
  double best = 0;
  for (int i = 1; i + 1 < n; ++i) {
    const double t =
        std::abs((u[i] - u[0]) * (v[i + 1] - v[0]) - (u[i + 1] - u[0]) * (v[i] - v[0]));
    if (t > best) best = t, k = i;
  }
  const double du1 = u[k] - u[0], dv1 = v[k] - v[0], dq1 = iz[k] - iz[0];
  const double du2 = u[k + 1] - u[0], dv2 = v[k + 1] - v[0], dq2 = iz[k + 1] - iz[0];
  const double det = du1 * dv2 - du2 * dv1;
  if (std::abs(det) < 1e-12) return false;
  za = (dq1 * dv2 - dq2 * dv1) / det;
  zb = (du1 * dq2 - du2 * dq1) / det;
  zc = iz[0] - za * u[0] - zb * v[0];
  return true;
}

}  // namespace

void OcclusionBuffer::rasterise(const CameraPoint* poly, int n, const bool* outline) {
  double u[8], v[8], iz[8];
  for (int i = 0; i < n; ++i) {
    iz[i] = 1.0 / poly[i].z;
    u[i] = fx_ * poly[i].x * iz[i] + cx_;
    v[i] = fy_ * poly[i].y * iz[i] + cy_;
  }
  double area = 0;  // twice the signed area
  for (int i = 0, j = 1; i < n; ++i, j = (j + 1) % n) area += u[i] * v[j] - u[j] * v[i];
  if (std::abs(area) < 1e-12) return;
  // A cell holds cell x cell pixels; it is covered when the polygon covers all their centres.
  const int cell = 1 << shift_, last = cell - 1;
  const double perCell = 1.0 / cell;  // exact: a power of two
  const int cw = levelWidth_[0], ch = levelHeight_[0];
  double vmin = v[0], vmax = v[0], umin = u[0], umax = u[0];
  for (int i = 1; i < n; ++i) {
    vmin = std::min(vmin, v[i]), vmax = std::max(vmax, v[i]);
    umin = std::min(umin, u[i]), umax = std::max(umax, u[i]);
  }
  if (umax - last < 0 || umin > cw * cell - 1) return;  // no cell fits beside the image
  vmin = std::max(0.0, vmin);
  vmax = std::min(double(ch * cell - 1), vmax);
  if (vmax - last < vmin) return;
  const int y0 = ceilNonNegative(vmin * perCell), y1 = int((vmax - last) * perCell);
  if (y0 > y1) return;
  double a[8], b[8], c[8];
  edgeEquations(u, v, n, area > 0 ? 1.0 : -1.0, outline, a, b, c);
  // Over a cell 1/z is least at the corner its gradient points away from.
  double za, zb, zc;
  if (!inverseDepthPlane(u, v, iz, n, za, zb, zc)) return;
  const int ox = za < 0 ? last : 0, oy = zb < 0 ? last : 0;
  // Per cell row y, the centres of its top and bottom pixel rows (ya = y cell, yb = ya + last)
  // must lie inside every edge: a x + b ya + c >= 0 and the same at yb, i.e. a x >= -(b y cell
  // + c + min(0, b last)), inclusive, so polygons that share an edge leave no gap at one pixel
  // per cell. For a > 0 that bounds x from below, for a < 0 from above, linearly in y: bound =
  // base + step y. Edges with a = 0 bound y instead.
  double lowBase[8], lowStep[8], highBase[8], highStep[8];
  int lows = 0, highs = 0, yFirst = y0, yLast = y1;
  for (int i = 0; i < n; ++i) {
    const double rest = c[i] + std::min(0.0, b[i] * last), perRow = b[i] * cell;
    if (a[i] != 0) {
      // One reciprocal per edge: an ulp from the quotient, far inside the inset.
      const double slope = -1.0 / a[i];
      double* base = a[i] > 0 ? lowBase : highBase;
      double* step = a[i] > 0 ? lowStep : highStep;
      int& count = a[i] > 0 ? lows : highs;
      base[count] = rest * slope;
      step[count++] = perRow * slope;
    } else if (perRow != 0) {  // perRow y + rest >= 0
      const double t = -rest / perRow;
      if (perRow > 0 ? t > yLast : t < yFirst) return;
      if (perRow > 0 && t > yFirst) yFirst = int(std::ceil(t));
      if (perRow < 0 && t < yLast) yLast = int(std::floor(t));
    } else if (rest < 0) {
      return;
    }
  }
  std::vector<float>& level0 = pyramid_[0];
  const double right = cw * cell - 1;
  for (int y = yFirst; y <= yLast; ++y) {
    double lo = 0, hi = right;
    for (int i = 0; i < lows; ++i) lo = std::max(lo, lowBase[i] + lowStep[i] * y);
    for (int i = 0; i < highs; ++i) hi = std::min(hi, highBase[i] + highStep[i] * y);
    if (hi - last < lo) continue;
    const int xs = ceilNonNegative(lo * perCell), xe = int((hi - last) * perCell);
    if (xs > xe) continue;
    any_ = true;
    float* row = &level0[std::size_t(y) * cw];
    const double ya = double(y) * cell;
    const float q0 = float(za * (xs * cell + ox) + zb * (ya + oy) + zc), dq = float(za * cell);
    for (int x = xs; x <= xe; ++x) row[x] = std::max(row[x], q0 + dq * float(x - xs));
  }
}

void OcclusionBuffer::finish() {
  if (!any_) return;
  for (std::size_t l = 1; l < pyramid_.size(); ++l) {
    const int w = levelWidth_[l], h = levelHeight_[l];
    const int pw = levelWidth_[l - 1], ph = levelHeight_[l - 1];
    const int pairs = pw / 2;  // cells with two source columns; an odd last column stands alone
    const std::vector<float>& src = pyramid_[l - 1];
    std::vector<float>& dst = pyramid_[l];
    for (int y = 0; y < h; ++y) {
      const float* r0 = &src[std::size_t(2 * y) * pw];
      const float* r1 = &src[std::size_t(std::min(2 * y + 1, ph - 1)) * pw];
      float* out = &dst[std::size_t(y) * w];
      for (int x = 0; x < pairs; ++x)
        out[x] = std::min(std::min(r0[2 * x], r0[2 * x + 1]), std::min(r1[2 * x], r1[2 * x + 1]));
      if (pairs < w) out[pairs] = std::min(r0[pw - 1], r1[pw - 1]);
    }
  }
}

bool OcclusionBuffer::occluded(const assets::Aabb& box) const {
  if (!any_ || !box.valid()) return false;
  double umin = 1e30, umax = -1e30, vmin = 1e30, vmax = -1e30, zmin = 1e30;
  for (int i = 0; i < 8; ++i) {
    const float p[3] = {(i & 1) ? box.hi[0] : box.lo[0], (i & 2) ? box.hi[1] : box.lo[1],
                        (i & 4) ? box.hi[2] : box.lo[2]};
    const CameraPoint c = toCamera(p);
    if (c.z < near_) return false;  // reaches the camera: cannot be hidden
    const double u = fx_ * c.x / c.z + cx_, v = fy_ * c.y / c.z + cy_;
    umin = std::min(umin, u), umax = std::max(umax, u);
    vmin = std::min(vmin, v), vmax = std::max(vmax, v);
    zmin = std::min(zmin, c.z);
  }
  // Pixels whose centre the box's image could touch.
  const int x0 = std::max(0, int(std::floor(umin)));
  const int x1 = std::min(width_ - 1, int(std::ceil(umax)));
  const int y0 = std::max(0, int(std::floor(vmin)));
  const int y1 = std::min(height_ - 1, int(std::ceil(vmax)));
  if (x0 > x1 || y0 > y1) return false;  // off-screen: left to frustum culling
  // The finest level where the rectangle spans at most 4 x 4 cells.
  std::size_t l = 0;
  while (l + 1 < pyramid_.size() && (((x1 >> (l + shift_)) - (x0 >> (l + shift_))) > 3 ||
                                     ((y1 >> (l + shift_)) - (y0 >> (l + shift_))) > 3))
    ++l;
  // Occluders must be nearer than the box's nearest point, with a margin for GL's depth rounding.
  const float limit = float(1.0 / (zmin * (1.0 - 1e-3) - 1e-3));
  const int w = levelWidth_[l];
  const int shift = int(l) + shift_;
  for (int y = y0 >> shift; y <= (y1 >> shift); ++y)
    for (int x = x0 >> shift; x <= (x1 >> shift); ++x)
      if (!(pyramid_[l][std::size_t(y) * w + x] > limit)) return false;
  return true;
}

}  // namespace toponav::sim
