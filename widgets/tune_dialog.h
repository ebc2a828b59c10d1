#pragma once
// "Tune on this session" (Episode menu): searches the estimator's noise on K episodes of the
// current session (its configs, policy and the tuning in effect; seeds from the episode's) with
// session::tuneCells (one cell) on a thread of its own, so the window and the simulation stay live.
// Shows a progress bar with the trial's RMSE, NEES share and ETA; Cancel stops after the running
// trial; Apply hands the best values to the window (as a panel edit: from the next step). With
// validation episodes (seeds after the tuning ones) the best trials and the start are measured
// again there and the lowest objective is the answer (as `toponav tune --validate-seeds`).

#include <QDialog>
#include <QThread>
#include <atomic>
#include <memory>
#include <optional>

#include "core/session/session_tune.h"
#include "widgets/tuning.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QProgressBar;
class QPushButton;
class QSpinBox;

namespace toponav::widgets {

class TuneDialog : public QDialog {
  Q_OBJECT
 public:
  /// `session` reproduces the current episode (its seed is the first tuning seed); `current` is
  /// the tuning in effect, the search's start.
  TuneDialog(session::LoadedSession session, const Tuning& current, QWidget* parent = nullptr);
  ~TuneDialog() override;

  void setEpisodes(int n);
  void setTrials(int n);
  void setValidation(int episodes);  ///< 0: no validation (the tuning seeds' best is the answer)
  /// Starts the search (no-op while one runs).
  void start();
  /// Stops after the running trial; the best so far stays offered.
  void cancel();
  bool running() const { return thread_ != nullptr; }
  /// The finished search, if any.
  const std::optional<session::SessionTune>& result() const { return result_; }
  /// `current` with the best estimator values (what Apply hands over).
  Tuning tunedTuning() const;
  /// The error of the last start, empty if none.
  const QString& error() const { return error_; }

 signals:
  void applyRequested(const toponav::widgets::Tuning& t);
  void tuningFinished();

 private:
  void showTrial(const experiment::Trial& t, int index, double seconds);
  void showValidation(const experiment::Trial& t, int index);
  void finish();

  session::LoadedSession session_;
  Tuning current_;
  std::vector<QCheckBox*> params_;
  QSpinBox* episodes_ = nullptr;
  QSpinBox* trials_ = nullptr;
  QSpinBox* validation_ = nullptr;
  QDoubleSpinBox* floor_ = nullptr;
  QProgressBar* progress_ = nullptr;
  QLabel* status_ = nullptr;
  QPushButton* startButton_ = nullptr;
  QPushButton* cancelButton_ = nullptr;
  QPushButton* applyButton_ = nullptr;
  QThread* thread_ = nullptr;
  std::atomic<bool> cancel_{false};
  std::optional<session::SessionTune> pending_;  ///< written by the thread, read after it ends
  std::optional<session::SessionTune> result_;
  QString pendingError_, error_;
};

}  // namespace toponav::widgets
