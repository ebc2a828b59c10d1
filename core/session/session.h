#pragma once
// A session (DESIGN.md session/): one human-readable JSON file with every config struct, the
// seeds, the policy (a checkpoint path relative to the session file), the live tuning changes of
// a run and, optionally, the recording of that run. Reading keeps the default of a missing
// field, warns about an unknown one and rejects a wrong type naming the field's path; a schema
// version newer than this build is refused.

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/json_util.h"
#include "core/experiment/episode_runner.h"
#include "core/experiment/live_tuning.h"
#include "core/experiment/trainer.h"
#include "core/sim/simulator.h"

namespace toponav::session {

/// The schema this build writes and the newest it reads.
constexpr int kSchemaVersion = 1;

/// A live change: from `step` on (the first step that runs with it) of episode `episode`, the
/// tuned parameters are `tuning` (all of them, not only the changed ones).
struct TuningEvent {
  int episode = 0;  ///< 0-based index into the session's episodes
  int step = 1;     ///< elementary step, 1-based
  experiment::LiveTuning tuning;
};
template <class V>
void describe(V& v, TuningEvent& c) {
  v("episode", c.episode, Range::atLeastBelow(0, 10000000));
  v("step", c.step, Range::within(1, 1000000));
  v("tuning", c.tuning);
}

struct Session {
  int schema = kSchemaVersion;
  std::string name;         ///< shown in the workbench's title; empty: the file's stem
  std::string description;  ///< one line for humans
  sim::SimConfig sim;       ///< scene (example name, or a path relative to the session file)
  experiment::RunnerConfig runner;     ///< task, condition, budget, perception … controller
  experiment::TrainerConfig training;  ///< for `toponav train --session`, and the record
  std::string policy = "oracle";       ///< oracle, random, or a checkpoint directory / policy.json
  std::uint64_t seed = 1000;           ///< seed of the first episode (then seed + 1, …)
  int episodes = 1;                    ///< episodes a run of this session makes
  std::vector<TuningEvent> tuning;     ///< live changes, ascending by (episode, step)
  std::string recording;  ///< SQLite recording of a run, relative to the session file; optional
};
template <class V>
void describe(V& v, Session& c) {
  v("schema", c.schema, Range::within(1, kSchemaVersion));
  v("name", c.name);
  v("description", c.description);
  v("sim", c.sim);
  v("runner", c.runner);
  v("training", c.training);
  v("policy", c.policy);
  v("seed", c.seed);
  v("episodes", c.episodes, Range::within(1, 10000000));
  v("tuning", c.tuning);
  v("recording", c.recording);
}

/// A session as read from a file: the file (for relative paths) and the reader's warnings.
struct LoadedSession {
  Session session;
  std::string file;  ///< as given; relative paths inside resolve against its directory
  std::vector<std::string> warnings;
};

/// Parses a session from JSON text; `file` names it in messages and anchors relative paths.
/// Throws LoadError: bad JSON (line, column), a missing or future schema, a wrong type (field
/// path), an invalid value, or a checkpoint that does not exist.
LoadedSession parseSession(const std::string& text, const std::string& file);
/// Reads a session file (LoadError if it cannot be read; see parseSession).
LoadedSession loadSession(const std::string& file);
/// The JSON of a session (every field, defaults included).
Json sessionToJson(const Session& s);
/// Writes atomically (temporary file + rename): a crash never leaves a half-written session.
void saveSession(const Session& s, const std::string& file);

/// `path` as the session file at `sessionFile` means it: absolute paths and bare example scene
/// names stay; relative paths resolve against the session file's directory.
std::string resolveSessionPath(const std::string& sessionFile, const std::string& path);
/// Rewrites the session's relative paths (scene file, checkpoint, recording) so that they
/// mean the same files when the session is saved at `toFile` instead of `fromFile`.
Session rebaseSession(Session s, const std::string& fromFile, const std::string& toFile);
/// True if `scene` names a file (a path or .sh3d / .xml) rather than an example home.
bool isScenePath(const std::string& scene);
/// True if `policy` names a checkpoint rather than "oracle" or "random".
bool isCheckpoint(const std::string& policy);

/// The live tuning an episode starts with (the session's sim actuation and localizer configs).
experiment::LiveTuning initialTuning(const Session& s);
/// `s` with the live tuning `t` written into its sim and localizer configs.
void setInitialTuning(Session& s, const experiment::LiveTuning& t);

}  // namespace toponav::session
