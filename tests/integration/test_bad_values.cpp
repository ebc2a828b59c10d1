// Values of the right type and the wrong size (issue: hardening): each is a LoadError naming the
// field, where they used to abort, segfault or hang.
#include <gtest/gtest.h>

#include <string>

#include "core/assets/furniture_catalog.h"
#include "core/common/check.h"
#include "core/learning/dqn_learner.h"
#include "core/localization/landmark_bank.h"
#include "core/sim/episode.h"
#include "core/sim/simulator.h"

using namespace toponav;

namespace {

template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const LoadError& e) {
    return e.what();
  }
  return "(no error)";
}

sim::SimConfig small() {
  sim::SimConfig c;
  c.render.width = c.render.height = 32;
  return c;
}

}  // namespace

TEST(BadValues, AgentAndActuationFieldsAreNamed) {
  auto make = [](sim::SimConfig c) { sim::Simulator s(assets::Scene{}, c); };
  sim::SimConfig c = small();
  c.agent.radius = 0;
  EXPECT_NE(errorOf([&] { make(c); }).find("sim.agent.radius"), std::string::npos);
  c = small();
  c.agent.radius = -0.1;
  EXPECT_NE(errorOf([&] { make(c); }).find("sim.agent.radius: must be in (0, 2], got -0.1"),
            std::string::npos);
  c = small();
  c.actuation.truncateSd = 0;  // used to loop forever in the truncated normal
  EXPECT_NE(errorOf([&] { make(c); }).find("sim.actuation.truncateSd"), std::string::npos);
  c = small();
  c.actuation.forwardNoiseSd = -0.01;
  EXPECT_NE(errorOf([&] { make(c); }).find("sim.actuation.forwardNoiseSd"), std::string::npos);
  c = small();
  c.agent.cameraHeight = 2.0;  // above the 1.5 m agent
  EXPECT_NE(errorOf([&] { make(c); }).find("sim.agent.cameraHeight"), std::string::npos);
}

TEST(BadValues, OrbAndDqnFieldsAreNamed) {
  localization::OrbConfig orb;
  orb.levels = 0;  // used to segfault inside OpenCV
  EXPECT_NE(errorOf([&] { localization::OrbExtractor x(orb); }).find("localizer.orb.levels"),
            std::string::npos);
  learning::DqnConfig d;
  d.batchSize = 0;
  EXPECT_NE(errorOf([&] { learning::DqnLearner l(d); }).find("trainer.dqn.batchSize"),
            std::string::npos);
  d = learning::DqnConfig{};
  d.gamma = 5;
  EXPECT_NE(errorOf([&] { learning::DqnLearner l(d); }).find("trainer.dqn.gamma"),
            std::string::npos);
}

TEST(BadValues, ATaskWithMoreTargetsThanModelsNamesTheModelList) {
  const assets::FurnitureCatalog catalog;
  sim::TaskConfig t;
  t.numTargets = 3;  // as the runner sets it for a 3-target task
  t.targetModels = {"Blend Swap CC-0#barrel"};
  const std::string m = errorOf([&] { sim::EpisodeFactory f(t, catalog); });
  EXPECT_NE(m.find("targets.targetModels: the task has 3 targets, the list names 1 model(s)"),
            std::string::npos)
      << m;
}

TEST(BadValues, AHomeWithoutRoomsHasNoEpisodes) {
  const assets::FurnitureCatalog catalog;
  if (catalog.entries().empty()) GTEST_SKIP() << "furniture catalogs missing";
  sim::Simulator s(assets::Scene{}, small());
  const sim::EpisodeFactory f(sim::TaskConfig{}, catalog);
  const std::string m = errorOf([&] { f.sample(s, 1); });
  EXPECT_NE(m.find("no navigable space"), std::string::npos) << m;
}
