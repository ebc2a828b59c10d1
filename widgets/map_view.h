#pragma once
// Top-down map: the nav grid's occupancy image as the floor plan, the true path (solid) and the
// estimated path (dashed, start ∘ estimate), the current poses with the EKF's 95 % position
// ellipse, the backbone graph, object nodes, true targets and the planned route. Drawn in world
// metres with x to the right and z down (Sweet Home 3D's plan view). Wheel zooms at the cursor,
// drag pans, double click fits the plan. A view step (the timeline) shows the poses of that
// step and the paths up to it, from the history the view holds.

#include <QPointF>
#include <QVector>
#include <QWidget>
#include <memory>

#include "widgets/snapshot.h"

namespace toponav::widgets {

class MapView : public QWidget {
  Q_OBJECT
 public:
  explicit MapView(QWidget* parent = nullptr);
  int truePathSize() const { return static_cast<int>(truePath_.size()); }
  int estimatedPathSize() const { return static_cast<int>(estPath_.size()); }
  /// Points of the pinned run's path (0: none pinned).
  int pinnedPathSize() const { return static_cast<int>(pinnedTrue_.size()); }
  /// Zoom factor over the fitted view (1 = whole plan).
  double zoom() const { return zoom_; }
  /// The step shown by the timeline (-1: live).
  int viewStep() const { return viewStep_; }
  /// The true / estimated world pose drawn as the agent's (the view step's, else the newest).
  Pose2 shownTruePose() const;
  Pose2 shownEstimatedPose() const;
  /// The size of an exported map `width` pixels wide: the legend, then the plan below it at
  /// its own aspect, so the figure holds no empty band (at least the legend's height).
  QSize exportSize(int width) const;
  /// Paints the view as exported into `size` (from exportSize): the map below the legend.
  void paintExport(QPainter& p, const QSize& size) const;

 public slots:
  void show(toponav::widgets::SnapshotPtr snapshot);
  /// Marks the poses of step `step` (the plots' time cursor); -1 clears.
  void setCursorStep(int step);
  /// Shows step `step` of the history (-1 or a step not held: live).
  void setViewStep(int step);
  void fit();
  /// Draws `run`'s true and estimated path beside the current one (null: none).
  void setPinned(std::shared_ptr<const PinnedRun> run);

 protected:
  void paintEvent(QPaintEvent*) override;
  void wheelEvent(QWheelEvent* e) override;
  void mousePressEvent(QMouseEvent* e) override;
  void mouseMoveEvent(QMouseEvent* e) override;
  void mouseDoubleClickEvent(QMouseEvent* e) override;

 private:
  /// The plan's rectangle in world metres (x, z), or 10 m × 10 m without a plan.
  QRectF worldRect() const;
  /// Fits worldRect into `area` (pixels), then the user's zoom and pan.
  QTransform worldToScreen(const QRectF& area) const;
  QTransform worldToScreen() const { return worldToScreen(QRectF(rect())); }
  void paintMap(QPainter& p, const QRectF& area, const QRect& legend) const;
  QRect legendBox(const QFont& small) const;
  int exportPlanTop() const;  ///< pixels: where an exported map's plan area begins
  void drawPose(QPainter& p, const QTransform& t, const Pose2& pose, const QColor& c) const;
  void drawEllipse(QPainter& p, const QTransform& t) const;
  void drawPlanAndGraph(QPainter& p, const QTransform& t) const;
  void drawExplored(QPainter& p, const QTransform& t) const;
  void drawPaths(QPainter& p, const QTransform& t) const;
  void drawTargetsAndObjects(QPainter& p, const QTransform& t) const;
  void drawCursor(QPainter& p, const QTransform& t) const;
  void drawLegend(QPainter& p, const QFont& small, const QRect& box) const;
  int indexOf(int step) const;  ///< into the paths, or -1

  SnapshotPtr snap_;
  std::shared_ptr<const PinnedRun> pinned_;
  QVector<QPointF> pinnedTrue_, pinnedEst_;
  int episode_ = -1;
  QVector<QPointF> truePath_, estPath_;      ///< world metres (x, z)
  QVector<int> steps_;                       ///< step of each path point
  std::vector<Pose2> truePoses_, estPoses_;  ///< world frame, per path point
  int cursorStep_ = -1;
  int viewStep_ = -1;
  double zoom_ = 1.0;
  QPointF pan_;  ///< pixels
  QPointF dragFrom_;
};

}  // namespace toponav::widgets
