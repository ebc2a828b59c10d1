#pragma once
// Drift plots (QCustomPlot), one row each over the elementary step: position error with the
// EKF's position σ and the bumps marked on it (under Full a bumped step is a whole step of false
// odometry), heading error with the yaw σ, Kabsch matches per step with accepted
// (green) and gated-out (red) measurements, and filter consistency: NEES per step and the NIS
// of each measurement (accepted or not) on a log axis between the χ²(3) 95 % band lines, with
// Full-Plus recoveries as purple diamonds. A vertical time cursor is shared by all rows: it
// follows the newest step, or the mouse while a button is held; cursorMoved() reports it.
// Live tuning changes show as orange vertical markers at the first step that ran with them.

#include <QRectF>
#include <QWidget>
#include <array>
#include <memory>
#include <vector>

#include "widgets/snapshot.h"

class QCustomPlot;
class QCPAbstractItem;
class QCPGraph;
class QCPItemStraightLine;
class QCPItemText;

namespace toponav::widgets {

class DriftPlots : public QWidget {
  Q_OBJECT
 public:
  explicit DriftPlots(QWidget* parent = nullptr);
  enum Row { PositionRow, HeadingRow, MatchesRow, ConsistencyRow };
  static constexpr int kRows = 4;
  QCustomPlot* plot(Row r) const { return plots_[r]; }
  /// Data points of the first graph of every row (all rows have one per step).
  int pointCount(Row r) const;
  int cursorStep() const { return cursor_; }
  /// Steps of the tuning markers drawn (each on every row), ascending.
  const std::vector<int>& markSteps() const { return markSteps_; }
  /// The tuning labels' boxes in the position row, widget pixels, in step order.
  std::vector<QRectF> markLabelRects() const;
  /// Writes the rows as one PNG; false if it cannot.
  bool savePng(const QString& path, int width, int height) const;
  /// Draws `run`'s position and heading error, matches and NEES beside the current run's, as
  /// "A: …" curves, and names the current run's "B: …" (null: none). The map's legend and the
  /// timeline carry the runs' full names.
  void setPinned(std::shared_ptr<const PinnedRun> run);
  /// The pinned run's curve in row `r` (null when none is pinned).
  QCPGraph* pinnedGraph(Row r) const { return pinnedGraphs_[r]; }
  /// The bumped steps, each at its position error.
  QCPGraph* bumpGraph() const { return bumps_; }

 public slots:
  void show(toponav::widgets::SnapshotPtr snapshot);
  void setCursorStep(int step);

 signals:
  void cursorMoved(int step);

 private:
  void clear();
  void mouseAt(QCustomPlot* p, double pixelX);
  void addMark(const TuningMark& m);
  /// Stacks labels downwards where they would overlap a label to their left.
  void layoutLabels();

  std::array<QCustomPlot*, kRows> plots_{};
  std::array<QCPItemStraightLine*, kRows> cursors_{};
  std::array<QCPGraph*, kRows> pinnedGraphs_{};
  QCPGraph* bumps_ = nullptr;
  std::array<QString, kRows> names_;  ///< each row's first curve, unprefixed
  int pinnedLast_ = 0;                ///< the pinned run's last step
  std::vector<QCPAbstractItem*> markItems_;
  std::vector<int> markSteps_;
  std::vector<QCPItemText*> labels_;  // one per distinct mark step, ascending
  int episode_ = -1;
  int cursor_ = -1;
  int lastStep_ = 0;
  bool following_ = true;  ///< the cursor tracks the newest step
};

}  // namespace toponav::widgets
