#pragma once
#include <QMainWindow>

class QLabel;

namespace toponav::widgets {

/// The workbench's main window. It holds docks only; the views arrive as docks.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  explicit MainWindow(QWidget* parent = nullptr);
  /// Renders the window into a PNG file; false (and logs) if it cannot be written.
  bool saveScreenshot(const QString& path);

 private:
  QLabel* status_ = nullptr;
};

}  // namespace toponav::widgets
