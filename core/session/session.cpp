#include "core/session/session.h"

#include <filesystem>

#include "core/common/files.h"
#include "core/common/log.h"
#include "core/experiment/retired_fields.h"

namespace toponav::session {

namespace fs = std::filesystem;

namespace {

void validate(const Session& s, const std::string& file) {
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw LoadError(file, field, problem);
  };
  if (s.episodes < 1) fail("episodes", "must be >= 1");
  if (s.runner.stepBudget < 1) fail("runner.stepBudget", "must be >= 1");
  if (s.sim.render.width < 32 || s.sim.render.height < 32)
    fail("sim.render", "width and height must be >= 32 pixels");
  for (std::size_t i = 0; i < s.tuning.size(); ++i) {
    const TuningEvent& e = s.tuning[i];
    const std::string at = "tuning[" + std::to_string(i) + "]";
    if (e.episode < 0 || e.episode >= s.episodes)
      fail(at + ".episode", "must be within 0.." + std::to_string(s.episodes - 1));
    if (e.step < 1) fail(at + ".step", "must be >= 1 (the first step run with the values)");
    if (i > 0) {
      const TuningEvent& p = s.tuning[i - 1];
      if (e.episode < p.episode || (e.episode == p.episode && e.step <= p.step))
        fail(at, "events must ascend by (episode, step)");
    }
  }
  if (s.policy.empty()) fail("policy", "expected oracle, random or a checkpoint path");
  if (isCheckpoint(s.policy)) {
    const std::string p = resolveSessionPath(file, s.policy);
    if (!fs::exists(p)) fail("policy", "checkpoint not found: " + p);
  }
}

}  // namespace

bool isScenePath(const std::string& scene) {
  const std::string ext = fs::path(scene).extension().string();
  return scene.find('/') != std::string::npos || ext == ".sh3d" || ext == ".xml";
}

bool isCheckpoint(const std::string& policy) { return policy != "oracle" && policy != "random"; }

std::string resolveSessionPath(const std::string& sessionFile, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  return (fs::path(sessionFile).parent_path() / path).lexically_normal().string();
}

LoadedSession parseSession(const std::string& text, const std::string& file) {
  Json j = parseJson(text, file);
  if (!j.is_object()) throw LoadError(file, "", "a session is a JSON object");
  const auto schema = j.find("schema");
  if (schema == j.end())
    throw LoadError(file, "schema",
                    "missing: a session names its schema version (\"schema\": " +
                        std::to_string(kSchemaVersion) + ")");
  if (!schema->is_number_integer())
    throw LoadError(file, "schema", "expected an integer, got " + schema->dump());
  const int version = schema->get<int>();
  if (version > kSchemaVersion)
    throw LoadError(file, "schema",
                    "version " + std::to_string(version) + " is newer than this toponav reads (" +
                        std::to_string(kSchemaVersion) + "); update toponav");
  if (version < 1) throw LoadError(file, "schema", "must be >= 1");
  LoadedSession out;
  out.file = file;
  JsonReadContext ctx;
  ctx.file = file;
  const std::vector<experiment::RetiredField> retired = experiment::takeRetiredFields(j);
  fromJson(j, out.session, ctx);
  out.warnings = std::move(ctx.warnings);
  validate(out.session, file);
  for (std::string& w : experiment::retiredFieldWarnings(
           retired, out.session.sim, out.session.runner.condition, out.session.runner.task, file)) {
    TOPONAV_LOG_WARN("{}", w);
    out.warnings.push_back(std::move(w));
  }
  return out;
}

LoadedSession loadSession(const std::string& file) {
  return parseSession(readTextFile(file, "session file"), file);
}

Json sessionToJson(const Session& s) { return experiment::withoutRetiredFields(toJson(s)); }

void saveSession(const Session& s, const std::string& file) {
  Session out = s;
  out.schema = kSchemaVersion;
  writeJsonFile(file, sessionToJson(out));
}

Session rebaseSession(Session s, const std::string& fromFile, const std::string& toFile) {
  const fs::path toDir = fs::absolute(fs::path(toFile)).parent_path();
  auto rebase = [&](std::string& p) {
    if (p.empty() || fs::path(p).is_absolute()) return;
    const fs::path abs = fs::absolute(resolveSessionPath(fromFile, p));
    p = abs.lexically_relative(toDir).string();
  };
  if (isScenePath(s.sim.scene)) rebase(s.sim.scene);
  if (isCheckpoint(s.policy)) rebase(s.policy);
  rebase(s.recording);
  return s;
}

experiment::LiveTuning initialTuning(const Session& s) {
  experiment::LiveTuning t;
  t.actuation = s.sim.actuation;
  experiment::takeEstimator(t, s.runner.localizer);
  return t;
}

void setInitialTuning(Session& s, const experiment::LiveTuning& t) {
  s.sim.actuation = experiment::tunedActuation(s.sim.actuation, t);
  experiment::putEstimator(t, s.runner.localizer);
}

}  // namespace toponav::session
