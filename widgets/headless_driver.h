#pragma once
// The workbench's headless run (--screenshot / --export): wait for the first view, run the
// episode's steps, apply each --tune change at its step, write the files, end with an exit code.
// Apart from main so that it is a class with a test, not a lambda nest.

#include <QObject>
#include <QString>
#include <QStringList>
#include <string>
#include <vector>

namespace toponav::widgets {

class MainWindow;

/// One --tune item: a tuning field set to a value at a step.
struct TuneAt {
  std::string path;  ///< JSON pointer into Tuning, e.g. "/ekf/gateChi2"
  double value = 0.0;
  int step = 0;
};

/// Parses "ekf.gateChi2=20@150" items (sorted by step into `out`). Empty on success, else the
/// message naming the item and what was expected.
QString parseTuneItems(const QStringList& items, std::vector<TuneAt>& out);

class HeadlessDriver : public QObject {
  Q_OBJECT
 public:
  struct Plan {
    int steps = 0;              ///< episode steps to run before writing
    std::vector<TuneAt> tunes;  ///< sorted by step
    QString screenshot;         ///< PNG path, or empty
    QString exportDir;          ///< export directory, or empty
    int timeoutMs = 600000;     ///< give up (exit code 1) after this long
  };
  HeadlessDriver(MainWindow& window, Plan plan, QObject* parent = nullptr);

  /// Connects to the window and arms the time-out; the run ends with `finished`.
  void start();
  int exitCode() const { return rc_; }

 signals:
  void finished(int rc);

 private:
  void onSnapshot();
  bool applyTune(const TuneAt& t);
  void finish(int code);

  MainWindow& window_;
  Plan plan_;
  int rc_ = 0;
  bool done_ = false;
  int waitingFor_ = -1;  ///< the step the running command ends at
  std::size_t nextTune_ = 0;
};

}  // namespace toponav::widgets
