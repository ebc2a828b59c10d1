#pragma once
#include <QMainWindow>
#include <QThread>

#include "widgets/sim_worker.h"

class QAction;
class QDoubleSpinBox;
class QLabel;

namespace toponav::widgets {

class DriftPlots;
class MapView;
class OnboardView;
class TuningPanel;

/// The workbench's main window. It holds docks only (onboard view, map, drift plots, tuning,
/// episode summary); the episode runner lives in a worker thread and the window shows the newest
/// snapshot it published. Space = one step, M = one macro, R = run / pause, N = new episode.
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
  void openScene(const QString& scene, int imageSize, quint64 seed);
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

  MapView* mapView() const { return map_; }
  DriftPlots* driftPlots() const { return plots_; }
  OnboardView* onboardView() const { return onboard_; }
  TuningPanel* tuningPanel() const { return tuning_; }
  /// The worker object (it lives in the worker thread: connect to it, do not call it).
  SimWorker* worker() const { return worker_; }

 public slots:
  void stepOnce() { emit stepManyRequested(1); }
  void stepMacro() { emit macroRequested(); }
  void toggleRun();
  /// A new episode with the panel's scene, size, setting and seed (then seed + 1).
  void newEpisode();

 signals:
  void snapshotShown();
  void errorShown(const QString& message);
  void settingsRequested(const toponav::widgets::EpisodeSettings& s);
  void tuningRequested(const toponav::widgets::Tuning& t);
  void loadRequested(const QString& scene, int imageSize, quint64 seed);
  void resetRequested(quint64 seed);
  void stepManyRequested(int n);
  void macroRequested();
  void runRequested(double stepsPerSecond);
  void pauseRequested();

 protected:
  void closeEvent(QCloseEvent* e) override;

 private:
  void buildToolBar();
  void takeSnapshot();
  void showSnapshot(SnapshotPtr s);
  void showError(const QString& message);
  void setRunning(bool on);
  void stopWorker();
  void loadPreferences();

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
  Preferences prefs_;
  QString loadedScene_;
  int loadedSize_ = 0;
  SnapshotPtr last_;
  bool running_ = false;
};

}  // namespace toponav::widgets
