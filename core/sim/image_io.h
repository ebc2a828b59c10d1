#pragma once
// Writing observations as image files, for `toponav render` / `drive` and the docs.

#include <string>

#include "core/common/observation.h"

namespace toponav::sim {

/// rgb.png (8-bit RGB).
void writeRgbPng(const Observation& obs, const std::string& path);
/// 16-bit PNG, depth in millimetres (0 = no hit), as Habitat and most RGB-D datasets store it.
void writeDepth16Png(const Observation& obs, const std::string& path);
/// Instance ids colourised with a stable per-id colour (id 0 black).
void writeIdsPng(const Observation& obs, const std::string& path);
/// The stable colour of an instance id (also used by the workbench legend).
void idColour(std::uint32_t id, std::uint8_t rgb[3]);

}  // namespace toponav::sim
