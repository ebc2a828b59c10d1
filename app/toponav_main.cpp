// toponav: the command line. Thin: parse, wire, run.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>

#include "app/commands.h"
#include "core/common/check.h"
#include "core/common/log.h"
#include "core/common/paths.h"
#include "core/common/version.h"

namespace toponav::app {

Command addInfo(CLI::App& app) {
  auto* sub = app.add_subcommand("info", "Version and where the Sweet Home 3D data is");
  return {sub, [] {
            const std::string sh3d = sweetHome3dDir();
            const bool ok = std::filesystem::exists(sh3d + "/sweethome3d.jar");
            std::cout << "toponav " << kVersion << "\n"
                      << "data dir:        " << dataDir() << "\n"
                      << "Sweet Home 3D:   " << sh3d
                      << (ok ? "" : "  (missing: run scripts/setup.sh)") << "\n";
            return ok ? 0 : 1;
          }};
}

}  // namespace toponav::app

int main(int argc, char** argv) {
  using namespace toponav::app;
  CLI::App app{"toponav: macro-action topological navigation under noisy localization"};
  app.set_version_flag("--version", std::string("toponav ") + toponav::kVersion);
  app.require_subcommand(1);
  std::string logLevel = "info";
  app.add_option("--log-level", logLevel, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  const std::vector<Command> commands = {addInfo(app),
                                         addScenes(app),
                                         addRender(app),
                                         addDrive(app),
                                         addLocalize(app),
                                         addBench(app),
                                         addBenchLocalize(*app.get_subcommand("bench")),
                                         addEpisode(app),
                                         addReplay(app),
                                         addBenchEpisode(*app.get_subcommand("bench")),
                                         addTrain(app),
                                         addRelearn(app),
                                         addTune(app),
                                         addFigure(app),
                                         addBenchTrain(*app.get_subcommand("bench")),
                                         addExperiment(app),
                                         addBenchExperiment(*app.get_subcommand("bench")),
                                         addBenchWorkbench(*app.get_subcommand("bench")),
                                         addBenchTriangulate(*app.get_subcommand("bench"))};

  // CLI11 reports a mistyped subcommand only as "a subcommand is required"; name it instead.
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--log-level") {
      ++i;
      continue;
    }
    if (a.empty() || a[0] == '-') continue;
    bool known = false;
    for (const auto* sc : app.get_subcommands([](CLI::App*) { return true; }))
      known = known || sc->get_name() == a;
    if (!known) {
      std::cerr << "toponav: unknown subcommand '" << a << "'; run toponav --help for the list\n";
      return 2;
    }
    break;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  toponav::setLogLevel(logLevel);

  try {
    for (const auto& c : commands)
      if (c.sub->parsed()) return c.run();
  } catch (const toponav::LoadError& e) {
    std::cerr << "toponav: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "toponav: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
