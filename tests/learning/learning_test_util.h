#pragma once
// Synthetic objects for the learning tests: map patches of a known appearance.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/common/rng.h"
#include "core/learning/decision_state.h"
#include "core/map/topological_map.h"

namespace toponav::learning::testing {

/// A solid-colour square RGB patch with uniform noise of ±noise per channel.
inline std::vector<std::uint8_t> solidRgb(int size, int r, int g, int b, RandomStream& rng,
                                          int noise = 0) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(size) * size * 3);
  const int c[3] = {r, g, b};
  for (std::size_t i = 0; i < px.size(); ++i) {
    const int n = noise ? static_cast<int>(rng.index(2 * noise + 1)) - noise : 0;
    px[i] = static_cast<std::uint8_t>(std::clamp(c[i % 3] + n, 0, 255));
  }
  return px;
}

/// Random pixels (each channel uniform): a distinct texture for every call.
inline std::vector<std::uint8_t> noiseRgb(int size, RandomStream& rng) {
  std::vector<std::uint8_t> px(static_cast<std::size_t>(size) * size * 3);
  for (auto& v : px) v = static_cast<std::uint8_t>(rng.index(256));
  return px;
}

inline map::Patch mapPatch(std::vector<std::uint8_t> rgb, int size, int step, int area) {
  map::Patch p;
  p.size = size;
  p.rgb = std::move(rgb);
  p.step = step;
  p.sourceArea = area;
  return p;
}

/// An ObjectState with `n` random-texture patches at the network side `size`.
inline ObjectState noiseObject(std::uint32_t id, int n, int size, RandomStream& rng) {
  ObjectState o;
  o.id = id;
  for (int i = 0; i < n; ++i) o.patches.push_back(makePatch(noiseRgb(size, rng), size));
  return o;
}

}  // namespace toponav::learning::testing
