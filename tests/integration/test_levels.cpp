// A two-level home built here: a small ground floor and a larger upper floor that overlap in
// plan, so that a level that leaked into the other would show on its nav grid and in its view.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "core/sim/simulator.h"
#include "tests/temp_dir.h"

using namespace toponav;
namespace fs = std::filesystem;

namespace {

std::string walls(const std::string& level, int x0, int y0, int x1, int y1) {
  std::string out;
  const int c[5][2] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}};
  for (int k = 0; k < 4; ++k)
    out += "<wall level='" + level + "' xStart='" + std::to_string(c[k][0]) + "' yStart='" +
           std::to_string(c[k][1]) + "' xEnd='" + std::to_string(c[k + 1][0]) + "' yEnd='" +
           std::to_string(c[k + 1][1]) + "' thickness='10' height='250'/>\n";
  return out;
}

std::string room(const std::string& name, const std::string& level, int x0, int y0, int x1,
                 int y1) {
  auto pt = [](int x, int y) {
    return "<point x='" + std::to_string(x) + "' y='" + std::to_string(y) + "'/>";
  };
  return "<room name='" + name + "' level='" + level + "'>" + pt(x0, y0) + pt(x1, y0) + pt(x1, y1) +
         pt(x0, y1) + "</room>\n";
}

std::string twoLevelHome() {
  const fs::path dir = test::freshTempDir("two_levels");
  const std::string path = (dir / "Home.xml").string();
  std::ofstream(path) << "<home wallHeight='250'>\n"
                      << "<level id='g' name='Ground' elevation='0' height='250'/>\n"
                      << "<level id='u' name='Upper' elevation='250' height='250'/>\n"
                      << room("Small", "g", 0, 0, 200, 200) << walls("g", 0, 0, 200, 200)
                      << room("Large", "u", 100, 0, 500, 300) << walls("u", 100, 0, 500, 300)
                      << "</home>\n";
  return path;
}

sim::SimConfig config(const std::string& path, const std::string& level) {
  sim::SimConfig c;
  c.scene = path;
  c.home.level = level;
  c.render.width = c.render.height = 64;
  return c;
}

// The names of the objects the camera sees (instance ids), from `pose`.
std::set<std::string> seen(sim::Simulator& s, const Pose2& pose) {
  s.reset(pose, 1);
  const Observation& o = s.observation();
  std::set<std::string> names;
  for (std::uint32_t id : o.ids) {
    if (id == 0) continue;
    const assets::SceneObject* obj = s.scene().object(static_cast<int>(id));
    names.insert(obj ? obj->name : "unknown id " + std::to_string(id));
  }
  return names;
}

}  // namespace

TEST(Levels, TheLevelWithTheMostRoomFloorLoadsAloneOnTheGridAndInTheView) {
  const std::string path = twoLevelHome();
  sim::Simulator upper(config(path, ""));  // the default: Upper, 12 m² of rooms against 4
  const assets::Scene& sc = upper.scene();
  ASSERT_EQ(sc.levels.size(), 2u);
  EXPECT_EQ(sc.level, 1);
  EXPECT_EQ(sc.levels[0].rooms, 1);
  EXPECT_NEAR(sc.levels[0].roomArea, 4.0, 1e-9);
  EXPECT_NEAR(sc.levels[1].roomArea, 12.0, 1e-9);
  ASSERT_EQ(sc.rooms.size(), 1u);
  EXPECT_EQ(sc.rooms[0].name, "Large");
  int wallCount = 0;
  for (const auto& o : sc.objects) {
    EXPECT_EQ(o.name.find("Small"), std::string::npos) << o.name;
    wallCount += o.kind == assets::ObjectKind::Wall;
  }
  EXPECT_EQ(wallCount, 4);
  // The grid: the ground floor's corner outside the upper room is not navigable.
  EXPECT_FALSE(upper.navGrid().navigable(Vec2{0.5, 1.0}));
  EXPECT_TRUE(upper.navGrid().navigable(Vec2{3.0, 1.5}));
  EXPECT_NEAR(upper.navGrid().navigableArea(), 12.0, 3.0);
  // The view towards the ground floor's part of the plan (-x): only the upper level.
  const auto up = seen(upper, Pose2{3.0, 1.5, 1.5707963});
  EXPECT_TRUE(up.count("Large floor")) << "the floor should be in view";
  for (const auto& n : up) EXPECT_EQ(n.find("Small"), std::string::npos) << n;

  sim::Simulator ground(config(path, "Ground"));  // by name
  ASSERT_EQ(ground.scene().rooms.size(), 1u);
  EXPECT_EQ(ground.scene().rooms[0].name, "Small");
  EXPECT_EQ(ground.scene().level, 0);
  EXPECT_FALSE(ground.navGrid().navigable(Vec2{4.0, 1.5}));
  const auto down = seen(ground, Pose2{0.3, 1.0, -1.5707963});  // towards +x
  EXPECT_TRUE(down.count("Small floor"));
  for (const auto& n : down) EXPECT_EQ(n.find("Large"), std::string::npos) << n;
}
