#include "widgets/map_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace toponav::widgets {

namespace {
const QColor kTrue(20, 120, 220);
const QColor kEst(230, 90, 20);
const QColor kGraph(120, 120, 120);
const QColor kRoute(40, 170, 60);
const QColor kExplored(90, 170, 255, 55);
const QColor kExploredWall(40, 70, 130, 120);
const QColor kFrontier(0, 210, 210);
const QColor kBumped(200, 20, 20);
// The pinned run "A": paler, so the current run stays in front.
const QColor kPinnedTrue(110, 200, 255);
const QColor kPinnedEst(255, 170, 110);
// χ²(2, 0.95): the 95 % ellipse of a 2-D Gaussian is at sqrt(5.991) σ.
constexpr double kChi2_95 = 5.991;
const QColor kBackground(60, 60, 64);
constexpr int kMargin = 8;  ///< pixels round the plan and between the legend and the plan

/// The labels' font: a little smaller than the widget's.
QFont smallFont(const QFont& f) {
  QFont small = f;
  small.setPointSizeF(small.pointSizeF() * 0.85);
  return small;
}

}  // namespace

MapView::MapView(QWidget* parent) : QWidget(parent) {
  setMinimumSize(320, 280);
  setMouseTracking(false);
  setAutoFillBackground(false);
}

void MapView::show(SnapshotPtr s) {
  if (!s) return;
  if (s->episode != episode_) {
    episode_ = s->episode;
    truePath_.clear();
    estPath_.clear();
    steps_.clear();
    truePoses_.clear();
    estPoses_.clear();
    viewStep_ = -1;
  }
  for (const StepSample& m : s->samples) {
    truePath_.push_back({m.trueWorld.x(), m.trueWorld.z()});
    estPath_.push_back({m.estWorld.x(), m.estWorld.z()});
    steps_.push_back(m.step);
    truePoses_.push_back(m.trueWorld);
    estPoses_.push_back(m.estWorld);
  }
  snap_ = std::move(s);
  update();
}

void MapView::setPinned(std::shared_ptr<const PinnedRun> run) {
  pinned_ = std::move(run);
  pinnedTrue_.clear();
  pinnedEst_.clear();
  if (pinned_)
    for (const StepSample& m : pinned_->steps) {
      pinnedTrue_.push_back({m.trueWorld.x(), m.trueWorld.z()});
      pinnedEst_.push_back({m.estWorld.x(), m.estWorld.z()});
    }
  update();
}

void MapView::setCursorStep(int step) {
  cursorStep_ = step;
  update();
}

void MapView::setViewStep(int step) {
  viewStep_ = indexOf(step) < 0 ? -1 : step;
  update();
}

int MapView::indexOf(int step) const {
  const auto it = std::lower_bound(steps_.begin(), steps_.end(), step);
  return it != steps_.end() && *it == step ? int(it - steps_.begin()) : -1;
}

Pose2 MapView::shownTruePose() const {
  const int i = indexOf(viewStep_);
  return i >= 0 ? truePoses_[std::size_t(i)] : snap_ ? snap_->trueWorld : Pose2{};
}

Pose2 MapView::shownEstimatedPose() const {
  const int i = indexOf(viewStep_);
  return i >= 0 ? estPoses_[std::size_t(i)] : snap_ ? snap_->estWorld : Pose2{};
}

void MapView::fit() {
  zoom_ = 1.0;
  pan_ = {};
  update();
}

QRectF MapView::worldRect() const {
  if (snap_ && snap_->plan && !snap_->plan->occupancy.isNull()) {
    const FloorPlan& f = *snap_->plan;
    return QRectF(f.originX, f.originZ, f.occupancy.width() * f.cellSize,
                  f.occupancy.height() * f.cellSize);
  }
  return QRectF(0, 0, 10, 10);
}

QTransform MapView::worldToScreen(const QRectF& area) const {
  const QRectF world = worldRect();
  const double s = std::min((area.width() - 2 * kMargin) / world.width(),
                            (area.height() - 2 * kMargin) / world.height()) *
                   zoom_;
  QTransform t;
  t.translate(area.center().x() + pan_.x(), area.center().y() + pan_.y());
  t.scale(s, s);
  t.translate(-world.center().x(), -world.center().y());
  return t;
}

void MapView::drawPose(QPainter& p, const QTransform& t, const Pose2& pose, const QColor& c) const {
  const QPointF at = t.map(QPointF(pose.x(), pose.z()));
  // Forward is (-sin ψ, -cos ψ) in (x, z).
  const QPointF tip = t.map(
      QPointF(pose.x() - 0.35 * std::sin(pose.yaw()), pose.z() - 0.35 * std::cos(pose.yaw())));
  p.setPen(QPen(c.darker(130), 2));
  p.setBrush(c);
  p.drawEllipse(at, 5, 5);
  p.drawLine(at, tip);
}

void MapView::drawEllipse(QPainter& p, const QTransform& t) const {
  const auto& c = snap_->covXzWorld;
  const double a = c[0], b = c[1], d = c[3];
  if (a + d <= 1e-12) return;
  const double m = 0.5 * (a + d), r = std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  const double l1 = std::max(0.0, m + r), l2 = std::max(0.0, m - r);
  const double angle = 0.5 * std::atan2(2 * b, a - d);  // major axis from +x towards +z
  const double k = std::sqrt(kChi2_95);
  QTransform e;
  e.translate(snap_->estWorld.x(), snap_->estWorld.z());
  e.rotateRadians(angle);
  p.save();
  p.setTransform(e * t);
  p.setPen(QPen(kEst, 0));  // cosmetic pen
  p.setBrush(QColor(kEst.red(), kEst.green(), kEst.blue(), 50));
  p.drawEllipse(QPointF(0, 0), k * std::sqrt(l1), k * std::sqrt(l2));
  p.restore();
}

void MapView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), kBackground);
  if (!snap_) {
    p.setPen(Qt::white);
    p.drawText(rect(), Qt::AlignCenter, tr("No episode yet"));
    return;
  }
  paintMap(p, QRectF(rect()), legendBox(smallFont(font())));
}

int MapView::exportPlanTop() const { return legendBox(smallFont(font())).bottom() + kMargin; }

QSize MapView::exportSize(int width) const {
  const QRectF world = worldRect();
  const int map = int(std::lround((width - 2 * kMargin) * world.height() / world.width()));
  return QSize(width, exportPlanTop() + std::max(map, 0) + 2 * kMargin);
}

void MapView::paintExport(QPainter& p, const QSize& size) const {
  p.fillRect(QRect(QPoint(0, 0), size), kBackground);
  if (!snap_) return;
  const int top = exportPlanTop();
  paintMap(p, QRectF(0, top, size.width(), size.height() - top), legendBox(smallFont(font())));
}

void MapView::paintMap(QPainter& p, const QRectF& area, const QRect& legend) const {
  p.setRenderHint(QPainter::Antialiasing);
  const QTransform t = worldToScreen(area);
  drawPlanAndGraph(p, t);
  drawPaths(p, t);
  const QFont small = smallFont(font());
  p.setFont(small);
  drawTargetsAndObjects(p, t);
  // The covariance is the newest step's: no ellipse for a past step.
  if (viewStep_ < 0) drawEllipse(p, t);
  drawPose(p, t, shownTruePose(), kTrue);
  drawPose(p, t, shownEstimatedPose(), kEst);
  drawCursor(p, t);
  p.resetTransform();
  drawLegend(p, small, legend);
}

/// The floor plan, the backbone graph and the planned route.
void MapView::drawPlanAndGraph(QPainter& p, const QTransform& t) const {
  if (snap_->plan && !snap_->plan->occupancy.isNull()) {
    const FloorPlan& f = *snap_->plan;
    p.save();
    p.setTransform(t);
    p.setRenderHint(QPainter::SmoothPixmapTransform, false);
    p.drawImage(QRectF(f.originX, f.originZ, f.occupancy.width() * f.cellSize,
                       f.occupancy.height() * f.cellSize),
                f.occupancy);
    p.restore();
  }
  drawExplored(p, t);
  // Backbone graph.
  auto node = [&](int i) {
    const MapNodeView& n = snap_->nodes[static_cast<std::size_t>(i)];
    return t.map(QPointF(n.x, n.z));
  };
  p.setPen(QPen(kGraph, 1));
  for (const MapEdgeView& e : snap_->edges) p.drawLine(node(e.a), node(e.b));
  p.setBrush(kGraph);
  for (std::size_t i = 0; i < snap_->nodes.size(); ++i) p.drawEllipse(node(int(i)), 1.8, 1.8);
  // Planned route.
  if (snap_->route.size() > 1) {
    QPolygonF route;
    for (int i : snap_->route)
      if (i >= 0 && i < int(snap_->nodes.size())) route << node(i);
    p.setPen(QPen(kRoute, 3, Qt::SolidLine, Qt::RoundCap, Qt::RoundJoin));
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(route);
  }
}

/// The explored floor (cells in the map frame, placed by the start pose) and the frontier walk.
void MapView::drawExplored(QPainter& p, const QTransform& t) const {
  const Pose2& s = snap_->start;
  const Vec2 o = s.transform({0, 0}), ex = s.transform({1, 0}), ez = s.transform({0, 1});
  const QTransform mapToWorld(ex.x - o.x, ex.z - o.z, ez.x - o.x, ez.z - o.z, o.x, o.z);
  const double c = snap_->exploredCellSize;
  p.save();
  p.setTransform(mapToWorld * t);
  p.setPen(Qt::NoPen);
  for (const ExploredCellView& e : snap_->explored) {
    p.setBrush(e.kind == ExploredCellView::Occupied   ? kExploredWall
               : e.kind == ExploredCellView::Frontier ? kFrontier
               : e.kind == ExploredCellView::Bumped   ? kBumped
                                                      : kExplored);
    p.drawRect(QRectF(e.i * c, e.k * c, c, c));
  }
  p.restore();
  if (!snap_->walk.empty()) {
    QPolygonF walk;
    walk << t.map(QPointF(snap_->estWorld.x(), snap_->estWorld.z()));
    for (const MapNodeView& n : snap_->walk) walk << t.map(QPointF(n.x, n.z));
    p.setPen(QPen(kFrontier, 3, Qt::DotLine, Qt::RoundCap, Qt::RoundJoin));
    p.setBrush(Qt::NoBrush);
    p.drawPolyline(walk);
  }
}

/// The true and estimated paths (up to the view step), and A's when pinned.
void MapView::drawPaths(QPainter& p, const QTransform& t) const {
  p.setBrush(Qt::NoBrush);
  // A view step draws the paths up to it only.
  const int shown = viewStep_ >= 0 ? indexOf(viewStep_) + 1 : int(truePath_.size());
  if (pinned_) {
    p.setPen(QPen(kPinnedTrue, 2));
    p.drawPolyline(t.map(QPolygonF(pinnedTrue_)));
    p.setPen(QPen(kPinnedEst, 2, Qt::DashLine));
    p.drawPolyline(t.map(QPolygonF(pinnedEst_)));
  }
  p.setPen(QPen(kTrue, 2));
  p.drawPolyline(t.map(QPolygonF(truePath_.mid(0, shown))));
  p.setPen(QPen(kEst, 2, Qt::DashLine));
  p.drawPolyline(t.map(QPolygonF(estPath_.mid(0, shown))));
}

/// True targets (squares, numbered in task order) and the map's object nodes.
void MapView::drawTargetsAndObjects(QPainter& p, const QTransform& t) const {
  // True targets: squares, numbered in task order.
  for (std::size_t k = 0; k < snap_->targets.size(); ++k) {
    const TargetTruth& g = snap_->targets[k];
    const QPointF at = t.map(QPointF(g.x, g.z));
    const bool current = g.id == snap_->currentTarget && !snap_->success;
    p.setPen(QPen(Qt::black, 1));
    p.setBrush(current ? QColor(255, 200, 0) : QColor(200, 200, 120));
    p.drawRect(QRectF(at - QPointF(6, 6), QSizeF(12, 12)));
    p.drawText(at + QPointF(8, -6), tr("T%1").arg(k + 1));
  }
  // Object nodes, where the map put them.
  for (const ObjectView& o : snap_->objects) {
    const QPointF at = t.map(QPointF(o.x, o.z));
    p.setPen(QPen(Qt::black, 1));
    p.setBrush(o.target ? QColor(240, 40, 160) : QColor(150, 90, 200));
    const double r = o.target ? 5 : 3.5;
    p.drawEllipse(at, r, r);
    if (o.macroTarget) {
      p.setPen(QPen(kRoute, 2.5));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(at, r + 5, r + 5);
    }
  }
}

/// The time cursor of the plots: both poses of that step, joined.
void MapView::drawCursor(QPainter& p, const QTransform& t) const {
  if (cursorStep_ >= 0) {
    const int i = indexOf(cursorStep_);
    if (i >= 0) {
      p.setPen(QPen(Qt::white, 1.5));
      p.setBrush(Qt::NoBrush);
      p.drawEllipse(t.map(truePath_[i]), 8, 8);
      p.drawEllipse(t.map(estPath_[i]), 8, 8);
      p.drawLine(t.map(truePath_[i]), t.map(estPath_[i]));
    }
  }
}

QRect MapView::legendBox(const QFont& small) const {
  const QFontMetrics fm(small);
  const int lh = fm.height() + 2;
  const int rows = pinned_ ? 11 : 9;
  int boxWidth =
      std::max(150, 44 + fm.horizontalAdvance(tr("explored floor (cyan: frontier, red: bumped)")));
  if (pinned_)
    boxWidth = std::max(boxWidth, 44 + fm.horizontalAdvance(tr("A: true path, ") + pinned_->name));
  return QRect(kMargin, kMargin, boxWidth, rows * lh + 8);
}

void MapView::drawLegend(QPainter& p, const QFont& small, const QRect& box) const {
  const QFontMetrics fm(small);
  const int lh = fm.height() + 2;
  const QString b = pinned_ ? tr("B: ") : QString();
  p.setPen(Qt::NoPen);
  p.setBrush(QColor(255, 255, 255, 215));
  p.drawRoundedRect(box, 4, 4);
  auto row = [&](int i, const QPen& pen, const QString& label, bool dot) {
    const int y = box.top() + 4 + i * lh + lh / 2;
    p.setPen(pen);
    if (dot) {
      p.setBrush(pen.color());
      p.drawEllipse(QPointF(box.left() + 18, y), 4, 4);
    } else {
      p.drawLine(box.left() + 8, y, box.left() + 28, y);
    }
    p.setPen(Qt::black);
    p.drawText(box.left() + 36, y + fm.ascent() / 2 - 1, label);
  };
  int r = 0;
  row(r++, QPen(kTrue, 2), b + tr("true path"), false);
  row(r++, QPen(kEst, 2, Qt::DashLine), b + tr("estimate"), false);
  if (pinned_) {
    row(r++, QPen(kPinnedTrue, 2), tr("A: true path, ") + pinned_->name, false);
    row(r++, QPen(kPinnedEst, 2, Qt::DashLine), tr("A: estimate"), false);
  }
  row(r++, QPen(kRoute, 3), tr("planned route"), false);
  row(r++, QPen(kGraph, 1), tr("backbone"), false);
  row(r++, QPen(kFrontier, 3, Qt::DotLine), tr("frontier walk"), false);
  row(r++, QPen(QColor(90, 170, 255), 1), tr("explored floor (cyan: frontier, red: bumped)"), true);
  row(r++, QPen(QColor(150, 90, 200), 1), tr("object node"), true);
  row(r++, QPen(QColor(240, 40, 160), 1), tr("object node: a target"), true);
  row(r++, QPen(QColor(255, 200, 0), 1), tr("true target (current)"), true);
}

void MapView::wheelEvent(QWheelEvent* e) {
  const double f = std::pow(1.0015, e->angleDelta().y());
  const double nz = std::clamp(zoom_ * f, 0.2, 50.0);
  // Keep the point under the cursor fixed.
  const QPointF c = e->position() - QPointF(width() / 2.0, height() / 2.0);
  pan_ = c - (c - pan_) * (nz / zoom_);
  zoom_ = nz;
  update();
}

void MapView::mousePressEvent(QMouseEvent* e) { dragFrom_ = e->position(); }

void MapView::mouseMoveEvent(QMouseEvent* e) {
  if (!(e->buttons() & Qt::LeftButton)) return;
  pan_ += e->position() - dragFrom_;
  dragFrom_ = e->position();
  update();
}

void MapView::mouseDoubleClickEvent(QMouseEvent*) { fit(); }

}  // namespace toponav::widgets
