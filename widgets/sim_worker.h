#pragma once
// The worker bridge (DESIGN.md conventions 6 and 7): a QObject that lives on its own QThread and
// runs a session (core/session) through a SessionRun. Commands arrive as queued slots; after each
// one it puts an immutable snapshot into the mailbox (newest wins) and signals
// snapshotAvailable(). Nothing crosses the thread boundary as an exception: failures become the
// failed() signal.
//
// The held session always reproduces the current episode: settings, the episode's seed as its
// seed, one episode, the initial tuning and the episode's tuning events. The slots edit it and
// start a new SessionRun from it, built aside so that a failure keeps the running episode.
//
// There is no manual driving: every action comes from the runner's controller, so that the
// localizer, the map and the evaluator always see the same actions as the simulator.

#include <QElapsedTimer>
#include <QObject>
#include <QString>
#include <atomic>
#include <memory>
#include <vector>

#include "core/session/session.h"
#include "widgets/snapshot.h"

class QTimer;

namespace toponav::session {
class RecordingWriter;
class SessionRun;
struct StepRecord;
}  // namespace toponav::session

namespace toponav::widgets {

/// The episode settings (condition, task, policy, budget) a session file holds.
EpisodeSettings settingsOf(const session::Session& s);

class SimWorker : public QObject {
  Q_OBJECT
 public:
  SimWorker();
  ~SimWorker() override;
  /// Thread-safe: the newest snapshot not yet taken (null if none).
  SnapshotPtr takeSnapshot() { return mailbox_.take(); }
  /// Thread-safe: ends a long command (macro, many steps, run) at the next step, for shutdown.
  void requestStop() { stop_ = true; }

 public slots:
  /// Condition, task, policy and budget for the next load or reset.
  void setSettings(const toponav::widgets::EpisodeSettings& s);
  /// Live parameters: applied to the running episode from its next step (a session tuning
  /// event, drawn as a marker there), and the initial tuning of every later episode.
  void setTuning(const toponav::widgets::Tuning& t);
  /// Sets the session's scene (example name or path) and image size, then resets with `seed`.
  /// `level`: a level id or name, empty for the home's default.
  void load(const QString& scene, const QString& level, int imageSize, quint64 seed);
  /// A new episode of the session with `seed` and the current settings and tuning.
  void reset(quint64 seed);
  /// Opens a session file and runs its first episode (with its tuning events).
  void openSession(const QString& path);
  /// The session now lives at `path` (saved there): its relative paths are rebased.
  void setSessionFile(const QString& path);
  /// Re-simulates the current episode up to `step` (same seed, the tuning events up to it),
  /// drops the later events and continues live from there; the panel's tuning applies from
  /// `step` + 1 if it differs.
  void branchAt(int step);
  /// One elementary step of the runner.
  void stepOnce();
  /// `n` elementary steps (fewer if the episode ends), one snapshot at the end.
  void stepMany(int n);
  /// Steps until the next FOUND or the end of the episode.
  void stepMacro();
  /// Steps at `stepsPerSecond` (<= 0: as fast as possible) until pause() or the end.
  void run(double stepsPerSecond);
  void pause();
  /// Records the current episode into a new SQLite recording at `path` (core/session/
  /// recording): its steps so far at once, then every step and tuning change as it happens.
  /// It ends with the episode, at stopRecording(), or when another run starts (a new episode,
  /// a session, a branch); the session then names it, so that saving and reopening scrubs it.
  void startRecording(const QString& path);
  void stopRecording();

 signals:
  void snapshotAvailable();
  void failed(const QString& message);
  void runningChanged(bool running);
  /// The recording now being written; empty when none.
  void recordingChanged(const QString& path);

 private:
  bool ready();
  /// Builds a run of `s` (anchored at `file`), steps it to `upTo` and makes it current. On an
  /// error emits `what: error` and keeps the current episode; false then.
  bool start(const session::Session& s, const QString& file, int upTo, const QString& what);
  void newEpisode(session::Session s, quint64 seed, const QString& what);
  bool advance();  ///< one step + its sample; false if the episode is over
  void playedEvents();
  void tick();
  void sample();
  void publish();
  void stopRun();
  void recordStep();  ///< after a step: into records_, and into the recording if one is open
  /// Closes the recording; `keep`: the session names it (it describes the current run).
  void endRecording(bool keep, const QString& why);

  std::unique_ptr<session::SessionRun> run_;
  std::shared_ptr<const FloorPlan> plan_;
  session::Session session_;                        ///< reproduces the current episode
  QString file_;                                    ///< where session_ lives (empty: nowhere yet)
  std::shared_ptr<const session::Session> shared_;  ///< session_ as last published
  bool haveSession_ = false;  ///< session_ holds a scene (a load or open succeeded)
  int opened_ = 0;
  EpisodeSettings settings_;
  Tuning tuning_;     ///< the panel's; the next episode's initial tuning
  Tuning effective_;  ///< in effect in the run (the latest event's)
  int tuningFromSession_ = 0;
  std::size_t nextEvent_ = 0;  ///< session_.tuning events not yet reached
  std::vector<TuningMark> marks_;
  SnapshotMailbox mailbox_;
  int episode_ = 0;
  std::vector<StepSample> unsent_;
  QTimer* timer_ = nullptr;
  QElapsedTimer clock_;
  double stepsPerSecond_ = 0;
  double owed_ = 0;  ///< steps due but not yet made while running
  std::atomic<bool> stop_{false};
  std::vector<session::StepRecord> records_;  ///< every step of the current run, for recording
  std::unique_ptr<session::RecordingWriter> recorder_;
  QString recordingPath_;
};

}  // namespace toponav::widgets
