#pragma once
#include <QMainWindow>
#include <QThread>

#include "widgets/sim_worker.h"

class QAction;
class QComboBox;
class QDoubleSpinBox;
class QLabel;

namespace toponav::widgets {

class DriftPlots;
class MapView;
class OnboardView;

/// The workbench's main window. It holds docks only (onboard view, map, drift plots, episode
/// summary); the episode runner lives in a worker thread and the window shows the newest
/// snapshot it published. Space = one step, M = one macro, R = run / pause, N = new episode.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Condition, task, policy and budget for the next load or new episode.
  void setSettings(const EpisodeSettings& s);
  EpisodeSettings settings() const;
  /// Loads a scene in the worker (asynchronously); snapshotShown() or errorShown() follow.
  void openScene(const QString& scene, int imageSize, quint64 seed);
  /// Renders the window into a PNG file; false (and logs) if it cannot be written.
  bool saveScreenshot(const QString& path);
  /// The newest snapshot shown, or null.
  SnapshotPtr lastSnapshot() const { return last_; }
  bool running() const { return running_; }

  MapView* mapView() const { return map_; }
  DriftPlots* driftPlots() const { return plots_; }
  /// The worker object (it lives in the worker thread: connect to it, do not call it).
  SimWorker* worker() const { return worker_; }

 public slots:
  void stepOnce() { emit stepManyRequested(1); }
  void stepMacro() { emit macroRequested(); }
  void toggleRun();
  /// A new episode with the next seed.
  void newEpisode();

 signals:
  void snapshotShown();
  void errorShown(const QString& message);
  void settingsRequested(const toponav::widgets::EpisodeSettings& s);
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

  QThread thread_;
  SimWorker* worker_ = nullptr;
  OnboardView* onboard_ = nullptr;
  MapView* map_ = nullptr;
  DriftPlots* plots_ = nullptr;
  QLabel* summary_ = nullptr;
  QLabel* status_ = nullptr;
  QAction* runAction_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  QComboBox* condition_ = nullptr;
  QComboBox* task_ = nullptr;
  QComboBox* policy_ = nullptr;
  int stepBudget_ = 10000;
  SnapshotPtr last_;
  quint64 nextSeed_ = 0;
  bool running_ = false;
};

}  // namespace toponav::widgets
