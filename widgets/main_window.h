#pragma once
#include <QMainWindow>
#include <QStringList>
#include <QThread>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "widgets/episode_export.h"
#include "widgets/sim_worker.h"

class QAction;
class QDoubleSpinBox;
class QLabel;
class QMenu;

namespace toponav::widgets {

class DriftPlots;
class EvaluateDock;
class MapView;
class OnboardView;
class TimelineBar;
class TuneDialog;
class TuningPanel;

/// The workbench's main window. It holds docks only (onboard view, map, drift plots, tuning,
/// episode summary, timeline); the session runs in a worker thread and the window shows the
/// newest snapshot it published. Space = one step, M = one macro, R = run / pause, N = new
/// episode. The File menu opens and saves sessions (also Open Recent and drag and drop).
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  /// Remember: window layout, scene, image size, settings, tuning and seed are read from
  /// QSettings here and written back on close and on every new episode. Ignore: neither (headless
  /// runs and benchmarks are defined by their command line alone).
  enum class Preferences { Remember, Ignore };
  explicit MainWindow(QWidget* parent = nullptr, Preferences prefs = Preferences::Remember);
  ~MainWindow() override;

  /// Condition, task, policy and budget for the next load or new episode.
  void setSettings(const EpisodeSettings& s);
  EpisodeSettings settings() const;
  /// Loads a scene in the worker (asynchronously); snapshotShown() or errorShown() follow.
  /// `level`: a level id or name of a multi-level home, empty for its default.
  void openScene(const QString& scene, int imageSize, quint64 seed, const QString& level = {});
  /// Live parameters, applied from the next step (as if edited in the panel).
  void setTuning(const Tuning& t);
  /// Run speed in steps/s (0 = as fast as possible), used by the next Run.
  void setRunSpeed(double stepsPerSecond);
  /// Writes the preferences now (Remember only).
  void savePreferences();
  /// Renders the window into a PNG file; false (and logs) if it cannot be written.
  bool saveScreenshot(const QString& path);
  /// The newest snapshot shown, or null.
  SnapshotPtr lastSnapshot() const { return last_; }
  bool running() const { return running_; }

  /// Opens a session file in the worker (asynchronously): snapshotShown() with its first
  /// episode, or errorShown() while the current episode keeps running.
  void openSession(const QString& path);
  /// Saves the session that reproduces the current episode to its file (Save As if none).
  bool saveSession();
  /// Episode ▸ Tune on this session (Ctrl+T): a dialog that tunes the estimator on episodes of
  /// the current session and offers the best values; null (and an error shown) before a load.
  TuneDialog* openTuneDialog();
  /// Help ▸ Shortcuts: every menu action with a shortcut (read from the menus) and the mouse.
  QString shortcutsText() const;
  /// Saves it to `path` (empty: asks with a dialog) and makes that the current file. An error
  /// shows in a dialog and leaves an existing file as it was.
  bool saveSessionAs(const QString& path = {});
  /// The current session file (empty: never saved), and the recent ones, newest first.
  QString sessionFile() const { return sessionFile_; }
  QStringList recentSessions() const { return recent_; }
  /// Opens a recent session; a file that no longer exists is dropped from the list.
  void openRecent(const QString& path);

  /// What to do with unsaved session changes before the window closes or opens another session.
  enum class UnsavedChoice { Save, Discard, Cancel };
  /// Replaces the question (a dialog; Discard when the platform is offscreen, where nobody could
  /// answer): tests answer it themselves.
  void setUnsavedPrompt(std::function<UnsavedChoice()> ask) { askUnsaved_ = std::move(ask); }
  /// True when the current session may be left: unmodified, saved now, or discarded.
  bool confirmLeaveSession();

  MapView* mapView() const { return map_; }
  DriftPlots* driftPlots() const { return plots_; }
  /// Every step of the shown episode so far (Export's CSV and summary figure).
  const EpisodeHistory& history() const { return history_; }
  /// File ▸ Export all: every dock and the episode into `dir` (docs/workbench.md); an error is
  /// shown and returned as false.
  bool exportAllTo(const QString& dir);
  /// File ▸ Record (Ctrl+R, also on the toolbar): records the current episode into a new SQLite
  /// recording at `path` (empty: asks), from its start; it ends with the episode, at
  /// stopRecording(), when another run starts, or when the window closes. Asynchronous: the
  /// title and recordingPath() follow once the worker has opened it (or errorShown()).
  void startRecording(const QString& path = {});
  void stopRecording() { emit stopRecordingRequested(); }
  /// Episode ▸ Pin as A (Ctrl+P): the shown run becomes "A", drawn beside every later run ("B":
  /// a branch, another condition or tuning, an opened recording) on the map, the drift plots
  /// and the timeline, until Clear A (Ctrl+Shift+P). False (an error shown) before an episode.
  bool pinAsA();
  void clearPinned();
  std::shared_ptr<const PinnedRun> pinned() const { return pinned_; }
  /// The recording being written (empty: none), as the worker last reported it.
  QString recordingPath() const { return recording_; }
  OnboardView* onboardView() const { return onboard_; }
  TuningPanel* tuningPanel() const { return tuning_; }
  /// The Episode dock's summary text.
  QWidget* summaryView() const;
  TimelineBar* timeline() const { return timeline_; }
  /// The worker object (it lives in the worker thread: connect to it, do not call it).
  SimWorker* worker() const { return worker_; }

 public slots:
  void stepOnce() { emit stepManyRequested(1); }
  void stepMacro() { emit macroRequested(); }
  void toggleRun();
  /// A new episode with the panel's scene, size, setting and seed (then seed + 1).
  void newEpisode();
  /// Re-simulates the current episode up to `step` and continues from there (the timeline's
  /// "Branch here"); the panel's tuning applies from `step` + 1.
  void branchAt(int step) { emit branchRequested(step); }

 signals:
  void snapshotShown();
  void errorShown(const QString& message);
  void settingsRequested(const toponav::widgets::EpisodeSettings& s);
  void tuningRequested(const toponav::widgets::Tuning& t);
  void loadRequested(const QString& scene, const QString& level, int imageSize, quint64 seed);
  void resetRequested(quint64 seed);
  void stepManyRequested(int n);
  void macroRequested();
  void runRequested(double stepsPerSecond);
  void pauseRequested();
  void openSessionRequested(const QString& path);
  void sessionFileRequested(const QString& path);
  void branchRequested(int step);
  void recordRequested(const QString& path);
  void stopRecordingRequested();
  void recordingChanged(const QString& path);

 protected:
  void closeEvent(QCloseEvent* e) override;
  void dragEnterEvent(QDragEnterEvent* e) override;
  void dropEvent(QDropEvent* e) override;

 private:
  std::vector<QWidget*> buildDocks();
  void startWorker();
  void buildViewAndHelpMenus(const std::vector<QWidget*>& viewItems);
  void buildStatusBar();
  void buildToolBar();
  void takeSnapshot();
  void showSnapshot(SnapshotPtr s);
  void showError(const QString& message);
  void setRunning(bool on);
  void stopWorker();
  void loadPreferences();
  void buildFileMenu();
  void chooseSession();
  bool writeSession(const QString& path);
  void adoptOpenedSession(const FrameSnapshot& s);
  void updateModified(const FrameSnapshot& s);
  void updateTitle();
  void addRecent(const QString& file);
  void storeRecent();
  void rebuildRecentMenu();
  void showHistoryStep(int step);
  void buildExportMenu(QMenu* file);
  void buildRecordAction(QMenu* file);
  void connectEvaluateDock();
  void showRecording(const QString& path);
  /// Asks for a file (`filter`) and writes it with `write`; an error is shown.
  void exportOne(const QString& what, const QString& filter,
                 const std::function<bool(const QString&, QString*)>& write);

  QThread thread_;
  SimWorker* worker_ = nullptr;
  OnboardView* onboard_ = nullptr;
  MapView* map_ = nullptr;
  DriftPlots* plots_ = nullptr;
  QLabel* summary_ = nullptr;
  QLabel* status_ = nullptr;
  QAction* runAction_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  TuningPanel* tuning_ = nullptr;
  TimelineBar* timeline_ = nullptr;
  EvaluateDock* evaluate_ = nullptr;
  QMenu* recentMenu_ = nullptr;
  std::function<UnsavedChoice()> askUnsaved_;
  Preferences prefs_;
  QString loadedScene_, loadedLevel_;
  int loadedSize_ = 0;
  std::shared_ptr<const FloorPlan> shownPlan_;  ///< whose levels the panel lists
  SnapshotPtr last_;
  EpisodeHistory history_;
  QAction* recordAction_ = nullptr;
  QString recording_;
  std::shared_ptr<const PinnedRun> pinned_;
  bool running_ = false;
  QString sessionFile_;
  QString sessionName_;
  QStringList recent_;
  int sessionOpened_ = 0;                             ///< the snapshot's counter last seen
  int tuningFromSession_ = 0;                         ///< the snapshot's counter last seen
  std::optional<std::string> cleanJson_;              ///< the session as last opened or saved
  std::shared_ptr<const session::Session> compared_;  ///< last compared with cleanJson_
};

}  // namespace toponav::widgets
