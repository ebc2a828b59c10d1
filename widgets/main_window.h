#pragma once
#include <QMainWindow>
#include <QThread>

#include "widgets/sim_worker.h"

class QLabel;

namespace toponav::widgets {

class OnboardView;

/// The workbench's main window. It holds docks only; the simulator runs in a worker thread and
/// the window shows the newest snapshot it published.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  /// Loads a scene in the worker (asynchronously); snapshotShown() or errorShown() follow.
  void openScene(const QString& scene, int imageSize, quint64 seed);
  /// Renders the window into a PNG file; false (and logs) if it cannot be written.
  bool saveScreenshot(const QString& path);
  /// The newest snapshot shown, or null.
  SnapshotPtr lastSnapshot() const { return last_; }

 signals:
  void snapshotShown();
  void errorShown(const QString& message);
  void stepRequested(char action);
  void resetRequested(quint64 seed);
  void loadRequested(const QString& scene, int imageSize, quint64 seed);

 private:
  void showSnapshot(SnapshotPtr s);
  void showError(const QString& message);

  QThread thread_;
  SimWorker* worker_ = nullptr;
  OnboardView* onboard_ = nullptr;
  QLabel* summary_ = nullptr;
  QLabel* status_ = nullptr;
  SnapshotPtr last_;
};

}  // namespace toponav::widgets
