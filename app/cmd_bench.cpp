// toponav bench sim: frames/s of rendering and of a full simulator step, against the raw-buffer
// limit of the software rasterizer (sim::RawTriangleBaseline), on a fixed route through the
// default apartment. Renderer and baseline alternate frame by frame, so that on a shared machine
// both see the same load; render/raw is the median of the per-repeat ratios, in wall time and in
// process CPU time.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/common/json_util.h"
#include "core/common/rng.h"
#include "core/common/stopwatch.h"
#include "core/localization/localizer.h"
#include "core/sim/raw_baseline.h"
#include "core/sim/simulator.h"

namespace toponav::app {

namespace {

double seconds(SteadyClock::time_point a, SteadyClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// CPU time of the whole process (llvmpipe's rasterizer threads included), seconds. Less
/// disturbed than wall time by other processes on a shared machine.
double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// A fixed route: mostly forward with turns, from a seeded start in the largest free region.
std::vector<Action> routeActions(int n) {
  RandomStream r(2026, "bench-route");
  std::vector<Action> a;
  while (static_cast<int>(a.size()) < n) {
    const double u = r.uniform();
    const int run = 1 + static_cast<int>(r.index(6));
    const Action act = u < 0.6   ? Action::MoveForward
                       : u < 0.8 ? Action::TurnLeft
                                 : Action::TurnRight;
    for (int k = 0; k < run && static_cast<int>(a.size()) < n; ++k) a.push_back(act);
  }
  return a;
}

struct SizeResult {
  int size = 0;
  double renderFps = 0, stepFps = 0, rawFps = 0, triangles = 0, objects = 0;
  double ratio = 0;     // raw / render wall time per frame
  double cpuRatio = 0;  // raw / render CPU time per frame
  double cullMs = 0;    // per frame, the renderer choosing what to draw
};

SizeResult benchSize(const assets::Scene& scene, const std::string& sceneName,
                     const sim::RenderConfig& render, int size, int frames, int repeats) {
  sim::SimConfig cfg;
  cfg.scene = sceneName;
  cfg.render = render;
  cfg.render.width = cfg.render.height = size;
  sim::Simulator s(scene, cfg);
  RandomStream startRng(2026, "bench-start");
  const Vec2 p = s.navGrid().sampleNavigable(startRng, 0);
  const Pose2 start(p.x, p.z, startRng.uniform(-kPi, kPi));
  const auto actions = routeActions(frames);

  // The route's true poses (one noisy drive with a fixed seed).
  std::vector<Pose2> poses;
  s.reset(start, 7);
  for (auto a : actions) poses.push_back(s.step(a).after);

  sim::RawTriangleBaseline raw(s.renderer());
  Observation obs;
  std::vector<double> renderFps, stepFps, rawFps, ratio, cpuRatio;
  double tris = 0, objs = 0, cull = 0;
  const double h = cfg.agent.cameraHeight;
  for (int r = 0; r < repeats; ++r) {
    // The baseline's upload of the frame's triangles is not timed.
    double renderTime = 0, rawTime = 0, renderCpu = 0, rawCpu = 0;
    tris = objs = cull = 0;
    for (const auto& q : poses) {
      double c0 = processCpuSeconds();
      auto t0 = SteadyClock::now();
      s.renderer().render(q, h, obs);
      renderTime += seconds(t0, SteadyClock::now());
      renderCpu += processCpuSeconds() - c0;
      const auto st = s.renderer().lastStats();
      tris += st.trianglesDrawn;
      objs += st.objectsDrawn;
      cull += st.cullSeconds;
      raw.prepare(q, h);
      c0 = processCpuSeconds();
      t0 = SteadyClock::now();
      raw.draw(obs);
      rawTime += seconds(t0, SteadyClock::now());
      rawCpu += processCpuSeconds() - c0;
    }
    renderFps.push_back(poses.size() / renderTime);
    rawFps.push_back(poses.size() / rawTime);
    ratio.push_back(rawTime / renderTime);
    cpuRatio.push_back(rawCpu / renderCpu);

    s.reset(start, 7);
    const auto t0 = SteadyClock::now();
    for (auto a : actions) s.step(a);
    stepFps.push_back(actions.size() / seconds(t0, SteadyClock::now()));
  }
  return {size,           median(renderFps),   median(stepFps),
          median(rawFps), tris / poses.size(), objs / poses.size(),
          median(ratio),  median(cpuRatio),    1e3 * cull / poses.size()};
}

}  // namespace

void applyRenderConfigFile(const std::string& file, sim::RenderConfig& render) {
  JsonReadContext ctx{file, {}};
  fromJson(readJsonFile(file), render, ctx, "render");
  for (const auto& w : ctx.warnings) std::cerr << "warning: " << w << "\n";
  sim::checkRenderConfig(render, file);
}

void applyLocalizerConfigFile(const std::string& file, localization::LocalizerConfig& localizer) {
  JsonReadContext ctx{file, {}};
  fromJson(readJsonFile(file), localizer, ctx);
  for (const auto& w : ctx.warnings) std::cerr << "warning: " << w << "\n";
}

Command addBench(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Benchmarks (medians over repeats)");
  bench->require_subcommand(1);
  auto* simCmd = bench->add_subcommand(
      "sim", "Rendering and full simulator steps per second vs. the raw-buffer limit");
  auto scene = std::make_shared<std::string>("2BedroomApartment");
  auto sizes = std::make_shared<std::vector<int>>(std::vector<int>{128, 256, 512});
  auto frames = std::make_shared<int>(300);
  auto repeats = std::make_shared<int>(5);
  auto json = std::make_shared<std::string>();
  auto renderFile = std::make_shared<std::string>();
  simCmd->add_option("--scene", *scene, "example home name or path")->capture_default_str();
  simCmd->add_option("--sizes", *sizes, "image sizes (square), pixels")
      ->delimiter(',')
      ->capture_default_str();
  addRanged(simCmd, "--frames", *frames, "route length, steps", 10, 100000);
  addRepeats(simCmd, *repeats);
  simCmd->add_option("--json", *json, "also write the results as JSON");
  simCmd->add_option("--render-config", *renderFile,
                     "JSON file with RenderConfig fields to change (width and height come from "
                     "--sizes)");
  return {simCmd, [=] {
            sim::RenderConfig render;
            if (!renderFile->empty()) applyRenderConfigFile(*renderFile, render);
            const assets::Scene sc = assets::loadScene(*scene);
            std::cout << "bench sim: " << *scene << ", " << sc.triangleCount()
                      << " triangles in the scene, route of " << *frames << " steps, median of "
                      << *repeats << " repeats\n";
            std::cout << std::setw(6) << "size" << std::setw(12) << "render/s" << std::setw(12)
                      << "step/s" << std::setw(12) << "raw/s" << std::setw(14) << "render/raw"
                      << std::setw(10) << "(cpu)" << std::setw(12) << "tris/frame" << std::setw(12)
                      << "objs/frame" << std::setw(10) << "cull ms"
                      << "\n";
            Json out = Json::array();
            for (int size : *sizes) {
              const SizeResult r = benchSize(sc, *scene, render, size, *frames, *repeats);
              std::cout << std::fixed << std::setprecision(1) << std::setw(6) << r.size
                        << std::setw(12) << r.renderFps << std::setw(12) << r.stepFps
                        << std::setw(12) << r.rawFps << std::setw(14) << std::setprecision(3)
                        << r.ratio << std::setw(10) << r.cpuRatio << std::setw(12)
                        << std::setprecision(0) << r.triangles << std::setw(12) << r.objects
                        << std::setw(10) << std::setprecision(3) << r.cullMs << "\n";
              out.push_back({{"size", r.size},
                             {"renderFps", r.renderFps},
                             {"stepFps", r.stepFps},
                             {"rawFps", r.rawFps},
                             {"renderOverRaw", r.ratio},
                             {"renderOverRawCpu", r.cpuRatio},
                             {"trianglesPerFrame", r.triangles},
                             {"objectsPerFrame", r.objects},
                             {"cullMsPerFrame", r.cullMs}});
            }
            if (!json->empty()) writeJsonFile(*json, out);
            return 0;
          }};
}

}  // namespace toponav::app
