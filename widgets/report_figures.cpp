#include "widgets/report_figures.h"

#include <qcustomplot.h>

#include <QApplication>
#include <QImage>
#include <QPixmap>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>

#include "core/experiment/learning_curve.h"

namespace toponav::widgets {

using experiment::Condition;
using experiment::TaskType;

namespace {

const std::vector<TaskType> kTasks = {TaskType::One, TaskType::TwoImmediate, TaskType::TwoTerminal,
                                      TaskType::ThreeImmediate, TaskType::ThreeTerminal};
const std::vector<Condition>& kConditions = experiment::allConditions();

QColor colour(Condition c) {
  const std::array<int, 3> rgb = experiment::conditionColour(c);
  return QColor(rgb[0], rgb[1], rgb[2]);
}

QColor light(QColor c) {
  c.setAlpha(80);
  return c;
}

QString shortTask(TaskType t) {
  switch (t) {
    case TaskType::One:
      return "1";
    case TaskType::TwoImmediate:
      return "2 imm.";
    case TaskType::TwoTerminal:
      return "2 term.";
    case TaskType::ThreeImmediate:
      return "3 imm.";
    case TaskType::ThreeTerminal:
      return "3 term.";
  }
  return "?";
}

/// Conditions and tasks that appear, in paper order.
template <class T, class Has>
std::vector<T> present(const std::vector<T>& order, Has has) {
  std::vector<T> out;
  for (T t : order)
    if (has(t)) out.push_back(t);
  return out;
}

/// x of condition k within task group g: groups 1 apart, bars spread over 0.8.
double barKey(int g, int k, int nk, double* width) {
  const double w = 0.8 / std::max(1, nk);
  if (width) *width = w;
  return g + (k - 0.5 * (nk - 1)) * w;
}

void taskTicks(QCPAxis* axis, const std::vector<TaskType>& tasks) {
  auto ticker = QSharedPointer<QCPAxisTickerText>::create();
  for (std::size_t g = 0; g < tasks.size(); ++g)
    ticker->addTick(static_cast<double>(g), shortTask(tasks[g]));
  axis->setTicker(ticker);
  axis->setRange(-0.6, tasks.size() - 0.4);
  axis->setLabel("task type (targets, reward)");
}

bool save(QCustomPlot& plot, const QString& base, int w, int h, QString* error) {
  plot.resize(w, h);
  plot.replot();
  const bool png = plot.savePng(base + ".png", w, h);
  const bool pdf = plot.savePdf(base + ".pdf", w, h);
  if (!(png && pdf) && error) *error = "cannot write " + base + (png ? ".pdf" : ".png");
  return png && pdf;
}

bool nothing(QString* error, const char* what) {
  if (error) *error = QString("nothing to draw: ") + what;
  return false;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

QCPAxisRect* panel(QCustomPlot& plot, int col, const QString& title) {
  QCPAxisRect* r = col == 0 ? plot.axisRect() : new QCPAxisRect(&plot);
  if (col > 0) plot.plotLayout()->addElement(1, col, r);
  auto* t = new QCPTextElement(&plot, title, QFont("sans", 10, QFont::Bold));
  plot.plotLayout()->addElement(0, col, t);
  return r;
}

}  // namespace

void ensureGuiApplication() {
  if (QCoreApplication::instance()) return;
  if (!std::getenv("QT_QPA_PLATFORM") && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
    setenv("QT_QPA_PLATFORM", "offscreen", 1);
  static int argc = 1;
  static char name[] = "toponav";
  static char* argv[] = {name, nullptr};
  // Never deleted: destroying a QApplication during static destruction is unsafe.
  static QApplication* app = new QApplication(argc, argv);
  (void)app;
}

bool saveSuccessFigure(const std::vector<experiment::TableRow>& rows, const QString& base,
                       QString* error) {
  if (rows.empty()) return nothing(error, "no table rows");
  auto has = [&](auto pred) { return std::any_of(rows.begin(), rows.end(), pred); };
  const auto tasks =
      present(kTasks, [&](TaskType t) { return has([t](const auto& r) { return r.task == t; }); });
  const auto conds = present(kConditions, [&](Condition c) {
    return has([c](const auto& r) { return r.condition == c; });
  });
  QCustomPlot plot;
  // The legend in one row under the plot: inside, it covers the tallest bars.
  plot.legend->setVisible(true);
  plot.legend->setFont(QFont("sans", 8));
  plot.legend->setFillOrder(QCPLayoutGrid::foColumnsFirst);
  plot.legend->setBorderPen(Qt::NoPen);
  plot.axisRect()->insetLayout()->take(plot.legend);
  plot.plotLayout()->addElement(1, 0, plot.legend);
  plot.plotLayout()->setRowStretchFactor(1, 0.001);
  for (std::size_t k = 0; k < conds.size(); ++k) {
    auto* conv = new QCPBars(plot.xAxis, plot.yAxis);
    auto* genuine = new QCPBars(plot.xAxis, plot.yAxis);
    auto* convErr = new QCPErrorBars(plot.xAxis, plot.yAxis);
    auto* genErr = new QCPErrorBars(plot.xAxis, plot.yAxis);
    double w = 0;
    QVector<double> keys, s, g, sLo, sHi, gLo, gHi;
    for (std::size_t t = 0; t < tasks.size(); ++t)
      for (const auto& r : rows)
        if (r.task == tasks[t] && r.condition == conds[k]) {
          keys << barKey(static_cast<int>(t), static_cast<int>(k), static_cast<int>(conds.size()),
                         &w);
          s << 100 * r.summary.successRate;
          g << 100 * r.summary.genuineRate;
          sLo << 100 * (r.summary.successRate - r.successCi.lo);
          sHi << 100 * (r.successCi.hi - r.summary.successRate);
          gLo << 100 * (r.summary.genuineRate - r.genuineCi.lo);
          gHi << 100 * (r.genuineCi.hi - r.summary.genuineRate);
        }
    const QColor c = colour(conds[k]);
    conv->setData(keys, s);
    conv->setWidth(0.9 * w);
    conv->setBrush(light(c));
    conv->setPen(QPen(c));
    conv->setName(QString::fromStdString(experiment::conditionLabel(conds[k])));
    genuine->setData(keys, g);
    genuine->setWidth(0.5 * w);
    genuine->setBrush(c);
    genuine->setPen(QPen(c));
    convErr->setDataPlottable(conv);
    convErr->setData(sLo, sHi);
    convErr->setPen(QPen(c.darker(150)));
    genErr->setDataPlottable(genuine);
    genErr->setData(gLo, gHi);
    genErr->setPen(QPen(Qt::black));
    // One legend entry per condition.
    for (QCPAbstractPlottable* e :
         {static_cast<QCPAbstractPlottable*>(genuine), static_cast<QCPAbstractPlottable*>(convErr),
          static_cast<QCPAbstractPlottable*>(genErr)})
      e->removeFromLegend();
  }
  taskTicks(plot.xAxis, tasks);
  plot.yAxis->setRange(0, 105);
  plot.yAxis->setLabel("success % (light: conventional, solid: genuine; 95 % Wilson)");
  return save(plot, base, 900, 450, error);
}

bool saveLearningCurveFigure(const std::vector<experiment::TrainRow>& rows, int window,
                             const QString& title, const QString& base, QString* error) {
  if (rows.empty() || window < 1) return nothing(error, "no training episode");
  const auto windows = experiment::curveWindows(rows, window);
  QCustomPlot plot;
  plot.plotLayout()->clear();
  auto* heading = new QCPTextElement(&plot, title, QFont("sans", 10, QFont::Bold));
  plot.plotLayout()->addElement(0, 0, heading);
  auto* rowGrid = new QCPLayoutGrid;
  plot.plotLayout()->addElement(1, 0, rowGrid);
  auto* rates = new QCPAxisRect(&plot);
  auto* actions = new QCPAxisRect(&plot);
  rowGrid->addElement(0, 0, rates);
  rowGrid->addElement(0, 1, actions);
  QVector<double> x, s, g, a, ex, eg;
  for (const auto& w : windows) {
    x << 0.5 * (w.firstEpisode + w.lastEpisode);
    s << 100 * w.success;
    g << 100 * w.genuine;
    a << std::max(1.0, w.medianActions);
  }
  for (const auto& r : rows)
    if (r.evalGenuine >= 0) ex << r.episode, eg << 100 * r.evalGenuine;
  const QColor blue(31, 119, 180);
  auto line = [&](QCPAxisRect* rect, const QVector<double>& y, QColor c, Qt::PenStyle style,
                  QCPScatterStyle::ScatterShape shape, const QString& name) {
    auto* gr = new QCPGraph(rect->axis(QCPAxis::atBottom), rect->axis(QCPAxis::atLeft));
    gr->setData(x, y);
    gr->setPen(QPen(c, 2, style));
    gr->setScatterStyle(QCPScatterStyle(shape, 6));
    gr->setName(name);
    return gr;
  };
  line(rates, s, light(blue).darker(110), Qt::DashLine, QCPScatterStyle::ssCircle,
       QString("training success (%1-episode windows)").arg(window));
  line(rates, g, blue, Qt::SolidLine, QCPScatterStyle::ssDisc, "training genuine success");
  if (!ex.isEmpty()) {
    auto* ev = new QCPGraph(rates->axis(QCPAxis::atBottom), rates->axis(QCPAxis::atLeft));
    ev->setData(ex, eg);
    ev->setLineStyle(QCPGraph::lsNone);
    ev->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssTriangle, QColor(214, 39, 40), 8));
    ev->setName("greedy evaluation, genuine");
  }
  line(actions, a, QColor(80, 80, 80), Qt::SolidLine, QCPScatterStyle::ssDisc,
       "median elementary actions");
  const double last = rows.back().episode * 1.03 + 0.5;  // the last evaluation stays clear
  for (QCPAxisRect* r : {rates, actions}) {
    r->axis(QCPAxis::atBottom)->setRange(0, last);
    r->axis(QCPAxis::atBottom)->setLabel("training episode");
  }
  rates->axis(QCPAxis::atLeft)->setRange(0, 105);
  rates->axis(QCPAxis::atLeft)->setLabel("%");
  auto* legend = new QCPLegend;
  rates->insetLayout()->addElement(legend, Qt::AlignBottom | Qt::AlignRight);
  legend->setLayer("legend");
  legend->setFont(QFont("sans", 8));
  for (int i = 0; i < plot.graphCount(); ++i)
    if (plot.graph(i)->keyAxis()->axisRect() == rates)
      legend->addItem(new QCPPlottableLegendItem(legend, plot.graph(i)));
  QCPAxis* ay = actions->axis(QCPAxis::atLeft);
  ay->setScaleType(QCPAxis::stLogarithmic);
  ay->setTicker(QSharedPointer<QCPAxisTickerLog>::create());
  ay->setLabel("median elementary actions per episode (log)");
  const auto [lo, hi] = std::minmax_element(a.begin(), a.end());
  ay->setRange(std::pow(10.0, std::floor(std::log10(*lo))),  // whole decades: labelled ends
               std::pow(10.0, std::ceil(std::log10(*hi * 1.01))));
  return save(plot, base, 1000, 420, error);
}

bool saveActionsFigure(const std::vector<experiment::CellResult>& cells, const QString& base,
                       QString* error) {
  std::map<std::pair<int, int>, std::vector<double>> actions;
  for (const auto& c : cells)
    for (const auto& r : c.episodes)
      if (r.success)
        actions[{static_cast<int>(c.cell.task), static_cast<int>(c.cell.condition)}].push_back(
            std::max(1, r.actions));
  if (actions.empty()) return nothing(error, "no successful episode");
  auto has = [&](TaskType t, Condition c) {
    return actions.count({static_cast<int>(t), static_cast<int>(c)}) > 0;
  };
  const auto tasks = present(kTasks, [&](TaskType t) {
    return std::any_of(kConditions.begin(), kConditions.end(),
                       [&](Condition c) { return has(t, c); });
  });
  const auto conds = present(kConditions, [&](Condition c) {
    return std::any_of(kTasks.begin(), kTasks.end(), [&](TaskType t) { return has(t, c); });
  });
  QCustomPlot plot;
  plot.legend->setVisible(true);
  plot.legend->setFont(QFont("sans", 8));
  double lo = 1e9, hi = 1;
  for (std::size_t k = 0; k < conds.size(); ++k) {
    auto* box = new QCPStatisticalBox(plot.xAxis, plot.yAxis);
    const QColor c = colour(conds[k]);
    box->setBrush(light(c));
    box->setPen(QPen(c));
    box->setMedianPen(QPen(c, 2));
    box->setName(QString::fromStdString(experiment::conditionLabel(conds[k])));
    double w = 0;
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      const auto it = actions.find({static_cast<int>(tasks[t]), static_cast<int>(conds[k])});
      if (it == actions.end()) continue;
      const auto& v = it->second;
      const double key =
          barKey(static_cast<int>(t), static_cast<int>(k), static_cast<int>(conds.size()), &w);
      box->addData(key, quantile(v, 0), quantile(v, 0.25), quantile(v, 0.5), quantile(v, 0.75),
                   quantile(v, 1));
      lo = std::min(lo, quantile(v, 0));
      hi = std::max(hi, quantile(v, 1));
    }
    box->setWidth(0.8 * w);
  }
  taskTicks(plot.xAxis, tasks);
  plot.yAxis->setScaleType(QCPAxis::stLogarithmic);
  plot.yAxis->setTicker(QSharedPointer<QCPAxisTickerLog>::create());
  plot.yAxis->setRange(std::max(1.0, lo / 1.5), hi * 1.5);
  plot.yAxis->setLabel("elementary actions per successful episode");
  return save(plot, base, 900, 380, error);
}

namespace {

/// (a) the onboard frame, in pixel coordinates.
void drawFrame(QCustomPlot& plot, QCPAxisRect* view, const experiment::EpisodeTrace& tr) {
  QImage rgb(tr.rgb.data(), tr.rgbWidth, tr.rgbHeight, 3 * tr.rgbWidth, QImage::Format_RGB888);
  auto* px = new QCPItemPixmap(&plot);
  px->setClipAxisRect(view);
  for (auto* p : {px->topLeft, px->bottomRight})
    p->setAxes(view->axis(QCPAxis::atBottom), view->axis(QCPAxis::atLeft));
  px->setPixmap(QPixmap::fromImage(rgb.copy()));
  px->setScaled(true, Qt::KeepAspectRatio);
  px->topLeft->setCoords(0, 0);
  px->bottomRight->setCoords(tr.rgbWidth, tr.rgbHeight);
  view->axis(QCPAxis::atBottom)->setRange(0, tr.rgbWidth);
  view->axis(QCPAxis::atLeft)->setRange(0, tr.rgbHeight);
  view->axis(QCPAxis::atLeft)->setRangeReversed(true);
  // No frame: the panel is taller than the square image, whose aspect is kept.
  for (auto* a : view->axes()) {
    a->setVisible(false);
    a->grid()->setVisible(false);
  }
}

struct MapExtent {
  double x0, z0, x1, z1;  ///< metres: the plan, or the paths with a metre around
};

/// (b) the plan in world metres, z down as in the plan view, with both paths and the targets.
MapExtent drawMap(QCustomPlot& plot, QCPAxisRect* mapRect, const experiment::EpisodeTrace& tr) {
  QCPAxis* mx = mapRect->axis(QCPAxis::atBottom);
  QCPAxis* mz = mapRect->axis(QCPAxis::atLeft);
  if (!tr.plan.empty()) {
    QImage plan(tr.plan.data(), tr.planWidth, tr.planHeight, tr.planWidth,
                QImage::Format_Grayscale8);
    auto* pm = new QCPItemPixmap(&plot);
    pm->setClipAxisRect(mapRect);
    for (auto* p : {pm->topLeft, pm->bottomRight}) p->setAxes(mx, mz);
    pm->setPixmap(QPixmap::fromImage(plan.copy()));
    pm->setScaled(true, Qt::IgnoreAspectRatio);
    pm->topLeft->setCoords(tr.planOriginX, tr.planOriginZ);
    pm->bottomRight->setCoords(tr.planOriginX + tr.planWidth * tr.planCellSize,
                               tr.planOriginZ + tr.planHeight * tr.planCellSize);
  }
  auto path = [&](const std::vector<Pose2>& poses, Qt::PenStyle style, const QColor& c,
                  const QString& name) {
    auto* curve = new QCPCurve(mx, mz);
    QVector<double> t, x, z;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      t << static_cast<double>(i);
      x << poses[i].x();
      z << poses[i].z();
    }
    curve->setData(t, x, z, true);
    curve->setPen(QPen(c, 1.5, style));
    curve->setName(name);
  };
  path(tr.trueWorld, Qt::SolidLine, QColor(20, 20, 20), "true");
  path(tr.estWorld, Qt::DashLine, QColor(31, 119, 180), "estimate");
  auto* targets = new QCPCurve(mx, mz);
  for (std::size_t i = 0; i < tr.targets.size(); ++i)
    targets->addData(static_cast<double>(i), tr.targets[i].x, tr.targets[i].z);
  targets->setLineStyle(QCPCurve::lsNone);
  targets->setScatterStyle(QCPScatterStyle(QCPScatterStyle::ssStar, QColor(214, 39, 40), 10));
  double x0 = tr.planOriginX, z0 = tr.planOriginZ;
  double x1 = x0 + tr.planWidth * tr.planCellSize, z1 = z0 + tr.planHeight * tr.planCellSize;
  if (tr.plan.empty()) {
    x0 = z0 = 1e9;
    x1 = z1 = -1e9;
    for (const auto* v : {&tr.trueWorld, &tr.estWorld})
      for (const Pose2& p : *v) {
        x0 = std::min(x0, p.x() - 1);
        x1 = std::max(x1, p.x() + 1);
        z0 = std::min(z0, p.z() - 1);
        z1 = std::max(z1, p.z() + 1);
      }
  }
  mx->setRange(x0, x1);
  mz->setRange(z0, z1);
  mz->setRangeReversed(true);
  mx->setLabel("x [m]");
  mz->setLabel("z [m]");
  return {x0, z0, x1, z1};
}

/// (c), (d) one error series over the steps.
void drawSeries(QCustomPlot& plot, QCPAxisRect* r, const std::vector<double>& v,
                const QString& label) {
  auto* g = plot.addGraph(r->axis(QCPAxis::atBottom), r->axis(QCPAxis::atLeft));
  QVector<double> k, y;
  double top = 1e-3;
  for (std::size_t i = 0; i < v.size(); ++i) {
    k << static_cast<double>(i);
    y << v[i];
    top = std::max(top, std::abs(v[i]));
  }
  g->setData(k, y, true);
  g->setPen(QPen(QColor(31, 119, 180), 1.2));
  r->axis(QCPAxis::atBottom)->setRange(0, std::max<std::size_t>(1, v.size() - 1));
  r->axis(QCPAxis::atBottom)->setLabel("elementary step");
  r->axis(QCPAxis::atLeft)->setLabel(label);
  const bool signedData = std::any_of(v.begin(), v.end(), [](double d) { return d < 0; });
  r->axis(QCPAxis::atLeft)->setRange(signedData ? -1.1 * top : 0, 1.1 * top);
}

}  // namespace

bool saveEpisodeFigure(const experiment::EpisodeTrace& tr, const QString& base, QString* error,
                       EpisodeFigureLayout* layout) {
  if (tr.trueWorld.empty() || tr.rgb.empty()) return nothing(error, "empty trace");
  QCustomPlot plot;
  plot.setAutoAddPlottableToLegend(false);
  plot.plotLayout()->clear();
  plot.plotLayout()->addElement(1, 0, new QCPAxisRect(&plot));
  QCPAxisRect* view = static_cast<QCPAxisRect*>(plot.plotLayout()->element(1, 0));
  auto* tv = new QCPTextElement(&plot, "(a) onboard view", QFont("sans", 10, QFont::Bold));
  plot.plotLayout()->addElement(0, 0, tv);
  QCPAxisRect* mapRect = panel(plot, 1, "(b) map + path");
  QCPAxisRect* posRect = panel(plot, 2, "(c) position drift");
  QCPAxisRect* yawRect = panel(plot, 3, "(d) heading error");

  drawFrame(plot, view, tr);

  const MapExtent e = drawMap(plot, mapRect, tr);
  const double x0 = e.x0, z0 = e.z0, x1 = e.x1, z1 = e.z1;
  QCPAxis* mx = mapRect->axis(QCPAxis::atBottom);
  QCPAxis* mz = mapRect->axis(QCPAxis::atLeft);

  drawSeries(plot, posRect, tr.posError, "position error [m]");
  drawSeries(plot, yawRect, tr.yawErrorDeg, "heading error [deg]");
  // The map column as wide as the home's shape asks at the panel's height (so the plan fills
  // it), then metres the same both ways: the range still too short for the panel is widened.
  const int height = 360;
  const double unit = 300;  // pixels of each other column
  plot.plotLayout()->setColumnStretchFactors({0.8 * unit, 1.6 * unit, unit, unit});
  // An offscreen plot gets no resize events: lay it out at the figure's size by hand (the PNG
  // and PDF writers do the same), or the panel sizes read here are stale.
  auto layOut = [&](int w) {
    plot.resize(w, height);
    plot.setViewport(QRect(0, 0, w, height));
    plot.replot();
  };
  layOut(static_cast<int>(4.4 * unit));
  const int margins = mapRect->outerRect().width() - mapRect->width();
  const double aspect = (x1 - x0) / std::max(1e-9, z1 - z0);
  const int mapWidth = std::clamp(static_cast<int>(std::lround(mapRect->height() * aspect)),
                                  kMinMapPanelWidth, kMaxMapPanelWidth);
  const int width = static_cast<int>(2.8 * unit) + mapWidth + margins;
  plot.plotLayout()->setColumnStretchFactors({0.8 * unit, double(mapWidth + margins), unit, unit});
  layOut(width);
  const double mpp = std::max((x1 - x0) / std::max(1, mapRect->width()),
                              (z1 - z0) / std::max(1, mapRect->height()));
  mx->setRange(0.5 * (x0 + x1), mpp * mapRect->width(), Qt::AlignCenter);
  mz->setRange(0.5 * (z0 + z1), mpp * mapRect->height(), Qt::AlignCenter);
  if (layout) {
    layout->width = width;
    layout->height = height;
    layout->mapWidthPx = mapRect->width();
    layout->mapHeightPx = mapRect->height();
    layout->mapX0 = mx->range().lower;
    layout->mapX1 = mx->range().upper;
    layout->mapZ0 = mz->range().lower;
    layout->mapZ1 = mz->range().upper;
  }
  return save(plot, base, width, height, error);
}

}  // namespace toponav::widgets
