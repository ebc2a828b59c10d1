#include "widgets/drift_plots.h"

#include <qcustomplot.h>

#include <QPainter>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "core/localization/consistency.h"

namespace toponav::widgets {

namespace {

QCPGraph* addLine(QCustomPlot* p, const QString& name, const QColor& c, Qt::PenStyle style) {
  QCPGraph* g = p->addGraph();
  g->setName(name);
  g->setPen(QPen(c, 1.5, style));
  g->setAdaptiveSampling(true);
  return g;
}

QCPGraph* addMarks(QCustomPlot* p, const QString& name, const QColor& c,
                   QCPScatterStyle::ScatterShape shape) {
  QCPGraph* g = p->addGraph();
  g->setName(name);
  g->setLineStyle(QCPGraph::lsNone);
  g->setPen(QPen(c, 1.5));
  g->setScatterStyle(QCPScatterStyle(shape, c, 5));
  return g;
}

/// NaN leaves a gap; values are clamped into the log axis' range.
double logSafe(double v) { return std::isnan(v) ? v : std::clamp(v, 1e-3, 1e7); }

}  // namespace

DriftPlots::DriftPlots(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  const QString yLabels[kRows] = {tr("position (m)"), tr("heading (°)"), tr("matches"),
                                  tr("NEES / NIS")};
  for (int r = 0; r < kRows; ++r) {
    auto* p = new QCustomPlot(this);
    p->setMinimumHeight(90);
    // Replotted with every snapshot while running: fast polylines keep the GUI thread free.
    p->setPlottingHint(QCP::phFastPolylines, true);
    p->yAxis->setLabel(yLabels[r]);
    p->axisRect()->setAutoMargins(QCP::msTop | QCP::msBottom | QCP::msRight);
    p->axisRect()->setMargins(QMargins(62, 4, 8, 4));
    p->legend->setVisible(true);
    p->legend->setFont(QFont(font().family(), 8));
    p->legend->setRowSpacing(-3);
    p->axisRect()->insetLayout()->setInsetAlignment(0, Qt::AlignTop | Qt::AlignLeft);
    if (r == ConsistencyRow) p->xAxis->setLabel(tr("elementary step"));
    // Tuning labels sit above the legend (an early change would hide under it otherwise).
    if (r == PositionRow)
      p->addLayer(QStringLiteral("marks"), p->layer("legend"), QCustomPlot::limAbove);
    auto* c = new QCPItemStraightLine(p);
    c->setPen(QPen(QColor(90, 90, 90), 1, Qt::DotLine));
    c->point1->setCoords(0, 1);
    c->point2->setCoords(0, 2);
    cursors_[r] = c;
    connect(p, &QCustomPlot::mousePress, this, [this, p](QMouseEvent* e) {
      if (e->button() == Qt::RightButton) {
        following_ = true;
        setCursorStep(lastStep_);
      } else {
        mouseAt(p, e->position().x());
      }
    });
    connect(p, &QCustomPlot::mouseMove, this, [this, p](QMouseEvent* e) {
      if (e->buttons() & Qt::LeftButton) mouseAt(p, e->position().x());
    });
    layout->addWidget(p, 1);
    plots_[r] = p;
  }
  addLine(plots_[PositionRow], tr("position error"), QColor(200, 40, 40), Qt::SolidLine);
  addLine(plots_[PositionRow], tr("EKF σ (major axis)"), QColor(40, 90, 200), Qt::DashLine);
  bumps_ = addMarks(plots_[PositionRow], tr("bump"), QColor(150, 80, 0),
                    QCPScatterStyle::ssTriangleInverted);
  addLine(plots_[HeadingRow], tr("heading error"), QColor(200, 40, 40), Qt::SolidLine);
  addLine(plots_[HeadingRow], tr("EKF yaw σ"), QColor(40, 90, 200), Qt::DashLine);
  QCPGraph* m = addLine(plots_[MatchesRow], tr("matches"), QColor(110, 110, 110), Qt::SolidLine);
  m->setLineStyle(QCPGraph::lsStepCenter);
  addMarks(plots_[MatchesRow], tr("accepted"), QColor(30, 160, 60), QCPScatterStyle::ssDisc);
  addMarks(plots_[MatchesRow], tr("rejected"), QColor(220, 30, 30), QCPScatterStyle::ssCross);
  QCustomPlot* cons = plots_[ConsistencyRow];
  addLine(cons, tr("NEES"), QColor(200, 40, 40), Qt::SolidLine);
  addMarks(cons, tr("NIS accepted"), QColor(30, 160, 60), QCPScatterStyle::ssDisc);
  addMarks(cons, tr("NIS rejected"), QColor(220, 30, 30), QCPScatterStyle::ssCross);
  addMarks(cons, tr("recovery"), QColor(148, 103, 189), QCPScatterStyle::ssDiamond);
  // NEES spans 10⁻² (overcautious) to 10⁵ (lost): log scale, the band as two grey lines.
  cons->yAxis->setScaleType(QCPAxis::stLogarithmic);
  cons->yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>(new QCPAxisTickerLog));
  for (double b : {localization::kChi2Band3Lo, localization::kChi2Band3Hi}) {
    auto* line = new QCPItemStraightLine(cons);
    line->setPen(QPen(QColor(120, 120, 120), 1, Qt::DashLine));
    line->point1->setCoords(0, b);
    line->point2->setCoords(1, b);
  }
  for (QCustomPlot* p : plots_) p->xAxis->setRange(0, 10);
  setMinimumSize(360, 380);
}

int DriftPlots::pointCount(Row r) const { return plots_[r]->graph(0)->dataCount(); }

void DriftPlots::setPinned(std::shared_ptr<const PinnedRun> run) {
  for (int r = 0; r < kRows; ++r) {
    QCustomPlot* p = plots_[r];
    if (names_[r].isEmpty()) names_[r] = p->graph(0)->name();
    if (pinnedGraphs_[r]) p->removeGraph(pinnedGraphs_[r]);
    pinnedGraphs_[r] = nullptr;
    p->graph(0)->setName(run ? tr("B: ") + names_[r] : names_[r]);
  }
  pinnedLast_ = 0;
  if (run) {
    const QColor grey(130, 130, 130);
    for (int r = 0; r < kRows; ++r)
      pinnedGraphs_[r] = addLine(plots_[r], tr("A: ") + names_[r], grey, Qt::SolidLine);
    for (const StepSample& m : run->steps) {
      const double x = m.step;
      pinnedGraphs_[PositionRow]->addData(x, m.posError);
      pinnedGraphs_[HeadingRow]->addData(x, m.yawErrorDeg);
      pinnedGraphs_[MatchesRow]->addData(x, m.matches);
      pinnedGraphs_[ConsistencyRow]->addData(x, logSafe(m.nees));
      pinnedLast_ = m.step;
    }
  }
  for (QCustomPlot* p : plots_) {
    p->xAxis->setRange(0, std::max({10, lastStep_, pinnedLast_}));
    p->replot(QCustomPlot::rpQueuedReplot);
  }
}

void DriftPlots::clear() {
  for (QCustomPlot* p : plots_)
    for (int g = 0; g < p->graphCount(); ++g)
      if (std::find(pinnedGraphs_.begin(), pinnedGraphs_.end(), p->graph(g)) == pinnedGraphs_.end())
        p->graph(g)->data()->clear();
  for (QCPAbstractItem* it : markItems_) it->parentPlot()->removeItem(it);
  markItems_.clear();
  markSteps_.clear();
  labels_.clear();
  lastStep_ = 0;
  following_ = true;
}

void DriftPlots::addMark(const TuningMark& m) {
  const QColor orange(235, 130, 0);
  for (int r = 0; r < kRows; ++r) {
    auto* line = new QCPItemStraightLine(plots_[r]);
    line->setPen(QPen(orange, 1.5, Qt::DashLine));
    line->point1->setCoords(m.step, 1);
    line->point2->setCoords(m.step, 2);
    markItems_.push_back(line);
  }
  QString what = m.what.section(QLatin1Char(' '), 0, 0).section(QLatin1Char('.'), -1);
  if (m.what.contains(QLatin1Char(';'))) what += QStringLiteral(" …");
  markSteps_.push_back(m.step);
  // Several changes at one step share one label.
  if (markSteps_.size() > 1 && markSteps_[markSteps_.size() - 2] == m.step && !labels_.empty()) {
    labels_.back()->setText(labels_.back()->text() + QStringLiteral("\n") + what);
    return;
  }
  auto* text = new QCPItemText(plots_[PositionRow]);
  text->position->setTypeY(QCPItemPosition::ptAxisRectRatio);
  text->position->setCoords(m.step, 0.02);
  text->setPositionAlignment(Qt::AlignLeft | Qt::AlignTop);
  text->setTextAlignment(Qt::AlignLeft);
  text->setLayer(QStringLiteral("marks"));
  text->setBrush(QColor(255, 255, 255, 225));  // readable over the legend and the curves
  text->setPadding(QMargins(3, 0, 3, 0));
  text->setColor(orange);
  text->setFont(QFont(font().family(), 7));
  text->setText(what);
  labels_.push_back(text);
  markItems_.push_back(text);
}

void DriftPlots::layoutLabels() {
  QCustomPlot* p = plots_[PositionRow];
  const QRect area = p->axisRect()->rect();
  if (area.height() <= 0) return;  // not laid out yet
  std::vector<QRectF> placed;
  for (QCPItemText* t : labels_) {
    const QPointF size = t->bottomRight->pixelPosition() - t->topLeft->pixelPosition();
    QRectF r(p->xAxis->coordToPixel(t->position->key()), area.top() + 0.02 * area.height(),
             size.x() + 2, size.y());
    // Lower the label below every placed one it meets, until it meets none (each move goes
    // strictly down, so this ends).
    for (bool moved = true; moved;) {
      moved = false;
      for (const QRectF& q : placed)
        if (r.intersects(q)) {
          r.moveTop(q.bottom() + 1);
          moved = true;
        }
    }
    placed.push_back(r);
    t->position->setCoords(t->position->key(), (r.top() - area.top()) / area.height());
  }
}

std::vector<QRectF> DriftPlots::markLabelRects() const {
  std::vector<QRectF> out;
  for (const QCPItemText* t : labels_)
    out.emplace_back(t->topLeft->pixelPosition(), t->bottomRight->pixelPosition());
  return out;
}

void DriftPlots::show(SnapshotPtr s) {
  if (!s) return;
  if (s->episode != episode_) {
    episode_ = s->episode;
    clear();
  }
  QCustomPlot* pos = plots_[PositionRow];
  QCustomPlot* head = plots_[HeadingRow];
  QCustomPlot* mat = plots_[MatchesRow];
  QCustomPlot* cons = plots_[ConsistencyRow];
  for (const StepSample& m : s->samples) {
    const double x = m.step;
    pos->graph(0)->addData(x, m.posError);
    pos->graph(1)->addData(x, m.sigmaPos);
    if (m.bumped) bumps_->addData(x, m.posError);
    head->graph(0)->addData(x, m.yawErrorDeg);
    head->graph(1)->addData(x, m.sigmaYawDeg);
    mat->graph(0)->addData(x, m.matches);
    if (m.measured) mat->graph(m.accepted ? 1 : 2)->addData(x, m.matches);
    cons->graph(0)->addData(x, logSafe(m.nees));
    if (!std::isnan(m.nis)) cons->graph(m.accepted ? 1 : 2)->addData(x, logSafe(m.nis));
    if (m.recovered) cons->graph(3)->addData(x, logSafe(m.nis));
    lastStep_ = m.step;
  }
  for (std::size_t i = markSteps_.size(); i < s->marks.size(); ++i) addMark(s->marks[i]);
  for (QCustomPlot* p : plots_) {
    p->xAxis->setRange(0, std::max({10, lastStep_, pinnedLast_}));
    if (p == cons) {
      bool found = false;
      QCPRange y(0.1, 20.0);  // the band is always in view
      for (int g = 0; g < p->graphCount(); ++g) {
        const QCPRange r = p->graph(g)->getValueRange(found, QCP::sdBoth);
        if (found) y.expand(r);
      }
      p->yAxis->setRange(y.lower / 1.5, y.upper * 1.5);
      continue;
    }
    bool found = false;
    QCPRange y(0, 0.1);
    for (int g = 0; g < p->graphCount(); ++g) {
      const QCPRange r = p->graph(g)->getValueRange(found);
      if (found) y.expand(r);
    }
    const double pad = 0.08 * (y.upper - y.lower);
    p->yAxis->setRange(p == head ? y.lower - pad : 0.0, y.upper + pad);
  }
  layoutLabels();
  if (following_) setCursorStep(lastStep_);
  for (QCustomPlot* p : plots_) p->replot(QCustomPlot::rpQueuedReplot);
}

void DriftPlots::setCursorStep(int step) {
  cursor_ = step;
  for (int r = 0; r < kRows; ++r) {
    cursors_[r]->point1->setCoords(step, 1);
    cursors_[r]->point2->setCoords(step, 2);
    plots_[r]->replot(QCustomPlot::rpQueuedReplot);
  }
  emit cursorMoved(step);
}

void DriftPlots::mouseAt(QCustomPlot* p, double pixelX) {
  const int step =
      std::clamp(static_cast<int>(std::lround(p->xAxis->pixelToCoord(pixelX))), 0, lastStep_);
  following_ = step >= lastStep_;
  setCursorStep(step);
}

bool DriftPlots::savePng(const QString& path, int width, int height) const {
  QImage img(width, height, QImage::Format_RGB32);
  img.fill(Qt::white);
  QPainter painter(&img);
  const int h = height / kRows;
  for (int r = 0; r < kRows; ++r) painter.drawPixmap(0, r * h, plots_[r]->toPixmap(width, h));
  painter.end();
  return img.save(path, "PNG");
}

}  // namespace toponav::widgets
