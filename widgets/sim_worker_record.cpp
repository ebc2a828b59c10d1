// SimWorker's recording of the live run (core/session/recording): the steps held so far at once,
// then each step and tuning change as it happens, so a crash loses at most the step in flight.
#include <QFileInfo>

#include "core/common/log.h"
#include "core/experiment/episode_runner.h"
#include "core/session/recording.h"
#include "core/session/session_run.h"
#include "widgets/sim_worker.h"

namespace toponav::widgets {

void SimWorker::startRecording(const QString& path) {
  if (!ready()) return;
  if (recorder_) endRecording(true, QStringLiteral("a new recording started"));
  const QString file = QFileInfo(path).absoluteFilePath();
  session::Session s = session_;
  s.recording.clear();  // the recording holds the session it records, not another recording
  try {
    auto writer =
        std::make_unique<session::RecordingWriter>(file.toStdString(), s, file_.toStdString());
    for (const session::TuningEvent& e : s.tuning) writer->appendTuning(e);
    for (const session::StepRecord& r : records_) writer->append(r);
    if (run_->finished()) writer->endEpisode(0, toJson(run_->runner().record()));
    recorder_ = std::move(writer);
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Cannot record: %1").arg(QString::fromUtf8(ex.what())));
    return;
  }
  recordingPath_ = file;
  TOPONAV_LOG_INFO("recording into {}", file.toStdString());
  emit recordingChanged(recordingPath_);
  if (run_->finished()) endRecording(true, QStringLiteral("the episode had ended"));
  publish();
}

void SimWorker::stopRecording() {
  if (!recorder_) return;
  endRecording(true, QStringLiteral("stopped"));
  publish();
}

void SimWorker::recordStep() {
  records_.push_back(run_->last());
  if (!recorder_) return;
  try {
    recorder_->append(run_->last());
    if (run_->finished()) {
      recorder_->endEpisode(0, toJson(run_->runner().record()));
      endRecording(true, QStringLiteral("the episode ended"));
    }
  } catch (const std::exception& ex) {
    emit failed(QStringLiteral("Recording stopped: %1").arg(QString::fromUtf8(ex.what())));
    endRecording(false, {});
  }
}

void SimWorker::endRecording(bool keep, const QString& why) {
  if (!recorder_) return;
  recorder_.reset();  // closes the database: every appended row is already durable
  if (keep) {
    session_.recording = recordingPath_.toStdString();
    shared_.reset();
  }
  if (!why.isEmpty())
    TOPONAV_LOG_INFO("recording {} ended: {}", recordingPath_.toStdString(), why.toStdString());
  recordingPath_.clear();
  emit recordingChanged({});
}

}  // namespace toponav::widgets
