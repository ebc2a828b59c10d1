#pragma once
// The Evaluate dock: runs the current setting (scene, condition, task, policy, tuning) on K seeds
// in background `toponav episode --session` child processes, so the window stays live, with a
// progress bar and ETA; shows success, genuine, deliberate, median actions and pose RMSE with
// 95 % intervals (core/experiment/evaluation), the previous evaluation beside the newest with
// the differences, and saves either as a session plus its table. Cancel kills the children.

#include <QElapsedTimer>
#include <QString>
#include <QWidget>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "core/experiment/evaluation.h"
#include "core/session/session.h"

class QLabel;
class QProcess;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTemporaryDir;
class QTextBrowser;

namespace toponav::widgets {

class EvaluateDock : public QWidget {
  Q_OBJECT
 public:
  explicit EvaluateDock(QWidget* parent = nullptr);
  ~EvaluateDock() override;

  /// The setting the next evaluation runs: `session` (its relative paths anchored at `file`,
  /// empty: none) with `tuning` as its initial tuning and no tuning events.
  void setSetting(const session::Session& session, const QString& file,
                  const experiment::LiveTuning& tuning);
  /// Starts K = `episodes` episodes on seeds first, first + 1, … in `jobs` processes; false
  /// (and failed()) if one is running or there is no setting.
  bool start(int episodes, quint64 first, int jobs);
  /// Called when Evaluate is clicked, before start(): the window hands over its setting there.
  void setSettingSource(std::function<void()> source) { settingSource_ = std::move(source); }
  void cancel();
  bool running() const { return !procs_.empty(); }
  /// The newest finished evaluation and the one before it (null if none).
  const experiment::Evaluation* latest() const { return latest_ ? &latest_->eval : nullptr; }
  const experiment::Evaluation* previous() const { return previous_ ? &previous_->eval : nullptr; }
  /// The table shown (markdown): the previous evaluation, the latest and their difference.
  QString tableText() const;
  /// Writes BASE.json (the latest evaluation's session: K episodes from its first seed), with a
  /// previous one BASE_A.json (its session), and BASE.md (the table); false with *error naming
  /// the file if it cannot.
  bool save(const QString& base, QString* error) const;
  /// The toponav executable the children run: $TOPONAV_CLI, else next to this program, else the
  /// build tree's.
  static QString cliPath();

 signals:
  void progressed(int done, int total);
  void finished();
  void failed(const QString& message);
  /// Save… was clicked: the window asks for a file name and calls save().
  void saveRequested();

 private:
  struct Result {
    experiment::Evaluation eval;
    session::Session session;  ///< as run: all K episodes
    QString file;
    QString name;
  };
  void childFinished();
  void stopAll();
  void showTable();
  void updateProgress();

  std::function<void()> settingSource_;
  std::optional<session::Session> setting_;
  QString file_;
  experiment::LiveTuning tuning_;
  std::vector<QProcess*> procs_;
  std::vector<int> done_;  ///< finished episodes per child
  std::unique_ptr<QTemporaryDir> work_;
  Result pending_;
  int total_ = 0;
  QElapsedTimer clock_;
  std::optional<Result> latest_, previous_;
  QSpinBox* episodes_ = nullptr;
  QSpinBox* jobs_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QPushButton* run_ = nullptr;
  QPushButton* cancel_ = nullptr;
  QPushButton* save_ = nullptr;
  QProgressBar* bar_ = nullptr;
  QLabel* eta_ = nullptr;
  QTextBrowser* table_ = nullptr;
};

}  // namespace toponav::widgets
