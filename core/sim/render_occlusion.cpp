#include "core/sim/render_occlusion.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace toponav::sim {

namespace {
constexpr double kInset = 1.0 / 64;  // pixels, see the header
}

std::vector<std::uint8_t> outlineEdges(const std::vector<float>& xyz) {
  using Point = std::array<float, 3>;
  using Edge = std::pair<Point, Point>;
  const std::size_t n = xyz.size() / 9;
  std::vector<std::pair<Edge, std::size_t>> edges;  // (sorted endpoints, triangle * 3 + edge)
  edges.reserve(n * 3);
  for (std::size_t t = 0; t < n; ++t)
    for (int e = 0; e < 3; ++e) {
      const float* a = &xyz[t * 9 + std::size_t(e) * 3];
      const float* b = &xyz[t * 9 + std::size_t((e + 1) % 3) * 3];
      Point p{a[0], a[1], a[2]}, q{b[0], b[1], b[2]};
      if (q < p) std::swap(p, q);
      edges.push_back({{p, q}, t * 3 + std::size_t(e)});
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::uint8_t> mask(n, 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].first == edges[i].first) ++j;
    if (j - i == 1) mask[edges[i].second / 3] |= std::uint8_t(1u << (edges[i].second % 3));
    i = j;
  }
  return mask;
}

void OcclusionBuffer::begin(const RenderCamera& cam, const Intrinsics& k, double nearClip) {
  for (int i = 0; i < 3; ++i) {
    pos_[i] = cam.position[i];
    right_[i] = cam.right[i];
    forward_[i] = cam.forward[i];
  }
  fx_ = k.fx, fy_ = k.fy, cx_ = k.cx, cy_ = k.cy, near_ = nearClip;
  if (k.width != width_ || k.height != height_) {
    width_ = k.width;
    height_ = k.height;
    levelWidth_.clear();
    levelHeight_.clear();
    pyramid_.clear();
    for (int w = width_, h = height_;; w = (w + 1) / 2, h = (h + 1) / 2) {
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

void OcclusionBuffer::addOccluders(const float* xyz, const std::uint8_t* outline,
                                   std::size_t triangles) {
  for (std::size_t t = 0; t < triangles; ++t) {
    CameraPoint in[3];
    for (int i = 0; i < 3; ++i) in[i] = toCamera(xyz + t * 9 + i * 3);
    // Clip against the near plane as GL does; each kept vertex carries the outline flag of the
    // edge leaving it, and the cut along the plane counts as outline.
    CameraPoint poly[4];
    bool flag[4];
    int n = 0;
    for (int e = 0; e < 3; ++e) {
      const CameraPoint& a = in[e];
      const CameraPoint& b = in[(e + 1) % 3];
      const bool ina = a.z >= near_, inb = b.z >= near_;
      const bool edgeFlag = (outline[t] >> e) & 1u;
      if (ina) poly[n] = a, flag[n++] = edgeFlag;
      if (ina != inb) {
        const double s = (near_ - a.z) / (b.z - a.z);
        poly[n] = {a.x + s * (b.x - a.x), a.y + s * (b.y - a.y), near_};
        flag[n++] = ina ? true : edgeFlag;
      }
    }
    if (n < 3) continue;
    if (n == 3) {
      rasterise(poly, flag);
    } else {  // a quad: two triangles sharing the inner diagonal 0-2
      const CameraPoint t0[3] = {poly[0], poly[1], poly[2]}, t1[3] = {poly[0], poly[2], poly[3]};
      const bool f0[3] = {flag[0], flag[1], false}, f1[3] = {false, flag[2], flag[3]};
      rasterise(t0, f0);
      rasterise(t1, f1);
    }
  }
}

void OcclusionBuffer::rasterise(const CameraPoint tri[3], const bool outline[3]) {
  double u[3], v[3], iz[3];
  for (int i = 0; i < 3; ++i) {
    iz[i] = 1.0 / tri[i].z;
    u[i] = fx_ * tri[i].x * iz[i] + cx_;
    v[i] = fy_ * tri[i].y * iz[i] + cy_;
  }
  const double area = (u[1] - u[0]) * (v[2] - v[0]) - (u[2] - u[0]) * (v[1] - v[0]);
  if (std::abs(area) < 1e-12) return;
  const int u0 = std::max(0, int(std::ceil(std::min({u[0], u[1], u[2]}))));
  const int u1 = std::min(width_ - 1, int(std::floor(std::max({u[0], u[1], u[2]}))));
  const int v0 = std::max(0, int(std::ceil(std::min({v[0], v[1], v[2]}))));
  const int v1 = std::min(height_ - 1, int(std::floor(std::max({v[0], v[1], v[2]}))));
  if (u0 > u1 || v0 > v1) return;
  // Barycentric weight of vertex i at a pixel centre: a x + b y + c, from the edge opposite to
  // it (vertex i+1 to i+2, edge index i+1). An outline edge needs the centre kInset inside.
  const double inv = 1.0 / area;
  double a[3], b[3], c[3];
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    a[i] = (v[j] - v[k]) * inv;
    b[i] = (u[k] - u[j]) * inv;
    c[i] = (u[j] * v[k] - u[k] * v[j]) * inv;
    if (outline[j]) c[i] -= kInset * std::hypot(a[i], b[i]);
  }
  // 1/z at a pixel centre is an affine function of (x, y).
  const double za = a[0] * iz[0] + a[1] * iz[1] + a[2] * iz[2];
  const double zb = b[0] * iz[0] + b[1] * iz[1] + b[2] * iz[2];
  const double zc = c[0] * iz[0] + c[1] * iz[1] + c[2] * iz[2];
  std::vector<float>& level0 = pyramid_[0];
  for (int y = v0; y <= v1; ++y) {
    // The span of pixel centres where all three weights are >= 0 (inclusive, so triangles that
    // share an edge leave no gap), solved per row instead of tested per pixel.
    double lo = u0, hi = u1;
    for (int i = 0; i < 3; ++i) {
      const double rest = b[i] * y + c[i];
      if (a[i] > 0)
        lo = std::max(lo, -rest / a[i]);
      else if (a[i] < 0)
        hi = std::min(hi, -rest / a[i]);
      else if (rest < 0)
        hi = lo - 1;
    }
    const int xs = int(std::ceil(lo)), xe = int(std::floor(hi));
    if (xs > xe) continue;
    any_ = true;
    float* row = &level0[std::size_t(y) * width_];
    const float q0 = float(za * xs + zb * y + zc), dq = float(za);
    for (int x = xs; x <= xe; ++x) row[x] = std::max(row[x], q0 + dq * float(x - xs));
  }
}

void OcclusionBuffer::finish() {
  if (!any_) return;
  for (std::size_t l = 1; l < pyramid_.size(); ++l) {
    const int w = levelWidth_[l], h = levelHeight_[l];
    const int pw = levelWidth_[l - 1], ph = levelHeight_[l - 1];
    const std::vector<float>& src = pyramid_[l - 1];
    std::vector<float>& dst = pyramid_[l];
    for (int y = 0; y < h; ++y) {
      const float* r0 = &src[std::size_t(2 * y) * pw];
      const float* r1 = &src[std::size_t(std::min(2 * y + 1, ph - 1)) * pw];
      for (int x = 0; x < w; ++x) {
        const int x0 = 2 * x, x1 = std::min(x0 + 1, pw - 1);
        dst[std::size_t(y) * w + x] = std::min(std::min(r0[x0], r0[x1]), std::min(r1[x0], r1[x1]));
      }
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
  while (l + 1 < pyramid_.size() && (((x1 >> l) - (x0 >> l)) > 3 || ((y1 >> l) - (y0 >> l)) > 3))
    ++l;
  // Occluders must be nearer than the box's nearest point, with a margin for GL's depth rounding.
  const float limit = float(1.0 / (zmin * (1.0 - 1e-3) - 1e-3));
  const int w = levelWidth_[l];
  for (int y = y0 >> l; y <= (y1 >> l); ++y)
    for (int x = x0 >> l; x <= (x1 >> l); ++x)
      if (!(pyramid_[l][std::size_t(y) * w + x] > limit)) return false;
  return true;
}

}  // namespace toponav::sim
