#include "core/perception/perception.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <unordered_map>

namespace toponav::perception {

void backProject(const Intrinsics& k, double u, double v, double d, double out[3]) {
  out[0] = (u - k.cx) * d / k.fx;
  out[1] = (v - k.cy) * d / k.fy;
  out[2] = d;
}

namespace {

double median(std::vector<double>& v) {
  const std::size_t n = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + n, v.end());
  double m = v[n];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + n));
  return m;
}

struct Accum {
  int pixels = 0;
  BoundingBox box{1 << 30, 1 << 30, -1, -1};
  std::vector<double> xs, ys, zs;
};

}  // namespace

std::vector<ObjectObservation> perceive(const Observation& obs, const PerceptionConfig& cfg) {
  const int w = obs.width(), h = obs.height();
  std::unordered_map<std::uint32_t, Accum> acc;
  // Neighbouring pixels mostly share an id: look the map up only when the id changes.
  std::uint32_t lastId = 0;
  Accum* last = nullptr;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::uint32_t id = obs.ids[std::size_t(v) * w + u];
      if (id == 0) continue;
      if (id != lastId || !last) {
        last = &acc[id];
        lastId = id;
      }
      Accum& a = *last;
      ++a.pixels;
      a.box.x0 = std::min(a.box.x0, u);
      a.box.y0 = std::min(a.box.y0, v);
      a.box.x1 = std::max(a.box.x1, u + 1);
      a.box.y1 = std::max(a.box.y1, v + 1);
    }
  std::vector<std::uint32_t> ids;
  for (const auto& [id, a] : acc)
    if (a.pixels >= cfg.minPixels &&
        !std::binary_search(obs.structureIds.begin(), obs.structureIds.end(), id))
      ids.push_back(id);
  std::sort(ids.begin(), ids.end());

  // Second pass only over the kept objects' boxes, for the 3D points.
  std::vector<ObjectObservation> out;
  out.reserve(ids.size());
  const cv::Mat rgb(h, w, CV_8UC3, const_cast<std::uint8_t*>(obs.rgb.data()));
  for (std::uint32_t id : ids) {
    Accum& a = acc[id];
    ObjectObservation o;
    o.id = id;
    o.pixels = a.pixels;
    o.box = a.box;
    o.touchesBorder = a.box.x0 == 0 || a.box.y0 == 0 || a.box.x1 == w || a.box.y1 == h;
    for (int v = a.box.y0; v < a.box.y1; ++v)
      for (int u = a.box.x0; u < a.box.x1; ++u) {
        const std::size_t i = std::size_t(v) * w + u;
        const float d = obs.depth[i];
        if (obs.ids[i] != id || !(d > 0.0f) || d > cfg.maxDepth) continue;
        double p[3];
        backProject(obs.intrinsics, u, v, d, p);
        a.xs.push_back(p[0]);
        a.ys.push_back(p[1]);
        a.zs.push_back(p[2]);
      }
    if (!a.xs.empty()) {
      o.point[0] = median(a.xs);
      o.point[1] = median(a.ys);
      o.point[2] = median(a.zs);
      o.hasPoint = true;
    }
    const cv::Mat crop = rgb(cv::Rect(a.box.x0, a.box.y0, a.box.width(), a.box.height()));
    cv::Mat patch;
    cv::resize(crop, patch, cv::Size(cfg.patchSize, cfg.patchSize), 0, 0,
               crop.cols > cfg.patchSize ? cv::INTER_AREA : cv::INTER_LINEAR);
    o.patch.assign(patch.data, patch.data + patch.total() * 3);
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace toponav::perception
