// What MainWindow keeps of a run: Record (the live run into a SQLite recording, in the worker),
// Export (every dock as PNG or PDF, the episode as CSV and as the paper's single-episode figure,
// or all of them into one folder: widgets/episode_export) and Pin as A (compare two runs).
#include <qcustomplot.h>

#include <QFileDialog>
#include <QFileInfo>
#include <QMenu>
#include <QStatusBar>
#include <QToolBar>

#include "widgets/drift_plots.h"
#include "widgets/evaluate_dock.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"
#include "widgets/onboard_view.h"
#include "widgets/report_figures.h"
#include "widgets/timeline_bar.h"
#include "widgets/tuning_panel.h"

namespace toponav::widgets {

bool MainWindow::pinAsA() {
  if (!last_ || history_.steps().empty()) {
    showError(tr("Pin as A: no episode yet"));
    return false;
  }
  auto run = std::make_shared<PinnedRun>();
  run->steps = history_.steps();
  run->name = tr("%1, seed %2, %3 steps")
                  .arg(QString::fromStdString(last_->settings.condition))
                  .arg(last_->seed)
                  .arg(run->steps.back().step);
  pinned_ = run;
  map_->setPinned(pinned_);
  plots_->setPinned(pinned_);
  timeline_->setPinnedLength(run->steps.back().step);
  statusBar()->showMessage(tr("Pinned as A: %1").arg(run->name));
  return true;
}

void MainWindow::clearPinned() {
  pinned_.reset();
  map_->setPinned(nullptr);
  plots_->setPinned(nullptr);
  timeline_->setPinnedLength(-1);
}

void MainWindow::connectEvaluateDock() {
  // Evaluate runs the shown episode's setting with the panel's tuning.
  evaluate_->setSettingSource([this] {
    if (last_ && last_->session)
      evaluate_->setSetting(*last_->session, last_->sessionFile, tuning_->tuning());
  });
  connect(evaluate_, &EvaluateDock::failed, this, &MainWindow::showError);
  connect(evaluate_, &EvaluateDock::saveRequested, this, [this] {
    QString f = QFileDialog::getSaveFileName(this, tr("Save the evaluation"), QString(),
                                             tr("Session and table (*.json)"));
    if (f.isEmpty()) return;
    if (f.endsWith(".json")) f.chop(5);
    QString error;
    if (evaluate_->save(f, &error))
      statusBar()->showMessage(tr("Saved %1.json and %1.md").arg(f), 5000);
    else
      showError(tr("Save the evaluation: %1").arg(error));
  });
}

void MainWindow::buildRecordAction(QMenu* file) {
  recordAction_ = file->addAction(tr("&Record"), QKeySequence(Qt::CTRL | Qt::Key_R), this, [this] {
    // The check mark follows the worker (showRecording), not the click.
    recordAction_->setChecked(!recording_.isEmpty());
    if (recording_.isEmpty())
      startRecording();
    else
      stopRecording();
  });
  recordAction_->setCheckable(true);
  recordAction_->setToolTip(tr("Record the current episode from its start (Ctrl+R)"));
  if (auto* bar = findChild<QToolBar*>("episodeToolBar")) bar->addAction(recordAction_);
}

void MainWindow::startRecording(const QString& path) {
  if (!last_) {
    showError(tr("Record: load a scene or open a session first"));
    return;
  }
  QString file = path;
  if (file.isEmpty())
    file = QFileDialog::getSaveFileName(this, tr("Record into"), QString(),
                                        tr("Recordings (*.sqlite)"));
  if (!file.isEmpty()) emit recordRequested(file);
}

void MainWindow::showRecording(const QString& path) {
  const bool stopped = path.isEmpty() && !recording_.isEmpty();
  if (stopped) statusBar()->showMessage(tr("Recorded %1").arg(recording_));
  recording_ = path;
  if (recordAction_) recordAction_->setChecked(!path.isEmpty());
  if (!path.isEmpty()) statusBar()->showMessage(tr("Recording into %1").arg(path));
  updateTitle();
  emit recordingChanged(path);
}

void MainWindow::buildExportMenu(QMenu* file) {
  QMenu* m = file->addMenu(tr("&Export"));
  m->addAction(tr("&All to folder…"), QKeySequence(Qt::CTRL | Qt::Key_E), this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Export into folder"));
    if (!dir.isEmpty()) exportAllTo(dir);
  });
  m->addSeparator();
  // Each item: its name and how it writes the chosen file (PNG or PDF by the suffix).
  using Write = std::function<bool(const QString&, QString*)>;
  auto item = [&](const QString& what, const QString& filter, Write write) {
    m->addAction(what + tr("…"), this,
                 [this, what, filter, write] { exportOne(what, filter, write); });
  };
  const QString image = tr("PNG image (*.png);;PDF (*.pdf)");
  item(tr("Onboard view"), image,
       [this](const QString& f, QString* e) { return saveImage(onboard_->frame(), f, e); });
  item(tr("Map"), image, [this](const QString& f, QString* e) { return saveMap(*map_, f, e); });
  const std::pair<QString, DriftPlots::Row> rows[] = {
      {tr("Position drift"), DriftPlots::PositionRow},
      {tr("Heading error"), DriftPlots::HeadingRow},
      {tr("Matches"), DriftPlots::MatchesRow},
      {tr("Consistency"), DriftPlots::ConsistencyRow}};
  for (const auto& [what, row] : rows)
    item(what, image, [this, row = row](const QString& f, QString* e) {
      return savePlot(*plots_->plot(row), f, e);
    });
  item(tr("Episode figure"), image, [this](const QString& f, QString* e) {
    // The figure writer always makes both files from one base name.
    const QFileInfo fi(f);
    return saveEpisodeFigure(traceOf(*last_, history_.steps()),
                             fi.absolutePath() + "/" + fi.completeBaseName(), e);
  });
  item(tr("Episode CSV"), tr("CSV (*.csv)"),
       [this](const QString& f, QString* e) { return saveEpisodeCsv(history_.steps(), f, e); });
}

bool MainWindow::exportAllTo(const QString& dir) {
  QStringList written;
  QString error;
  if (!exportAll(*this, dir, &written, &error)) {
    showError(tr("Export: %1").arg(error));
    return false;
  }
  statusBar()->showMessage(tr("exported %1 files into %2").arg(written.size()).arg(dir));
  return true;
}

void MainWindow::exportOne(const QString& what, const QString& filter,
                           const std::function<bool(const QString&, QString*)>& write) {
  if (!last_ || history_.steps().empty()) {
    showError(tr("Export: nothing to export: no episode yet"));
    return;
  }
  const QString path =
      QFileDialog::getSaveFileName(this, tr("Export %1").arg(what), QString(), filter);
  if (path.isEmpty()) return;
  QString error;
  if (write(path, &error))
    statusBar()->showMessage(tr("exported %1").arg(path));
  else
    showError(tr("Export: %1").arg(error));
}

}  // namespace toponav::widgets
