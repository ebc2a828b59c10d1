#include "core/learning/decision_state.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "core/common/check.h"

namespace toponav::learning {

std::vector<std::uint8_t> resamplePatch(const std::vector<std::uint8_t>& rgb, int from, int to) {
  TOPONAV_ASSERT(from > 0 && to > 0);
  TOPONAV_ASSERT(rgb.size() == static_cast<std::size_t>(from) * from * 3);
  if (from == to) return rgb;
  std::vector<std::uint8_t> out(static_cast<std::size_t>(to) * to * 3);
  // Output pixel i covers input [i·from/to, (i+1)·from/to): every input pixel that overlaps it
  // counts with its overlap, so 64 → 32 is the exact 2×2 mean and upsampling is nearest.
  const double scale = static_cast<double>(from) / to;
  for (int oy = 0; oy < to; ++oy) {
    const double y0 = oy * scale, y1 = (oy + 1) * scale;
    for (int ox = 0; ox < to; ++ox) {
      const double x0 = ox * scale, x1 = (ox + 1) * scale;
      double acc[3] = {0, 0, 0}, wsum = 0;
      const int iyEnd = std::min(from, static_cast<int>(std::ceil(y1)));
      for (int iy = static_cast<int>(y0); iy < iyEnd; ++iy) {
        const double wy = std::min<double>(iy + 1, y1) - std::max<double>(iy, y0);
        if (wy <= 0) continue;
        const int ixEnd = std::min(from, static_cast<int>(std::ceil(x1)));
        for (int ix = static_cast<int>(x0); ix < ixEnd; ++ix) {
          const double wx = std::min<double>(ix + 1, x1) - std::max<double>(ix, x0);
          if (wx <= 0) continue;
          const std::size_t p = (static_cast<std::size_t>(iy) * from + ix) * 3;
          for (int c = 0; c < 3; ++c) acc[c] += wx * wy * rgb[p + c];
          wsum += wx * wy;
        }
      }
      const std::size_t q = (static_cast<std::size_t>(oy) * to + ox) * 3;
      for (int c = 0; c < 3; ++c)
        out[q + c] = static_cast<std::uint8_t>(std::clamp(acc[c] / wsum + 0.5, 0.0, 255.0));
    }
  }
  return out;
}

PatchPtr makePatch(std::vector<std::uint8_t> rgb, int size) {
  static std::atomic<std::uint64_t> next{1};
  auto p = std::make_shared<PatchPixels>();
  p->key = next.fetch_add(1);
  p->size = size;
  p->rgb = std::move(rgb);
  TOPONAV_ASSERT(p->rgb.size() == static_cast<std::size_t>(size) * size * 3);
  return p;
}

ObjectState StateRecorder::captureObject(const map::ObjectNode& o) {
  ObjectState s;
  s.id = o.id;
  for (const map::Patch& p : o.patches) {
    if (p.size <= 0 || p.rgb.size() != static_cast<std::size_t>(p.size) * p.size * 3) continue;
    auto key = std::make_tuple(o.id, p.step, p.sourceArea);
    auto it = cache_.find(key);
    if (it == cache_.end())
      it = cache_.emplace(key, makePatch(resamplePatch(p.rgb, p.size, patchSize_), patchSize_))
               .first;
    s.patches.push_back(it->second);
  }
  return s;
}

StatePtr StateRecorder::capture(const control::DecisionInput& input) {
  auto s = std::make_shared<DecisionState>();
  s->objects.reserve(input.objects.size());
  for (const auto* o : input.objects) s->objects.push_back(captureObject(*o));
  s->progress = input.progress;
  s->step = input.step;
  return s;
}

StatePtr StateRecorder::capture(const map::TopologicalMap& map, const std::vector<float>& progress,
                                int step) {
  auto s = std::make_shared<DecisionState>();
  for (const auto& o : map.objects()) s->objects.push_back(captureObject(o));
  s->progress = progress;
  s->step = step;
  return s;
}

}  // namespace toponav::learning
