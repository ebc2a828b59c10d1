#include "widgets/main_window.h"

#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPixmap>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>

#include "core/common/log.h"
#include "core/common/paths.h"
#include "core/common/version.h"
#include "widgets/drift_plots.h"
#include "widgets/episode_summary.h"
#include "widgets/evaluate_dock.h"
#include "widgets/map_view.h"
#include "widgets/onboard_view.h"
#include "widgets/timeline_bar.h"
#include "widgets/tune_dialog.h"
#include "widgets/tuning_panel.h"

namespace toponav::widgets {

namespace {
QDockWidget* dock(QMainWindow* w, const QString& title, const char* name, QWidget* content) {
  auto* d = new QDockWidget(title, w);
  d->setObjectName(QString::fromLatin1(name));
  d->setWidget(content);
  return d;
}

}  // namespace

MainWindow::MainWindow(QWidget* parent, Preferences prefs) : QMainWindow(parent), prefs_(prefs) {
  qRegisterMetaType<SnapshotPtr>("toponav::widgets::SnapshotPtr");
  qRegisterMetaType<EpisodeSettings>("toponav::widgets::EpisodeSettings");
  qRegisterMetaType<Tuning>("toponav::widgets::Tuning");
  resize(1440, 900);
  setDockNestingEnabled(true);
  // Docks only; the central area stays empty.
  auto* centre = new QWidget(this);
  centre->setMaximumSize(0, 0);
  setCentralWidget(centre);

  const std::vector<QWidget*> viewItems = buildDocks();
  startWorker();
  buildToolBar();
  buildFileMenu();
  buildViewAndHelpMenus(viewItems);
  buildStatusBar();
  if (prefs_ == Preferences::Remember) loadPreferences();
  rebuildRecentMenu();
  updateTitle();
}

/// The docks and the timeline bar, laid out; returned in View-menu order.
std::vector<QWidget*> MainWindow::buildDocks() {
  onboard_ = new OnboardView(this);
  summary_ = new QLabel(tr("No episode"), this);
  summary_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  summary_->setMargin(8);
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  map_ = new MapView(this);
  plots_ = new DriftPlots(this);
  connect(plots_, &DriftPlots::cursorMoved, map_, &MapView::setCursorStep);

  QDockWidget* viewDock = dock(this, tr("Onboard view"), "onboardDock", onboard_);
  QDockWidget* summaryDock = dock(this, tr("Episode"), "episodeDock", summary_);
  QDockWidget* mapDock = dock(this, tr("Top-down map"), "mapDock", map_);
  tuning_ = new TuningPanel(this);
  QDockWidget* plotDock = dock(this, tr("Drift"), "driftDock", plots_);
  QDockWidget* tuningDock = dock(this, tr("Tuning"), "tuningDock", tuning_);
  addDockWidget(Qt::LeftDockWidgetArea, viewDock);
  splitDockWidget(viewDock, summaryDock, Qt::Vertical);
  addDockWidget(Qt::RightDockWidgetArea, mapDock);
  splitDockWidget(mapDock, plotDock, Qt::Horizontal);
  splitDockWidget(plotDock, tuningDock, Qt::Horizontal);
  resizeDocks({viewDock, mapDock, plotDock, tuningDock}, {320, 440, 370, 370}, Qt::Horizontal);
  resizeDocks({viewDock, summaryDock}, {380, 420}, Qt::Vertical);
  evaluate_ = new EvaluateDock(this);
  QDockWidget* evaluateDock = dock(this, tr("Evaluate"), "evaluateDock", evaluate_);
  tabifyDockWidget(summaryDock, evaluateDock);
  summaryDock->raise();
  connectEvaluateDock();
  timeline_ = new TimelineBar(this);
  // A bottom bar, not a dock: it keeps its own height while the docks share the rest.
  auto* timelineBar = new QToolBar(tr("Timeline"), this);
  timelineBar->setObjectName("timelineToolBar");
  timelineBar->setMovable(false);
  timelineBar->addWidget(timeline_);
  addToolBar(Qt::BottomToolBarArea, timelineBar);
  connect(timeline_, &TimelineBar::stepChosen, this, &MainWindow::showHistoryStep);
  connect(timeline_, &TimelineBar::branchRequested, this, &MainWindow::branchAt);
  setAcceptDrops(true);
  return {viewDock, summaryDock, evaluateDock, mapDock, plotDock, tuningDock, timelineBar};
}

/// The simulation worker on its thread, wired to the window's requests.
void MainWindow::startWorker() {
  worker_ = new SimWorker;
  worker_->moveToThread(&thread_);
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(this, &MainWindow::settingsRequested, worker_, &SimWorker::setSettings);
  connect(this, &MainWindow::tuningRequested, worker_, &SimWorker::setTuning);
  connect(tuning_, &TuningPanel::tuningChanged, this, &MainWindow::tuningRequested);
  connect(this, &MainWindow::loadRequested, worker_, &SimWorker::load);
  connect(this, &MainWindow::resetRequested, worker_, &SimWorker::reset);
  connect(this, &MainWindow::stepManyRequested, worker_, &SimWorker::stepMany);
  connect(this, &MainWindow::macroRequested, worker_, &SimWorker::stepMacro);
  connect(this, &MainWindow::runRequested, worker_, &SimWorker::run);
  connect(this, &MainWindow::pauseRequested, worker_, &SimWorker::pause);
  connect(this, &MainWindow::openSessionRequested, worker_, &SimWorker::openSession);
  connect(this, &MainWindow::sessionFileRequested, worker_, &SimWorker::setSessionFile);
  connect(this, &MainWindow::branchRequested, worker_, &SimWorker::branchAt);
  connect(worker_, &SimWorker::snapshotAvailable, this, &MainWindow::takeSnapshot);
  connect(worker_, &SimWorker::failed, this, &MainWindow::showError);
  connect(worker_, &SimWorker::runningChanged, this, &MainWindow::setRunning);
  connect(this, &MainWindow::recordRequested, worker_, &SimWorker::startRecording);
  connect(this, &MainWindow::stopRecordingRequested, worker_, &SimWorker::stopRecording);
  connect(worker_, &SimWorker::recordingChanged, this, &MainWindow::showRecording);
  thread_.start();
}

void MainWindow::buildViewAndHelpMenus(const std::vector<QWidget*>& viewItems) {
  auto* viewMenu = menuBar()->addMenu(tr("&View"));
  viewMenu->addAction(tr("&RGB"), QKeySequence(Qt::Key_1), this,
                      [this] { onboard_->setChannel(OnboardView::Channel::Rgb); });
  viewMenu->addAction(tr("&Depth"), QKeySequence(Qt::Key_2), this,
                      [this] { onboard_->setChannel(OnboardView::Channel::Depth); });
  viewMenu->addAction(tr("&Instance ids"), QKeySequence(Qt::Key_3), this,
                      [this] { onboard_->setChannel(OnboardView::Channel::Ids); });
  viewMenu->addAction(tr("&Fit map"), QKeySequence(Qt::Key_F), map_, &MapView::fit);
  viewMenu->addSeparator();
  for (QWidget* w : viewItems) {
    if (auto* d = qobject_cast<QDockWidget*>(w)) viewMenu->addAction(d->toggleViewAction());
    if (auto* t = qobject_cast<QToolBar*>(w)) viewMenu->addAction(t->toggleViewAction());
  }
  auto* helpMenu = menuBar()->addMenu(tr("&Help"));
  helpMenu->addAction(tr("&Shortcuts"), QKeySequence::HelpContents, this, [this] {
    QMessageBox box(QMessageBox::NoIcon, tr("Shortcuts"), shortcutsText(), QMessageBox::Close,
                    this);
    box.setTextFormat(Qt::RichText);
    box.exec();
  });
  helpMenu->addAction(tr("&About"), this, [this] {
    QMessageBox::about(this, tr("About toponav"),
                       tr("toponav %1: macro-action topological navigation under noisy "
                          "localization.\n\nSpace step, M macro, R run / pause, N new episode, "
                          "1-3 camera channel, F fit map; wheel zooms and drag pans the map; "
                          "click the plots to move the time cursor, right click to follow.")
                           .arg(QString::fromUtf8(kVersion)));
  });
}

void MainWindow::buildStatusBar() {
  status_ = new QLabel(this);
  // The folder goes in the tooltip: screenshots of the window should not carry local paths.
  const QString data = QString::fromStdString(sweetHome3dDir());
  const bool found = QFileInfo::exists(data);
  status_->setText(found ? tr("Sweet Home 3D data found")
                         : tr("Sweet Home 3D data missing: run scripts/setup.sh"));
  status_->setToolTip(data);
  statusBar()->addPermanentWidget(status_);
  statusBar()->showMessage(tr("Ready"));
}

void MainWindow::buildToolBar() {
  auto* bar = addToolBar(tr("Episode"));
  bar->setObjectName("episodeToolBar");
  bar->setMovable(false);
  auto* agentMenu = menuBar()->addMenu(tr("&Episode"));
  auto add = [&](const QString& text, const QKeySequence& key, auto slot) {
    QAction* a = agentMenu->addAction(text, key, this, slot);
    a->setShortcutContext(Qt::ApplicationShortcut);
    a->setToolTip(QStringLiteral("%1 (%2)").arg(text, key.toString()));
    bar->addAction(a);
    return a;
  };
  add(tr("Step"), QKeySequence(Qt::Key_Space), [this] { stepOnce(); });
  add(tr("Macro"), QKeySequence(Qt::Key_M), [this] { stepMacro(); });
  runAction_ = add(tr("Run"), QKeySequence(Qt::Key_R), [this] { toggleRun(); });
  add(tr("New episode"), QKeySequence(Qt::Key_N), [this] { newEpisode(); });
  agentMenu->addSeparator();
  agentMenu->addAction(tr("&Tune on this session..."), QKeySequence(Qt::CTRL | Qt::Key_T), this,
                       [this] { openTuneDialog(); });
  agentMenu->addSeparator();
  agentMenu->addAction(tr("&Pin as A"), QKeySequence(Qt::CTRL | Qt::Key_P), this,
                       [this] { pinAsA(); });
  agentMenu->addAction(tr("&Clear A"), QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_P), this,
                       [this] { clearPinned(); });
  bar->addSeparator();
  bar->addWidget(new QLabel(tr(" speed "), bar));
  speed_ = new QDoubleSpinBox(bar);
  speed_->setRange(0, 2000);
  speed_->setValue(30);
  speed_->setSuffix(tr(" steps/s"));
  speed_->setSpecialValueText(tr("max"));
  speed_->setFocusPolicy(Qt::ClickFocus);
  speed_->setToolTip(tr("Run speed (0 = as fast as possible); applies on the next Run"));
  bar->addWidget(speed_);
}

MainWindow::~MainWindow() { stopWorker(); }

QWidget* MainWindow::summaryView() const { return summary_; }

QString MainWindow::shortcutsText() const {
  // Read from the menus themselves, so the list cannot fall behind them.
  QString rows;
  std::function<void(const QMenu*, const QString&)> list = [&](const QMenu* m,
                                                               const QString& where) {
    for (QAction* a : m->actions()) {
      if (a->menu()) list(a->menu(), where + " ▸ " + a->text().remove('&'));
      if (a->shortcut().isEmpty()) continue;
      rows += QStringLiteral("<tr><td><b>%1</b></td><td>%2 ▸ %3</td></tr>")
                  .arg(a->shortcut().toString(QKeySequence::NativeText).toHtmlEscaped(), where,
                       a->text().remove('&').toHtmlEscaped());
    }
  };
  for (QAction* top : menuBar()->actions())
    if (top->menu()) list(top->menu(), top->text().remove('&'));
  rows +=
      tr("<tr><td><b>wheel, drag</b></td><td>map: zoom, pan</td></tr>"
         "<tr><td><b>click, right click</b></td><td>plots: move the time cursor, follow the "
         "newest step</td></tr>");
  return QStringLiteral("<table cellspacing='6'>%1</table>").arg(rows);
}

TuneDialog* MainWindow::openTuneDialog() {
  if (!last_ || !last_->session) {
    showError(tr("Tune: load a scene or open a session first"));
    return nullptr;
  }
  session::LoadedSession ls;
  ls.session = *last_->session;
  ls.file = last_->sessionFile.toStdString();
  auto* d = new TuneDialog(ls, last_->tuning, this);
  d->setAttribute(Qt::WA_DeleteOnClose);
  connect(d, &TuneDialog::applyRequested, this, [this](const Tuning& t) {
    setTuning(t);
    statusBar()->showMessage(tr("Tuned values applied from the next step"), 5000);
  });
  d->show();
  return d;
}

void MainWindow::stopWorker() {
  if (!thread_.isRunning()) return;
  worker_->requestStop();  // ends a running macro or run at its next step
  // Closing finishes a recording (the worker waits for its current command to end).
  QMetaObject::invokeMethod(worker_, &SimWorker::stopRecording, Qt::BlockingQueuedConnection);
  thread_.quit();
  thread_.wait();
}

void MainWindow::closeEvent(QCloseEvent* e) {
  if (!confirmLeaveSession()) {
    e->ignore();
    return;
  }
  savePreferences();
  stopWorker();
  e->accept();
}

EpisodeSettings MainWindow::settings() const { return tuning_->settings(); }

void MainWindow::setSettings(const EpisodeSettings& s) {
  tuning_->setSettings(s);
  emit settingsRequested(s);
}

void MainWindow::setTuning(const Tuning& t) {
  tuning_->setTuning(t);
  emit tuningRequested(t);
}

void MainWindow::setRunSpeed(double stepsPerSecond) { speed_->setValue(stepsPerSecond); }

void MainWindow::openScene(const QString& scene, int imageSize, quint64 seed,
                           const QString& level) {
  statusBar()->showMessage(tr("Loading %1 ...").arg(scene));
  tuning_->setScene(scene);
  tuning_->setImageSize(imageSize);
  tuning_->setSeed(seed + 1);
  loadedScene_ = scene;
  loadedLevel_ = level;
  loadedSize_ = imageSize;
  emit tuningRequested(tuning_->tuning());
  emit settingsRequested(settings());
  emit loadRequested(scene, level, imageSize, seed);
  savePreferences();
}

void MainWindow::toggleRun() {
  if (running_)
    emit pauseRequested();
  else
    emit runRequested(speed_->value());
}

void MainWindow::newEpisode() {
  const quint64 seed = tuning_->seed();
  if (tuning_->scene() != loadedScene_ || tuning_->imageSize() != loadedSize_ ||
      tuning_->level() != loadedLevel_) {
    openScene(tuning_->scene(), tuning_->imageSize(), seed, tuning_->level());
    return;
  }
  tuning_->setSeed(seed + 1);
  emit settingsRequested(settings());
  emit resetRequested(seed);
  savePreferences();
}

void MainWindow::loadPreferences() {
  QSettings q;
  restoreGeometry(q.value("window/geometry").toByteArray());
  restoreState(q.value("window/state").toByteArray(), 1);
  if (q.contains("episode/scene")) tuning_->setScene(q.value("episode/scene").toString());
  if (q.contains("episode/imageSize")) tuning_->setImageSize(q.value("episode/imageSize").toInt());
  if (q.contains("episode/seed")) tuning_->setSeed(q.value("episode/seed").toULongLong());
  if (q.contains("run/speed")) speed_->setValue(q.value("run/speed").toDouble());
  recent_ = q.value("session/recent").toStringList();
  // Stored JSON goes through the config readers: a bad entry is logged and skipped.
  try {
    JsonReadContext ctx;
    if (q.contains("episode/settings")) {
      EpisodeSettings s = tuning_->settings();
      fromJson(parseJson(q.value("episode/settings").toString().toStdString(),
                         q.fileName().toStdString()),
               s, ctx, "episode/settings");
      tuning_->setSettings(s);
    }
    if (q.contains("tuning")) {
      Tuning t;
      fromJson(parseJson(q.value("tuning").toString().toStdString(), q.fileName().toStdString()), t,
               ctx, "tuning");
      tuning_->setTuning(t);
    }
  } catch (const std::exception& ex) {
    TOPONAV_LOG_WARN("ignoring stored workbench settings: {}", ex.what());
  }
}

void MainWindow::savePreferences() {
  if (prefs_ != Preferences::Remember) return;
  QSettings q;
  q.setValue("window/geometry", saveGeometry());
  q.setValue("window/state", saveState(1));
  q.setValue("episode/scene", tuning_->scene());
  q.setValue("episode/imageSize", tuning_->imageSize());
  q.setValue("episode/seed", tuning_->seed());
  q.setValue("run/speed", speed_->value());
  q.setValue("episode/settings", QString::fromStdString(toJson(tuning_->settings()).dump()));
  q.setValue("tuning", QString::fromStdString(toJson(tuning_->tuning()).dump()));
  q.setValue("session/recent", recent_);
}

void MainWindow::setRunning(bool on) {
  running_ = on;
  runAction_->setText(on ? tr("Pause") : tr("Run"));
  timeline_->setRunning(on);
}

void MainWindow::takeSnapshot() {
  if (SnapshotPtr s = worker_->takeSnapshot()) showSnapshot(std::move(s));
}

void MainWindow::showSnapshot(SnapshotPtr s) {
  const bool newEpisode = !last_ || last_->episode != s->episode;
  last_ = s;
  if (s->plan && s->plan != shownPlan_) {  // a new home: list its levels
    shownPlan_ = s->plan;
    tuning_->setLevels(s->plan->levelIds, s->plan->levelLabels, s->plan->level);
  }
  history_.add(*s);
  if (s->sessionOpened != sessionOpened_) {
    sessionOpened_ = s->sessionOpened;
    adoptOpenedSession(*s);
  }
  if (s->tuningFromSession != tuningFromSession_) {
    tuningFromSession_ = s->tuningFromSession;
    tuning_->setTuning(s->tuning);
  }
  updateModified(*s);
  onboard_->show(s);
  map_->show(s);
  plots_->show(s);
  // New steps make the view live again; a snapshot of the same step keeps a past view.
  timeline_->setLastStep(s->step, newEpisode || s->step != timeline_->lastStep());
  if (timeline_->live())
    map_->setViewStep(-1);
  else
    showHistoryStep(timeline_->step());
  summary_->setText(episodeSummaryHtml(*s));
  statusBar()->showMessage(tr("%1, step %2").arg(s->scene).arg(s->step));
  emit snapshotShown();
}

void MainWindow::showError(const QString& message) {
  TOPONAV_LOG_ERROR("{}", message.toStdString());
  statusBar()->showMessage(message);
  emit errorShown(message);
  if (QGuiApplication::platformName() != QLatin1String("offscreen"))
    QMessageBox::warning(this, tr("toponav"), message);
}

bool MainWindow::saveScreenshot(const QString& path) {
  const QPixmap pix = grab();
  if (pix.isNull() || !pix.save(path, "PNG")) {
    TOPONAV_LOG_ERROR("cannot write screenshot {}", path.toStdString());
    return false;
  }
  return true;
}

}  // namespace toponav::widgets
