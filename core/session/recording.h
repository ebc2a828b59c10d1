#pragma once
// Recordings of session runs in SQLite: the session JSON, the live tuning events and one row per
// elementary step, each committed on its own (WAL journal), so a crash or SIGKILL of the
// recording process loses at most the step being written and never leaves a half-written file.
// CSV export for pandas or Matlab; replay re-simulates the session and compares step hashes.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/common/json_util.h"
#include "core/session/session.h"
#include "core/session/session_run.h"

struct sqlite3;

namespace toponav::session {

class RecordingWriter {
 public:
  /// Creates the recording at `path` holding `session` (its JSON as run) and `sessionFile` (so
  /// that its relative paths resolve on replay; empty for a session never saved, as in the
  /// workbench). LoadError if `path` exists or cannot be made.
  RecordingWriter(const std::string& path, const Session& session, const std::string& sessionFile);
  ~RecordingWriter();
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  void append(const StepRecord& r);  ///< durable once it returns
  void appendTuning(const TuningEvent& e);
  /// The episode's final record (metrics), once it has ended.
  void endEpisode(int episode, const Json& record);
  const std::string& path() const { return path_; }

 private:
  void exec(const char* sql);
  std::string path_;
  sqlite3* db_ = nullptr;
};

struct Recording {
  std::string path;
  Session session;                   ///< as run, with the tuning events recorded while it ran
  std::string sessionFile;           ///< the file the session came from (anchors relative paths)
  std::vector<StepRecord> steps;     ///< ascending by (episode, step)
  std::vector<Json> episodeRecords;  ///< final metrics of the episodes that ended
  std::vector<int> endedEpisodes;    ///< the episode of each of episodeRecords
  std::vector<std::string> warnings;
};

/// Reads a recording (LoadError naming the file if it is not one or is from a newer schema).
Recording readRecording(const std::string& path);
/// One CSV row per step, with a header.
void exportCsv(const Recording& rec, std::ostream& out);

struct ReplayReport {
  bool identical = true;
  int episodes = 0;        ///< episodes compared
  int steps = 0;           ///< steps compared (identical ones, if diverged: up to the first)
  std::string divergence;  ///< where and how it first diverged (empty if identical)
};
/// Re-simulates the recording's session and compares every recorded step's hash; for an episode
/// that ended, also that the recording holds every step to its end and its final record.
ReplayReport replayCheck(const Recording& rec,
                         const std::function<void(int episode, int step)>& progress = {});

}  // namespace toponav::session
