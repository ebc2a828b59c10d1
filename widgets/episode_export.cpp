#include "widgets/episode_export.h"

#include <qcustomplot.h>

#include <QDir>
#include <QFileInfo>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSaveFile>
#include <QTextStream>
#include <QWidget>
#include <cmath>
#include <cstring>
#include <utility>

#include "widgets/drift_plots.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"
#include "widgets/onboard_view.h"
#include "widgets/report_figures.h"
#include "widgets/tuning_panel.h"

namespace toponav::widgets {

namespace {

const char* const kRowNames[DriftPlots::kRows] = {"position", "heading", "matches", "consistency"};

bool fail(QString* error, const QString& message) {
  if (error) *error = message;
  return false;
}

bool isPdf(const QString& path) { return path.endsWith(".pdf", Qt::CaseInsensitive); }

bool checkSuffix(const QString& path, QString* error) {
  if (isPdf(path) || path.endsWith(".png", Qt::CaseInsensitive)) return true;
  return fail(error, path + ": expected a .png or .pdf file name");
}

/// A PDF page of `size` points (1 px = 1 pt) with no margins, painted by `paint`.
template <class Paint>
bool writePdf(const QString& path, QSize size, Paint&& paint, QString* error) {
  QPdfWriter pdf(path);
  pdf.setResolution(72);
  pdf.setPageSize(QPageSize(QSizeF(size), QPageSize::Point));
  pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
  QPainter p;
  if (!p.begin(&pdf)) return fail(error, path + ": cannot write");
  paint(p);
  p.end();
  return QFileInfo(path).size() > 0 || fail(error, path + ": cannot write");
}

QString real(double v, int digits) {
  return std::isfinite(v) ? QString::number(v, 'f', digits) : QString();
}

}  // namespace

void EpisodeHistory::add(const FrameSnapshot& s) {
  if (s.episode != episode_) {
    episode_ = s.episode;
    steps_.clear();
  }
  for (const StepSample& m : s.samples)
    if (steps_.empty() || m.step > steps_.back().step) steps_.push_back(m);
}

QString episodeCsv(const std::vector<StepSample>& steps) {
  QString out;
  QTextStream t(&out);
  t << "step,action,true_x,true_z,true_yaw_deg,est_x,est_z,est_yaw_deg,pos_error_m,"
       "yaw_error_deg,sigma_pos_m,sigma_yaw_deg,matches,measured,accepted,recovered,nees,nis,"
       "bumped\n";
  for (const StepSample& m : steps)
    t << m.step << ',' << QChar(m.action) << ',' << real(m.trueWorld.x(), 4) << ','
      << real(m.trueWorld.z(), 4) << ',' << real(rad2deg(m.trueWorld.yaw()), 3) << ','
      << real(m.estWorld.x(), 4) << ',' << real(m.estWorld.z(), 4) << ','
      << real(rad2deg(m.estWorld.yaw()), 3) << ',' << real(m.posError, 4) << ','
      << real(m.yawErrorDeg, 3) << ',' << real(m.sigmaPos, 4) << ',' << real(m.sigmaYawDeg, 3)
      << ',' << m.matches << ',' << int(m.measured) << ',' << int(m.accepted) << ','
      << int(m.recovered) << ',' << real(m.nees, 4) << ',' << real(m.nis, 4) << ',' << int(m.bumped)
      << '\n';
  return out;
}

experiment::EpisodeTrace traceOf(const FrameSnapshot& s, const std::vector<StepSample>& steps) {
  experiment::EpisodeTrace tr;
  tr.title = QStringLiteral("%1, seed %2, %3")
                 .arg(s.scene)
                 .arg(s.seed)
                 .arg(QString::fromStdString(s.settings.condition))
                 .toStdString();
  if (!s.rgb.isNull()) {
    const QImage rgb = s.rgb.convertToFormat(QImage::Format_RGB888);
    tr.rgbWidth = rgb.width();
    tr.rgbHeight = rgb.height();
    tr.rgb.resize(std::size_t(3) * rgb.width() * rgb.height());
    for (int y = 0; y < rgb.height(); ++y)  // QImage rows are padded to 4 bytes
      std::memcpy(tr.rgb.data() + std::size_t(3) * rgb.width() * y, rgb.constScanLine(y),
                  std::size_t(3) * rgb.width());
  }
  if (s.plan && !s.plan->occupancy.isNull()) {
    const QImage g = s.plan->occupancy.convertToFormat(QImage::Format_Grayscale8);
    tr.planWidth = g.width();
    tr.planHeight = g.height();
    tr.plan.resize(std::size_t(g.width()) * g.height());
    for (int y = 0; y < g.height(); ++y)
      std::memcpy(tr.plan.data() + std::size_t(g.width()) * y, g.constScanLine(y), g.width());
    tr.planOriginX = s.plan->originX;
    tr.planOriginZ = s.plan->originZ;
    tr.planCellSize = s.plan->cellSize;
  }
  for (const StepSample& m : steps) {
    tr.trueWorld.push_back(m.trueWorld);
    tr.estWorld.push_back(m.estWorld);
    tr.posError.push_back(m.posError);
    tr.yawErrorDeg.push_back(m.yawErrorDeg);
  }
  for (const TargetTruth& t : s.targets) tr.targets.push_back({t.x, t.z});
  tr.record.success = s.success;
  tr.record.genuine = s.genuine;
  tr.record.actions = s.step;
  return tr;
}

bool saveEpisodeCsv(const std::vector<StepSample>& steps, const QString& path, QString* error) {
  QSaveFile f(path);  // a failed write keeps the previous file
  if (f.open(QIODevice::WriteOnly | QIODevice::Text) && f.write(episodeCsv(steps).toUtf8()) >= 0 &&
      f.commit())
    return true;
  return fail(error, path + ": cannot write");
}

bool saveImage(const QImage& image, const QString& path, QString* error) {
  if (!checkSuffix(path, error)) return false;
  if (image.isNull()) return fail(error, path + ": nothing to draw yet");
  if (!isPdf(path)) return image.save(path, "PNG") || fail(error, path + ": cannot write");
  return writePdf(
      path, image.size(), [&](QPainter& p) { p.drawImage(QPoint(0, 0), image); }, error);
}

bool saveWidget(QWidget& widget, const QString& path, QString* error) {
  if (!checkSuffix(path, error)) return false;
  if (!isPdf(path)) return widget.grab().save(path, "PNG") || fail(error, path + ": cannot write");
  return writePdf(
      path, widget.size(), [&](QPainter& p) { widget.render(&p); }, error);
}

bool saveMap(const MapView& map, const QString& path, QString* error) {
  if (!checkSuffix(path, error)) return false;
  const QSize size = map.exportSize(map.width());
  auto paint = [&](QPainter& p) { map.paintExport(p, size); };
  if (isPdf(path)) return writePdf(path, size, paint, error);
  QImage image(size, QImage::Format_RGB32);
  {
    QPainter p(&image);
    paint(p);
  }
  return saveImage(image, path, error);
}

bool savePlot(QCustomPlot& plot, const QString& path, QString* error) {
  if (!checkSuffix(path, error)) return false;
  const bool ok = isPdf(path) ? plot.savePdf(path, plot.width(), plot.height())
                              : plot.savePng(path, plot.width(), plot.height());
  return ok || fail(error, path + ": cannot write");
}

QStringList exportFileNames() {
  QStringList names{"onboard.png", "onboard.pdf", "map.png",    "map.pdf",
                    "summary.png", "summary.pdf", "tuning.png", "tuning.pdf"};
  for (const char* row : kRowNames)
    names << QStringLiteral("drift_%1.png").arg(row) << QStringLiteral("drift_%1.pdf").arg(row);
  names << "episode.png"
        << "episode.pdf"
        << "episode.csv";
  return names;
}

bool exportAll(MainWindow& w, const QString& dir, QStringList* written, QString* error) {
  const SnapshotPtr s = w.lastSnapshot();
  if (!s || w.history().steps().empty()) return fail(error, "nothing to export: no episode yet");
  if (!QDir().mkpath(dir)) return fail(error, dir + ": cannot create the folder");
  const QDir d(dir);
  auto done = [&](const QString& name) {
    if (written) *written << d.filePath(name);
    return true;
  };
  const QImage frame = w.onboardView()->frame();
  for (const char* ext : {"png", "pdf"}) {
    const QString onboard = d.filePath(QStringLiteral("onboard.%1").arg(ext));
    if (!saveImage(frame, onboard, error)) return false;
    done(QFileInfo(onboard).fileName());
    const QString map = d.filePath(QStringLiteral("map.%1").arg(ext));
    if (!saveMap(*w.mapView(), map, error)) return false;
    done(QFileInfo(map).fileName());
    // The text docks as shown: the episode summary and the tuning in effect.
    for (const auto& [name, widget] : {std::pair<const char*, QWidget*>{"summary", w.summaryView()},
                                       {"tuning", w.tuningPanel()}}) {
      const QString f = d.filePath(QStringLiteral("%1.%2").arg(name, ext));
      if (!saveWidget(*widget, f, error)) return false;
      done(QFileInfo(f).fileName());
    }
  }
  for (int r = 0; r < DriftPlots::kRows; ++r)
    for (const char* ext : {"png", "pdf"}) {
      const QString name = QStringLiteral("drift_%1.%2").arg(kRowNames[r], ext);
      if (!savePlot(*w.driftPlots()->plot(DriftPlots::Row(r)), d.filePath(name), error))
        return false;
      done(name);
    }
  QString figError;
  if (!saveEpisodeFigure(traceOf(*s, w.history().steps()), d.filePath("episode"), &figError))
    return fail(error, d.filePath("episode") + ": " + figError);
  done("episode.png");
  done("episode.pdf");
  return saveEpisodeCsv(w.history().steps(), d.filePath("episode.csv"), error) &&
         done("episode.csv");
}

}  // namespace toponav::widgets
