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

namespace toponav::widgets {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent) {
  setWindowTitle(QStringLiteral("toponav workbench %1").arg(QString::fromUtf8(kVersion)));
  resize(1280, 800);
  setDockNestingEnabled(true);

  auto* fileMenu = menuBar()->addMenu(tr("&File"));
  fileMenu->addAction(tr("&Quit"), QKeySequence::Quit, qApp, &QApplication::quit);
  auto* helpMenu = menuBar()->addMenu(tr("&Help"));
  helpMenu->addAction(tr("&About"), this, [this] {
    QMessageBox::about(this, tr("About toponav"),
                       tr("toponav %1: macro-action topological navigation under noisy "
                          "localization.")
                           .arg(QString::fromUtf8(kVersion)));
  });

  status_ = new QLabel(this);
  status_->setText(tr("Data: %1").arg(QString::fromStdString(sweetHome3dDir())));
  statusBar()->addPermanentWidget(status_);
  statusBar()->showMessage(tr("Ready"));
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
