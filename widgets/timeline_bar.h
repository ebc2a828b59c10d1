#pragma once
// The timeline under the docks: a slider over the steps 0..N of the current episode (N = steps so
// far), step back / forward, the step shown, and "Branch here". Scrubbing (only while paused)
// reports stepChosen(k); the window shows step k from the history it already holds, without
// re-simulating. At N the view is live. "Branch here" asks the worker to re-simulate up to k and
// continue live from there, with the panel's tuning from k + 1.

#include <QWidget>

class QLabel;
class QPushButton;
class QSlider;
class QToolButton;

namespace toponav::widgets {

class TimelineBar : public QWidget {
  Q_OBJECT
 public:
  explicit TimelineBar(QWidget* parent = nullptr);
  /// The step shown (== lastStep() when live).
  int step() const;
  int lastStep() const { return last_; }
  bool live() const { return step() == last_; }
  QPushButton* branchButton() const { return branch_; }

 public slots:
  /// The episode reached `last`; the view follows it if `follow`, if it was live or running.
  void setLastStep(int last, bool follow);
  /// Scrubbing is off while the worker runs.
  void setRunning(bool running);
  /// Shows step `k` (clamped to 0..N) as if the user had chosen it.
  void showStep(int k);
  /// The pinned run's length beside the current one (-1: none pinned).
  void setPinnedLength(int steps);

 signals:
  void stepChosen(int step);
  void branchRequested(int step);

 private:
  void updateState();

  QSlider* slider_ = nullptr;
  QToolButton* back_ = nullptr;
  QToolButton* forward_ = nullptr;
  QLabel* label_ = nullptr;
  QPushButton* branch_ = nullptr;
  int last_ = 0;
  int pinned_ = -1;
  bool running_ = false;
};

}  // namespace toponav::widgets
