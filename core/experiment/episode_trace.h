#pragma once
// One episode re-run with everything the single-episode figure needs (paper Fig. 3): the
// onboard RGB frame, the floor plan, the true and estimated paths in world coordinates and the
// pose errors per step. Plain data, no Qt: widgets/report_figures draws it.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/pose2.h"
#include "core/control/policy.h"
#include "core/experiment/episode_runner.h"

namespace toponav::experiment {

struct EpisodeTrace {
  std::string title;  ///< e.g. "full__1__s1, seed 1003"
  int rgbWidth = 0, rgbHeight = 0;
  std::vector<std::uint8_t> rgb;  ///< the onboard frame at the end, 3 bytes per pixel
  int planWidth = 0, planHeight = 0;
  std::vector<std::uint8_t> plan;  ///< occupancy grey, row 0 = lowest z (NavGrid::occupancyImage)
  double planOriginX = 0, planOriginZ = 0;  ///< metres, corner of cell (0, 0)
  double planCellSize = 0.05;               ///< metres
  std::vector<Pose2> trueWorld, estWorld;   ///< per step, world frame (estimate: start ∘ est)
  std::vector<double> posError;             ///< metres per step, start-aligned frame
  std::vector<double> yawErrorDeg;          ///< degrees per step, wrapped
  std::vector<Vec2> targets;                ///< true target positions (x, z), task order
  EpisodeRecord record;
};

/// Runs episode `seed` with `policy` on `runner` (whose simulator is `sim`) and records it.
EpisodeTrace traceEpisode(sim::Simulator& sim, EpisodeRunner& runner, std::uint64_t seed,
                          control::Policy& policy);

}  // namespace toponav::experiment
