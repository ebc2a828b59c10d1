// Session files: every config field survives save → load, and each kind of malformed session
// gives an error that names the file and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/session/session.h"
#include "tests/temp_dir.h"

using namespace toponav;
using namespace toponav::session;
namespace fs = std::filesystem;

namespace {

/// A different value inside the field's declared range (the round trip must not be refused).
double shifted(double v, const Range& r, bool integer) {
  const double candidates[] = {integer ? v + 3 : v * 1.25 + 0.125, integer ? v + 1 : (v + r.hi) / 2,
                               integer ? v - 1 : (v + r.lo) / 2};
  for (double c : candidates)
    if (c != v && r.contains(c) && (!integer || c == std::floor(c))) return c;
  if (r.lo != r.hi) ADD_FAILURE() << "no other value in range near " << v;
  return v;  // a one-value range (the schema version)
}

/// Every leaf changed: numbers shifted within their ranges, booleans flipped; strings and enums
/// stay valid.
void perturb(Json& j, const std::string& path, const std::map<std::string, Range>& ranges) {
  const auto at = [&](const std::string& key) { return path.empty() ? key : path + "." + key; };
  if (j.is_object()) {
    for (auto& [k, v] : j.items()) perturb(v, at(k), ranges);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      perturb(j[i], j[i].is_number() ? path + "[]" : path + "[" + std::to_string(i) + "]", ranges);
  } else if (j.is_boolean()) {
    j = !j.get<bool>();
  } else if (j.is_number()) {
    const auto it = ranges.find(path);
    const Range r = it == ranges.end() ? Range{} : it->second;
    if (j.is_number_unsigned())
      j = static_cast<std::uint64_t>(shifted(static_cast<double>(j.get<std::uint64_t>()), r, true));
    else if (j.is_number_integer())
      j = static_cast<long long>(shifted(static_cast<double>(j.get<long long>()), r, true));
    else
      j = shifted(j.get<double>(), r, false);
  }
}

void perturb(Json& j) {
  std::map<std::string, Range> ranges;
  for (const NumericField& f : numericFields(Session{})) ranges[f.path] = f.range;
  perturb(j, "", ranges);
}

std::string expectLoadError(const std::string& text, const std::string& file) {
  try {
    parseSession(text, file);
  } catch (const LoadError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no LoadError for: " << text.substr(0, 80);
  return {};
}

}  // namespace

TEST(SessionFile, EveryConfigFieldRoundTrips) {
  Json j = sessionToJson(Session{});
  perturb(j);
  j["schema"] = kSchemaVersion;
  j["name"] = "round trip";
  j["policy"] = "random";
  j["runner"]["condition"] = "motion-only";
  j["runner"]["task"] = "3-terminal";
  TuningEvent e;
  e.episode = 2;
  e.step = 40;
  e.tuning.ekf.gateChi2 = 20;
  j["tuning"] = Json::array({toJson(e)});
  j["episodes"] = 4;
  const LoadedSession a = parseSession(j.dump(), "a.json");
  EXPECT_TRUE(a.warnings.empty());
  EXPECT_EQ(sessionToJson(a.session), j);  // nothing dropped, nothing defaulted
  EXPECT_EQ(a.session.runner.condition, localization::PoseCondition::MotionOnly);
  EXPECT_EQ(a.session.tuning.at(0).step, 40);
  EXPECT_DOUBLE_EQ(a.session.tuning.at(0).tuning.ekf.gateChi2, 20);

  const fs::path d = test::freshTempDir("session_rt");
  saveSession(a.session, (d / "s.json").string());
  const LoadedSession b = loadSession((d / "s.json").string());
  EXPECT_EQ(sessionToJson(b.session), j);
  fs::remove_all(d);
}

TEST(SessionFile, MissingFieldsTakeDefaultsAndUnknownFieldsWarn) {
  const LoadedSession s =
      parseSession(R"({"schema": 1, "seed": 7, "runner": {"stepBudget": 50, "colour": 3}})", "m");
  EXPECT_EQ(s.session.seed, 7u);
  EXPECT_EQ(s.session.runner.stepBudget, 50);
  EXPECT_EQ(s.session.sim.scene, sim::SimConfig{}.scene);
  EXPECT_EQ(toJson(s.session.runner.localizer), toJson(localization::LocalizerConfig{}));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("runner.colour"), std::string::npos) << s.warnings[0];
}

TEST(SessionFile, MalformedSessionsGivePreciseErrors) {
  std::string m = expectLoadError("{\"schema\": 1,\n \"seed\": }", "bad.json");
  EXPECT_NE(m.find("bad.json"), std::string::npos) << m;
  EXPECT_NE(m.find("line 2"), std::string::npos) << m;

  m = expectLoadError(R"({"schema": 1, "runner": {"localizer": {"ekf": {"gateChi2": "x"}}}})",
                      "type.json");
  EXPECT_NE(m.find("runner.localizer.ekf.gateChi2"), std::string::npos) << m;
  EXPECT_NE(m.find("number"), std::string::npos) << m;

  m = expectLoadError(R"({"schema": 2})", "future.json");
  EXPECT_NE(m.find("schema"), std::string::npos) << m;
  EXPECT_NE(m.find("newer"), std::string::npos) << m;

  m = expectLoadError(R"({"seed": 3})", "noschema.json");
  EXPECT_NE(m.find("schema"), std::string::npos) << m;

  m = expectLoadError(R"({"schema": 1, "runner": {"condition": "telepathy"}})", "enum.json");
  EXPECT_NE(m.find("runner.condition"), std::string::npos) << m;
  EXPECT_NE(m.find("gt-pose"), std::string::npos) << m;  // lists the accepted names

  const fs::path d = test::freshTempDir("session_ckpt");
  m = expectLoadError(R"({"schema": 1, "policy": "policies/none"})", (d / "s.json").string());
  EXPECT_NE(m.find("policy"), std::string::npos) << m;
  EXPECT_NE(m.find((d / "policies/none").string()), std::string::npos) << m;

  m = expectLoadError(R"({"schema": 1, "episodes": 2, "tuning": [{"episode": 2, "step": 5}]})",
                      "ev.json");
  EXPECT_NE(m.find("tuning[0].episode"), std::string::npos) << m;
  fs::remove_all(d);
}

TEST(SessionFile, RelativePathsResolveAgainstTheSessionFileAndRebase) {
  const fs::path d = test::freshTempDir("session_paths");
  fs::create_directories(d / "policies/p");
  fs::create_directories(d / "sub");
  std::ofstream(d / "policies/p/policy.json") << "{}";
  Session s;
  s.policy = "policies/p";
  s.recording = "run.sqlite";
  s.sim.scene = "homes/my.sh3d";
  const std::string from = (d / "s.json").string(), to = (d / "sub/t.json").string();
  EXPECT_EQ(resolveSessionPath(from, s.policy), (d / "policies/p").string());
  EXPECT_EQ(resolveSessionPath(from, "/abs/x"), "/abs/x");
  const Session r = rebaseSession(s, from, to);
  EXPECT_EQ(r.policy, "../policies/p");
  EXPECT_EQ(r.recording, "../run.sqlite");
  EXPECT_EQ(r.sim.scene, "../homes/my.sh3d");
  EXPECT_EQ(resolveSessionPath(to, r.policy), (d / "policies/p").string());
  Session example;
  example.sim.scene = "Studio";  // an example home's name is not a path
  EXPECT_EQ(rebaseSession(example, from, to).sim.scene, "Studio");
  fs::remove_all(d);
}

TEST(SessionFile, InitialTuningComesFromTheConfigs) {
  Session s;
  experiment::LiveTuning t;
  t.actuation.turnNoiseSdDeg = 4;
  t.ekf.gateChi2 = 30;
  t.gate.maxPositionVariance = 0.5;
  setInitialTuning(s, t);
  EXPECT_DOUBLE_EQ(s.sim.actuation.turnNoiseSdDeg, 4);
  EXPECT_DOUBLE_EQ(s.sim.actuation.forwardStep, sim::ActuationConfig{}.forwardStep);
  EXPECT_DOUBLE_EQ(s.runner.localizer.ekf.gateChi2, 30);
  EXPECT_EQ(toJson(initialTuning(s).gate), toJson(t.gate));
}

TEST(SessionFile, AnOldFilesCopiesOfTheActionSpaceAreFoldedInAndNamedWhenTheyDisagree) {
  // Sessions saved before the action space had one source hold copies of the step sizes, camera
  // height, radius and condition in the runner's parts and the nav grid. They load without an
  // "unknown field" warning; a copy that disagrees with the value the run uses is named (it
  // never changed a run: the runner overwrote it).
  const LoadedSession s = parseSession(
      R"({"schema": 1, "runner": {"localizer": {"forwardStep": 0.3, "turnDeg": 10,
          "condition": "full"}, "controller": {"turnDeg": 15}}})",
      "c.json");
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[0],
            "c.json: runner.localizer.forwardStep: 0.3 is no longer read; the run uses "
            "sim.actuation.forwardStep (0.25)");
  EXPECT_NE(s.warnings[1].find("runner.controller.turnDeg: 15 is no longer read"),
            std::string::npos);
  // Copies that agree with their source, as every saved session's do, load silently.
  const LoadedSession t = parseSession(
      R"({"schema": 1, "sim": {"actuation": {"turnDeg": 15}, "navGrid": {"agentHeight": 1.5}},
          "runner": {"condition": "no-ekf", "localizer": {"turnDeg": 15, "condition": "no-ekf"},
          "map": {"turnDeg": 15, "freeSpace": {"agentRadius": 0.1}}}})",
      "t");
  EXPECT_TRUE(t.warnings.empty()) << t.warnings.front();
  EXPECT_DOUBLE_EQ(t.session.sim.actions().turnDeg, 15);
  const LoadedSession u = parseSession(
      R"({"schema": 1, "sim": {"navGrid": {"agentRadius": 0.3}},
          "runner": {"localizer": {"condition": "gt-pose"}}})",
      "u.json");
  ASSERT_EQ(u.warnings.size(), 2u);
  EXPECT_EQ(u.warnings[0],
            "u.json: runner.localizer.condition: \"gt-pose\" is no longer read; the run uses "
            "runner.condition (\"full\")");
  EXPECT_EQ(u.warnings[1],
            "u.json: sim.navGrid.agentRadius: 0.3 is no longer read; the run uses "
            "sim.agent.radius (0.1)");
  // A saved session holds each of them once, at its source.
  const std::string saved = sessionToJson(u.session).dump();
  for (const char* gone : {"agentRadius", "forwardStep\":0.25,\"turnDeg\":10.0,\"cameraHeight"})
    EXPECT_EQ(saved.find(gone), std::string::npos) << gone;
  EXPECT_EQ(sessionToJson(u.session)["sim"]["agent"]["radius"], 0.1);
}

TEST(SessionFile, TheTargetCountsComeFromTheTaskOnly) {
  // Older sessions hold the count twice more (the targets' and the network's); the runner and
  // trainer set both from runner.task. An old file's default 1 loads silently whatever the task.
  const LoadedSession old = parseSession(
      R"({"schema": 1, "runner": {"task": "3-terminal", "targets": {"numTargets": 1}},
          "training": {"dqn": {"network": {"numTargets": 3, "patchSize": 8}}}})",
      "old.json");
  EXPECT_TRUE(old.warnings.empty()) << old.warnings.front();
  EXPECT_EQ(old.session.training.dqn.network.patchSize, 8);
  const LoadedSession edited = parseSession(
      R"({"schema": 1, "runner": {"task": "2-immediate", "targets": {"numTargets": 3}},
          "training": {"dqn": {"network": {"numTargets": 2}}}})",
      "e.json");
  ASSERT_EQ(edited.warnings.size(), 1u);
  EXPECT_EQ(edited.warnings[0],
            "e.json: runner.targets.numTargets: 3 is no longer read; the run uses runner.task "
            "(2-immediate, 2 target(s))");
  // Saved sessions hold the count once, as the task.
  const Json saved = sessionToJson(edited.session);
  EXPECT_FALSE(saved["runner"]["targets"].contains("numTargets"));
  EXPECT_FALSE(saved["training"]["dqn"]["network"].contains("numTargets"));
  EXPECT_EQ(saved["runner"]["task"], "2-immediate");
}
