// The example sessions in sessions/ load without warnings, and their checkpoints exist.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/session/session.h"

using namespace toponav;
namespace fs = std::filesystem;

TEST(ExampleSessions, AllLoadWithoutWarnings) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("sessions")) {
    if (e.path().extension() != ".json") continue;
    ++n;
    const session::LoadedSession s = session::loadSession(e.path().string());
    EXPECT_TRUE(s.warnings.empty()) << e.path() << ": " << s.warnings.front();
    EXPECT_FALSE(s.session.name.empty()) << e.path();
    EXPECT_FALSE(s.session.description.empty()) << e.path();
  }
  EXPECT_GE(n, 4);
  for (const char* file : {"sessions/trained-policy.json", "sessions/trained-2targets.json",
                           "sessions/cross-home-walks.json"}) {
    const auto trained = session::loadSession(file);
    ASSERT_TRUE(session::isCheckpoint(trained.session.policy)) << file;
    EXPECT_TRUE(fs::exists(session::resolveSessionPath(trained.file, trained.session.policy) +
                           "/policy.pt"))
        << file;
  }
  EXPECT_EQ(session::loadSession("sessions/default.json").session.runner.condition,
            localization::PoseCondition::Full);
  EXPECT_EQ(session::loadSession("sessions/no-ekf-failure.json").session.runner.condition,
            localization::PoseCondition::NoEkf);
  EXPECT_EQ(session::loadSession("sessions/motion-only-drift.json").session.runner.condition,
            localization::PoseCondition::MotionOnly);
  EXPECT_TRUE(session::loadSession("sessions/cross-home-walks.json")
                  .session.runner.controller.walkAfterMacro);
}
