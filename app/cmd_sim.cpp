// toponav scenes | render | drive
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "app/commands.h"
#include "core/assets/home_loader.h"
#include "core/common/check.h"
#include "core/experiment/task.h"
#include "core/sim/episode.h"
#include "core/sim/image_io.h"
#include "core/sim/nav_grid.h"
#include "core/sim/simulator.h"

namespace toponav::app {

namespace fs = std::filesystem;

void parsePoseArg(const std::string& text, double& x, double& z, double& yawDeg) {
  std::stringstream ss(text);
  char c1 = 0, c2 = 0;
  if (!(ss >> x >> c1 >> z >> c2 >> yawDeg) || c1 != ',' || c2 != ',' || !ss.eof())
    throw LoadError("", "--pose",
                    "expected x,z,yaw_deg (metres, metres, degrees), got '" + text + "'");
}

namespace {

const char* kindName(assets::ObjectKind k) {
  switch (k) {
    case assets::ObjectKind::Furniture:
      return "furniture";
    case assets::ObjectKind::Door:
      return "door";
    case assets::ObjectKind::Window:
      return "window";
    case assets::ObjectKind::Wall:
      return "wall";
    case assets::ObjectKind::Floor:
      return "floor";
    case assets::ObjectKind::Ceiling:
      return "ceiling";
  }
  return "?";
}

void writeObservation(const Observation& obs, const assets::Scene& scene, const fs::path& dir,
                      const std::string& prefix) {
  sim::writeRgbPng(obs, (dir / (prefix + "rgb.png")).string());
  sim::writeDepth16Png(obs, (dir / (prefix + "depth16.png")).string());
  sim::writeIdsPng(obs, (dir / (prefix + "ids.png")).string());
  std::map<std::uint32_t, int> pixels;
  for (auto id : obs.ids)
    if (id) ++pixels[id];
  std::ofstream legend(dir / (prefix + "ids.txt"));
  legend << "# id\tkind\tpixels\trgb\tname\tcatalogId\n";
  for (const auto& [id, n] : pixels) {
    const auto* o = scene.object(static_cast<int>(id));
    std::uint8_t c[3];
    sim::idColour(id, c);
    legend << id << '\t' << (o ? kindName(o->kind) : "?") << '\t' << n << '\t' << int(c[0]) << ','
           << int(c[1]) << ',' << int(c[2]) << '\t' << (o ? o->name : "") << '\t'
           << (o ? o->catalogId : "") << '\n';
  }
  if (!legend) throw LoadError((dir / (prefix + "ids.txt")).string(), "", "cannot write");
}

void makeDir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw LoadError(dir.string(), "", "cannot create directory: " + ec.message());
}

}  // namespace

// The levels of a multi-level home, one line each; the loaded one is marked "*". Navigable area
// per level: each other level with rooms is loaded too.
void printLevels(const std::string& name, const assets::Scene& scene, double navigable) {
  if (scene.levels.size() < 2) return;
  for (std::size_t i = 0; i < scene.levels.size(); ++i) {
    const assets::Level& l = scene.levels[i];
    const bool chosen = static_cast<int>(i) == scene.level;
    std::cout << (chosen ? "  * " : "    ") << std::left << std::setw(8) << l.id << std::setw(12)
              << ("'" + l.name + "'") << std::right << std::fixed << std::setprecision(2)
              << std::setw(7) << l.elevation << " m" << std::setw(4) << l.rooms << " rooms"
              << std::setprecision(1) << std::setw(8) << l.roomArea << " m² of rooms";
    if (chosen) {
      std::cout << ", navigable " << navigable << " m² (the default)\n";
      continue;
    }
    if (l.rooms == 0) {
      std::cout << "\n";
      continue;
    }
    try {
      assets::HomeLoadConfig cfg;
      cfg.level = l.id;
      std::cout << ", navigable "
                << sim::NavGrid(assets::loadExampleHome(name, cfg)).navigableArea() << " m²\n";
    } catch (const LoadError& e) {
      std::cout << ": " << e.what() << "\n";
    }
  }
}

Command addScenes(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "scenes",
      "List the example homes: rooms, furniture, navigable area; every level of the houses ('*': "
      "the one loaded by default, `sim.home.level` picks another)");
  return {sub, [] {
            std::cout << std::left << std::setw(34) << "scene" << std::right << std::setw(6)
                      << "rooms" << std::setw(11) << "furniture" << std::setw(11) << "triangles"
                      << std::setw(16) << "navigable m²"
                      << "\n";
            for (const auto& name : assets::exampleHomeNames()) {
              const assets::Scene scene = assets::loadExampleHome(name);
              int furniture = 0;
              for (const auto& o : scene.objects)
                furniture += o.kind == assets::ObjectKind::Furniture ||
                             o.kind == assets::ObjectKind::Door ||
                             o.kind == assets::ObjectKind::Window;
              const sim::NavGrid grid(scene);
              std::cout << std::left << std::setw(34) << name << std::right << std::setw(6)
                        << scene.rooms.size() << std::setw(11) << furniture << std::setw(11)
                        << scene.triangleCount() << std::setw(15) << std::fixed
                        << std::setprecision(1) << grid.navigableArea() << "\n";
              printLevels(name, scene, grid.navigableArea());
            }
            return 0;
          }};
}

Command addRender(CLI::App& app) {
  auto* sub = app.add_subcommand("render", "Render RGB, depth and instance ids from one pose");
  auto scene = std::make_shared<std::string>("2BedroomApartment");
  auto pose = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto size = std::make_shared<int>(256);
  sub->add_option("--scene", *scene, "example home name or .sh3d / Home.xml path")
      ->capture_default_str();
  sub->add_option("--pose", *pose, "camera pose x,z,yaw_deg (metres, metres, degrees)")->required();
  sub->add_option("--out", *out, "output directory")->required();
  addRanged(sub, "--size", *size, "image width and height, pixels", 16, 2048);
  return {sub, [=] {
            double x, z, yawDeg;
            parsePoseArg(*pose, x, z, yawDeg);
            sim::SimConfig cfg;
            cfg.scene = *scene;
            cfg.render.width = cfg.render.height = *size;
            sim::Simulator s(cfg);
            s.reset(Pose2(x, z, deg2rad(yawDeg)), 0);
            makeDir(*out);
            writeObservation(s.observation(), s.scene(), *out, "");
            std::cout << "wrote " << (fs::path(*out) / "rgb.png").string()
                      << ", depth16.png, ids.png, ids.txt\n";
            return 0;
          }};
}

Command addDrive(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "drive", "Drive the agent with an action string from an episode's start pose");
  auto scene = std::make_shared<std::string>("2BedroomApartment");
  auto actions = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto seed = std::make_shared<std::uint64_t>(0);
  auto size = std::make_shared<int>(256);
  auto noFrames = std::make_shared<bool>(false);
  auto task = std::make_shared<std::string>("1");
  sub->add_option("--scene", *scene, "example home name or .sh3d / Home.xml path")
      ->capture_default_str();
  sub->add_option("--task", *task,
                  "the episode's task: its targets are placed before the start is drawn, so the "
                  "start pose depends on it (" +
                      choiceText(enumNames<experiment::TaskType>()) + ")")
      ->capture_default_str()
      ->check(CLI::IsMember(enumNames<experiment::TaskType>()));
  sub->add_option("--seed", *seed, "episode seed (start pose, targets, actuation noise)")
      ->capture_default_str()
      ->check(unsignedText());
  sub->add_option("--actions", *actions, "F forward, L left, R right, D found; e.g. FFLRRF")
      ->required();
  sub->add_option("--out", *out, "output directory")->required();
  addRanged(sub, "--size", *size, "image width and height, pixels", 16, 2048);
  sub->add_flag("--no-frames", *noFrames, "write poses.csv only");
  return {sub, [=] {
            const auto acts = parseActions(*actions, "--actions");
            sim::SimConfig cfg;
            cfg.scene = *scene;
            cfg.render.width = cfg.render.height = *size;
            sim::Simulator s(cfg);
            // The targets `toponav episode --task` places, so that the start is that episode's.
            sim::TaskConfig targets;
            targets.numTargets =
                experiment::numTargets(enumFromName<experiment::TaskType>(*task, "", "--task"));
            const sim::EpisodeFactory factory(targets, assets::FurnitureCatalog());
            const sim::EpisodeSpec spec = factory.sample(s, *seed);
            factory.apply(s, spec);
            makeDir(*out);
            std::ofstream csv(fs::path(*out) / "poses.csv");
            csv << "step,action,x,z,yaw_deg,collided\n" << std::setprecision(9);
            auto row = [&](int k, char a) {
              const Pose2& p = s.truePose();
              csv << k << ',' << a << ',' << p.x() << ',' << p.z() << ',' << rad2deg(p.yaw()) << ','
                  << (s.observation().collided ? 1 : 0) << '\n';
              if (!*noFrames) {
                std::ostringstream pre;
                pre << "frame_" << std::setw(4) << std::setfill('0') << k << "_";
                writeObservation(s.observation(), s.scene(), *out, pre.str());
              }
            };
            row(0, '-');
            for (std::size_t k = 0; k < acts.size(); ++k) {
              s.step(acts[k]);
              row(static_cast<int>(k + 1), actionChar(acts[k]));
            }
            if (!csv) throw LoadError((fs::path(*out) / "poses.csv").string(), "", "cannot write");
            writeJsonFile((fs::path(*out) / "episode.json").string(), toJson(spec));
            std::cout << "drove " << acts.size() << " actions; wrote "
                      << (fs::path(*out) / "poses.csv").string() << "\n";
            return 0;
          }};
}

}  // namespace toponav::app
