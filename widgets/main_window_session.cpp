// The window's session side: the File menu (open, save, save as, recent, drag and drop), the
// title with its modified mark, and the timeline's view of the history.
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QSettings>
#include <QStatusBar>
#include <QUrl>

#include "core/session/session.h"
#include "widgets/drift_plots.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"
#include "widgets/timeline_bar.h"
#include "widgets/tuning_panel.h"

namespace toponav::widgets {

namespace {
constexpr int kRecentMax = 8;

QString droppedSession(const QMimeData* m) {
  if (!m || !m->hasUrls()) return {};
  for (const QUrl& u : m->urls())
    if (u.isLocalFile() &&
        (u.toLocalFile().endsWith(QLatin1String(".json"), Qt::CaseInsensitive) ||
         u.toLocalFile().endsWith(QLatin1String(".sqlite"), Qt::CaseInsensitive)))
      return u.toLocalFile();
  return {};
}

/// A scene or checkpoint path of the session at `file`, absolute (names stay names): the panel
/// shows and sends paths that do not depend on the session's directory.
QString absoluteIn(const QString& file, const std::string& value, bool pathLike) {
  if (!pathLike) return QString::fromStdString(value);
  return QFileInfo(QString::fromStdString(session::resolveSessionPath(file.toStdString(), value)))
      .absoluteFilePath();
}
}  // namespace

void MainWindow::buildFileMenu() {
  auto* m = menuBar()->addMenu(tr("&File"));
  m->addAction(tr("&Open session…"), QKeySequence::Open, this, &MainWindow::chooseSession);
  recentMenu_ = m->addMenu(tr("Open &recent"));
  m->addAction(tr("&Save session"), QKeySequence::Save, this, [this] { saveSession(); });
  m->addAction(tr("Save session &as…"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_S), this,
               [this] { saveSessionAs(); });
  m->addSeparator();
  buildRecordAction(m);
  buildExportMenu(m);
  m->addSeparator();
  m->addAction(tr("&Quit"), QKeySequence(Qt::CTRL | Qt::Key_Q), this, &QWidget::close);
}

void MainWindow::chooseSession() {
  const QString dir = sessionFile_.isEmpty() ? QString() : QFileInfo(sessionFile_).absolutePath();
  const QString f =
      QFileDialog::getOpenFileName(this, tr("Open a session or a recording"), dir,
                                   tr("Sessions and recordings (*.json *.sqlite);;All files (*)"));
  if (!f.isEmpty()) openSession(f);
}

void MainWindow::openSession(const QString& path) {
  if (!confirmLeaveSession()) return;
  const QString file = QFileInfo(path).absoluteFilePath();
  statusBar()->showMessage(tr("Opening %1 ...").arg(file));
  emit openSessionRequested(file);
}

void MainWindow::openRecent(const QString& path) {
  if (!QFileInfo::exists(path)) {
    recent_.removeAll(path);
    storeRecent();
    showError(tr("%1 no longer exists: removed from the recent sessions").arg(path));
    return;
  }
  openSession(path);
}

bool MainWindow::confirmLeaveSession() {
  if (!isWindowModified()) return true;
  UnsavedChoice choice = UnsavedChoice::Discard;
  if (askUnsaved_) {
    choice = askUnsaved_();
  } else if (QGuiApplication::platformName() != QLatin1String("offscreen")) {
    const auto b = QMessageBox::question(
        this, tr("toponav"), tr("The session has unsaved changes. Save them?"),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
    choice = b == QMessageBox::Save      ? UnsavedChoice::Save
             : b == QMessageBox::Discard ? UnsavedChoice::Discard
                                         : UnsavedChoice::Cancel;
  }
  if (choice == UnsavedChoice::Save) return saveSession();  // a failed or cancelled save stays
  return choice == UnsavedChoice::Discard;
}

bool MainWindow::saveSession() {
  return sessionFile_.isEmpty() ? saveSessionAs() : writeSession(sessionFile_);
}

bool MainWindow::saveSessionAs(const QString& path) {
  QString f = path;
  if (f.isEmpty()) {
    f = QFileDialog::getSaveFileName(this, tr("Save the session"), sessionFile_,
                                     tr("Sessions (*.json)"));
    if (f.isEmpty()) return false;
    if (QFileInfo(f).suffix().isEmpty()) f += QStringLiteral(".json");
  }
  return writeSession(f);
}

bool MainWindow::writeSession(const QString& path) {
  if (!last_ || !last_->session) {
    showError(tr("Nothing to save yet: no episode is running"));
    return false;
  }
  const QString file = QFileInfo(path).absoluteFilePath();
  // The worker rebases its copy the same way (setSessionFile): both stay equal.
  const session::Session s =
      session::rebaseSession(*last_->session, last_->sessionFile.toStdString(), file.toStdString());
  try {
    session::saveSession(s, file.toStdString());  // atomic: a failure keeps the old file
  } catch (const std::exception& ex) {
    showError(tr("Cannot save the session: %1").arg(QString::fromUtf8(ex.what())));
    return false;
  }
  sessionFile_ = file;
  sessionName_ = QString::fromStdString(s.name);
  cleanJson_ = session::sessionToJson(s).dump();
  compared_.reset();
  setWindowModified(false);
  updateTitle();
  addRecent(file);
  emit sessionFileRequested(file);
  statusBar()->showMessage(tr("Saved %1").arg(file));
  return true;
}

void MainWindow::adoptOpenedSession(const FrameSnapshot& s) {
  const session::Session& ss = *s.session;
  sessionFile_ = s.sessionFile;
  sessionName_ = QString::fromStdString(ss.name);
  EpisodeSettings e = s.settings;
  e.policy = absoluteIn(sessionFile_, ss.policy, session::isCheckpoint(ss.policy)).toStdString();
  tuning_->setSettings(e);
  loadedScene_ = absoluteIn(sessionFile_, ss.sim.scene, session::isScenePath(ss.sim.scene));
  loadedSize_ = ss.sim.render.width;
  tuning_->setScene(loadedScene_);
  tuning_->setImageSize(loadedSize_);
  tuning_->setSeed(ss.seed + 1);
  cleanJson_ = session::sessionToJson(ss).dump();
  compared_ = s.session;
  setWindowModified(false);
  updateTitle();
  addRecent(sessionFile_);
  statusBar()->showMessage(tr("Opened %1").arg(sessionFile_));
}

void MainWindow::updateModified(const FrameSnapshot& s) {
  // A snapshot from before the worker took a new file still has the old paths: skip it.
  if (!s.session || s.sessionFile != sessionFile_ || s.session == compared_) return;
  compared_ = s.session;
  const std::string json = session::sessionToJson(*s.session).dump();
  if (!cleanJson_) cleanJson_ = json;  // the first episode of a window is its clean state
  setWindowModified(json != *cleanJson_);
}

void MainWindow::updateTitle() {
  QString name = sessionName_;
  if (name.isEmpty())
    name = sessionFile_.isEmpty() ? tr("untitled") : QFileInfo(sessionFile_).completeBaseName();
  const QString rec = recording_.isEmpty()
                          ? QString()
                          : tr(" ● recording %1").arg(QFileInfo(recording_).fileName());
  setWindowTitle(tr("%1[*]%2 — toponav workbench").arg(name, rec));
}

void MainWindow::addRecent(const QString& file) {
  if (file.isEmpty()) return;
  recent_.removeAll(file);
  recent_.prepend(file);
  while (recent_.size() > kRecentMax) recent_.removeLast();
  storeRecent();
}

void MainWindow::storeRecent() {
  if (prefs_ == Preferences::Remember) QSettings().setValue("session/recent", recent_);
  rebuildRecentMenu();
}

void MainWindow::rebuildRecentMenu() {
  recentMenu_->clear();
  for (const QString& f : recent_)
    recentMenu_->addAction(QFileInfo(f).fileName(), this, [this, f] { openRecent(f); })
        ->setToolTip(f);
  recentMenu_->setToolTipsVisible(true);
  recentMenu_->setEnabled(!recent_.isEmpty());
}

void MainWindow::dragEnterEvent(QDragEnterEvent* e) {
  if (!droppedSession(e->mimeData()).isEmpty()) e->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* e) {
  const QString f = droppedSession(e->mimeData());
  if (f.isEmpty()) return;
  e->acceptProposedAction();
  openSession(f);
}

void MainWindow::showHistoryStep(int step) {
  const bool live = step >= timeline_->lastStep();
  map_->setViewStep(live ? -1 : step);
  plots_->setCursorStep(step);
}

}  // namespace toponav::widgets
