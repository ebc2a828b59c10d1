#pragma once
// Subcommands of the toponav CLI. Each add* function registers one subcommand on the app and
// returns the function to run when it was chosen; main() runs it after parsing.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/experiment/metrics.h"

namespace toponav::localization {
struct LocalizerConfig;
}  // namespace toponav::localization
namespace toponav::sim {
struct RenderConfig;
struct SimConfig;
}  // namespace toponav::sim
namespace toponav::experiment {
class EpisodeRunner;
struct RunnerConfig;
}  // namespace toponav::experiment

namespace toponav::app {

struct Command {
  CLI::App* sub = nullptr;
  std::function<int()> run;
};

Command addInfo(CLI::App& app);
Command addScenes(CLI::App& app);
Command addRender(CLI::App& app);
Command addDrive(CLI::App& app);
Command addBench(CLI::App& app);
Command addLocalize(CLI::App& app);
/// `bench localize`, registered under the bench subcommand.
Command addBenchLocalize(CLI::App& bench);
Command addEpisode(CLI::App& app);
/// `bench episode`, registered under the bench subcommand.
Command addBenchEpisode(CLI::App& bench);
Command addTrain(CLI::App& app);
Command addRelearn(CLI::App& app);
Command addTune(CLI::App& app);
Command addFigure(CLI::App& app);
/// Draws `csv` (learning_curve.csv) into BASE.png and BASE.pdf; `window` < 1 picks one. 0 or 1.
int learningCurveFigure(const std::string& csv, int window, const std::string& title,
                        const std::string& base);
Command addReplay(CLI::App& app);
/// `episode --session FILE`: the session's episodes, JSON lines in `out` (if set), a recording
/// at `record` (if set); with `out`, per episode a trace (if `trace`) and explored-floor dumps
/// every `dumpExplored` steps (if > 0).
int runSessionEpisodes(const std::string& file, const std::string& out, const std::string& record,
                       bool trace = false, int dumpExplored = 0);
/// One episode's per-step files in `dir` for `episode --trace / --dump-explored`:
/// trace-<seed>.csv (if `trace`: action, phase, poses, fit, gate and walk goal per step) and
/// explored-<seed>.jsonl (if `dumpEvery` > 0: the step, true and estimated poses, targets, tried
/// goals, walk ahead and map::toJson of the explored floor, every `dumpEvery` steps and at the
/// end).
class EpisodeOutputs {
 public:
  EpisodeOutputs(const std::string& dir, std::uint64_t seed, bool trace, int dumpEvery);
  void step(const experiment::EpisodeRunner& runner);  ///< after each step
  void end(const experiment::EpisodeRunner& runner);   ///< after the last
 private:
  void dump(const experiment::EpisodeRunner& runner);
  std::ofstream csv_, dump_;
  int every_ = 0;
  int dumpedAt_ = -1;
};
/// `bench train`, registered under the bench subcommand.
Command addBenchTrain(CLI::App& bench);
Command addExperiment(CLI::App& app);
/// `bench experiment`, registered under the bench subcommand.
Command addBenchExperiment(CLI::App& bench);
/// `bench workbench`, registered under the bench subcommand.
Command addBenchWorkbench(CLI::App& bench);
/// `bench triangulate`, registered under the bench subcommand.
Command addBenchTriangulate(CLI::App& bench);

/// An option whose default the help shows and whose value must lie in [lo, hi].
template <class T, class B>
CLI::Option* addRanged(CLI::App* sub, const std::string& name, T& value, const std::string& help,
                       B lo, B hi) {
  return sub->add_option(name, value, help)->capture_default_str()->check(CLI::Range(lo, hi));
}

/// --repeats of a benchmark, 1..100.
inline CLI::Option* addRepeats(CLI::App* sub, int& repeats) {
  return addRanged(sub, "--repeats", repeats, "repeats; the median is reported", 1, 100);
}

/// "a, b or c" from a list of names (a choice list's help text).
inline std::string choiceText(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i)
    out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return out;
}

/// For unsigned options: CLI11 would read "-1" as 2^64 - 1.
inline CLI::Validator unsignedText() {
  return CLI::Validator(
      [](std::string& s) {
        const bool digits = !s.empty() && std::all_of(s.begin(), s.end(),
                                                      [](char c) { return c >= '0' && c <= '9'; });
        return digits ? std::string() : "expected a non-negative integer, got '" + s + "'";
      },
      "UINT");
}

/// A wall time for progress lines: "42s", "3m07s", "1h05m"; "?" if negative or not finite.
std::string duration(double seconds);

/// Median of benchmark repeats (NaN for none).
using experiment::median;

/// Overrides `render`'s fields with those in the JSON file `file` (warnings to stderr), then checks
/// them; LoadError naming the file and field.
void applyRenderConfigFile(const std::string& file, sim::RenderConfig& render);

/// Overrides `localizer`'s fields with those in the JSON file `file` (warnings to stderr);
/// LoadError naming the file and field. The condition is the caller's (it comes from --condition).
void applyLocalizerConfigFile(const std::string& file, localization::LocalizerConfig& localizer);

/// What `episode`, `bench episode`, `train` and `bench train` share: the home, the task, the image
/// size and the step budget, as options.
struct EpisodeSetup {
  std::string scene = "2BedroomApartment", task = "1";
  int size = 128, budget = 10000;
  bool walkAfterMacro = false;   ///< controller.walkAfterMacro
  bool retraceWhenLost = false;  ///< controller.retraceWhenLost
  bool depthStop = false;        ///< controller.depthStop
  bool gtPoseNoise = false;      ///< runner.gtPoseNoise
};
/// --scene, --task, --size and --budget on `sub`, bound to `o`.
void addEpisodeSetupOptions(CLI::App* sub, EpisodeSetup& o);
sim::SimConfig simConfig(const EpisodeSetup& o);
/// LoadError naming --task or --condition for an unknown name.
experiment::RunnerConfig runnerConfig(const EpisodeSetup& o, const std::string& condition);

/// Parses "x,z,yaw_deg" (LoadError naming the flag otherwise).
void parsePoseArg(const std::string& text, double& x, double& z, double& yawDeg);

}  // namespace toponav::app
