#include "core/experiment/episode_trace.h"

#include <cmath>

namespace toponav::experiment {

EpisodeTrace traceEpisode(sim::Simulator& sim, EpisodeRunner& runner, std::uint64_t seed,
                          control::Policy& policy) {
  EpisodeTrace t;
  t.plan = sim.navGrid().occupancyImage(t.planWidth, t.planHeight);
  t.planOriginX = sim.navGrid().origin().x;
  t.planOriginZ = sim.navGrid().origin().z;
  t.planCellSize = sim.navGrid().config().cellSize;
  runner.begin(seed, policy);
  const Pose2 start = runner.spec().start();
  for (const auto& target : runner.spec().targets) t.targets.push_back({target.x, target.z});
  auto sample = [&] {
    const Pose2 truth = runner.trueInStartFrame(), est = runner.localizer().pose();
    t.trueWorld.push_back(sim.truePose());
    t.estWorld.push_back(start * est);
    const PoseError e = poseError(est, truth);
    t.posError.push_back(e.position);
    t.yawErrorDeg.push_back(e.yawDeg);
  };
  sample();
  while (runner.step()) sample();
  const Observation& o = sim.observation();
  t.rgbWidth = o.width();
  t.rgbHeight = o.height();
  t.rgb = o.rgb;
  t.record = runner.record();
  return t;
}

}  // namespace toponav::experiment
