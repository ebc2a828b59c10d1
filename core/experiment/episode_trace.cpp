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
    t.posError.push_back(std::hypot(est.x() - truth.x(), est.z() - truth.z()));
    t.yawErrorDeg.push_back(rad2deg(wrapAngle(est.yaw() - truth.yaw())));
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
