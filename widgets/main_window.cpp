#include "widgets/main_window.h"

#include <QApplication>
#include <QDockWidget>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QPixmap>
#include <QStatusBar>

#include "core/common/log.h"
#include "core/common/paths.h"
#include "core/common/version.h"
#include "widgets/onboard_view.h"

namespace toponav::widgets {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  qRegisterMetaType<SnapshotPtr>("toponav::widgets::SnapshotPtr");
  setWindowTitle(QStringLiteral("toponav workbench %1").arg(QString::fromUtf8(kVersion)));
  resize(1000, 620);
  setDockNestingEnabled(true);
  // Docks only; the central area stays empty.
  auto* centre = new QWidget(this);
  centre->setMaximumSize(0, 0);
  setCentralWidget(centre);

  onboard_ = new OnboardView(this);
  auto* viewDock = new QDockWidget(tr("Onboard view"), this);
  viewDock->setObjectName("onboardDock");
  viewDock->setWidget(onboard_);
  addDockWidget(Qt::LeftDockWidgetArea, viewDock);

  summary_ = new QLabel(tr("No episode"), this);
  summary_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  summary_->setMargin(8);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* summaryDock = new QDockWidget(tr("Episode"), this);
  summaryDock->setObjectName("episodeDock");
  summaryDock->setWidget(summary_);
  addDockWidget(Qt::RightDockWidgetArea, summaryDock);

  worker_ = new SimWorker;
  worker_->moveToThread(&thread_);
  connect(&thread_, &QThread::finished, worker_, &QObject::deleteLater);
  connect(this, &MainWindow::loadRequested, worker_, &SimWorker::load);
  connect(this, &MainWindow::resetRequested, worker_, &SimWorker::reset);
  connect(this, &MainWindow::stepRequested, worker_, &SimWorker::step);
  connect(worker_, &SimWorker::snapshotReady, this, &MainWindow::showSnapshot);
  connect(worker_, &SimWorker::failed, this, &MainWindow::showError);
  thread_.start();

  auto* fileMenu = menuBar()->addMenu(tr("&File"));
  fileMenu->addAction(tr("&Quit"), QKeySequence::Quit, qApp, &QApplication::quit);
  auto* agentMenu = menuBar()->addMenu(tr("&Agent"));
  agentMenu->addAction(tr("Move &forward"), QKeySequence(Qt::Key_W), this,
                       [this] { emit stepRequested('F'); });
  agentMenu->addAction(tr("Turn &left"), QKeySequence(Qt::Key_A), this,
                       [this] { emit stepRequested('L'); });
  agentMenu->addAction(tr("Turn &right"), QKeySequence(Qt::Key_D), this,
                       [this] { emit stepRequested('R'); });
  agentMenu->addSeparator();
  agentMenu->addAction(tr("&New episode"), QKeySequence(Qt::Key_N), this,
                       [this] { emit resetRequested(last_ ? last_->seed + 1 : 0); });
  auto* viewMenu = menuBar()->addMenu(tr("&View"));
  viewMenu->addAction(tr("&RGB"), QKeySequence(Qt::Key_1), this,
                      [this] { onboard_->setChannel(OnboardView::Channel::Rgb); });
  viewMenu->addAction(tr("&Depth"), QKeySequence(Qt::Key_2), this,
                      [this] { onboard_->setChannel(OnboardView::Channel::Depth); });
  viewMenu->addAction(tr("&Instance ids"), QKeySequence(Qt::Key_3), this,
                      [this] { onboard_->setChannel(OnboardView::Channel::Ids); });
  auto* helpMenu = menuBar()->addMenu(tr("&Help"));
  helpMenu->addAction(tr("&About"), this, [this] {
    QMessageBox::about(this, tr("About toponav"),
                       tr("toponav %1: macro-action topological navigation under noisy "
                          "localization.\n\nW forward, A / D turn, N new episode, 1-3 channels.")
                           .arg(QString::fromUtf8(kVersion)));
  });

  status_ = new QLabel(this);
  status_->setText(tr("Data: %1").arg(QString::fromStdString(sweetHome3dDir())));
  statusBar()->addPermanentWidget(status_);
  statusBar()->showMessage(tr("Ready"));
}

MainWindow::~MainWindow() {
  thread_.quit();
  thread_.wait();
}

void MainWindow::openScene(const QString& scene, int imageSize, quint64 seed) {
  statusBar()->showMessage(tr("Loading %1 ...").arg(scene));
  emit loadRequested(scene, imageSize, seed);
}

void MainWindow::showSnapshot(SnapshotPtr s) {
  last_ = s;
  onboard_->show(s);
  summary_->setText(tr("<b>%1</b><br>episode seed %2<br>step %3<br>true pose x %4 m, z %5 m, "
                       "yaw %6°<br>%7<br>objects in view: %8")
                        .arg(s->scene)
                        .arg(s->seed)
                        .arg(s->step)
                        .arg(s->truePose.x(), 0, 'f', 2)
                        .arg(s->truePose.z(), 0, 'f', 2)
                        .arg(rad2deg(s->truePose.yaw()), 0, 'f', 1)
                        .arg(s->collided ? tr("<font color=red>collided</font>") : tr("free"))
                        .arg(s->visibleObjects));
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
