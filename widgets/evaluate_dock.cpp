#include "widgets/evaluate_dock.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QProcess>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QSaveFile>
#include <QSpinBox>
#include <QTemporaryDir>
#include <QTextBrowser>
#include <QThread>
#include <QVBoxLayout>
#include <algorithm>
#include <limits>

#include "core/common/json_util.h"
#include "core/common/stopwatch.h"
#include "core/experiment/results_table.h"

namespace toponav::widgets {

namespace {

QString duration(double s) { return QString::fromStdString(durationText(s)); }

}  // namespace

QString EvaluateDock::cliPath() {
  const QString env = qEnvironmentVariable("TOPONAV_CLI");
  if (!env.isEmpty()) return env;
  const QString beside = QCoreApplication::applicationDirPath() + "/toponav";
  if (QFileInfo(beside).isExecutable()) return beside;
  return QStringLiteral(TOPONAV_CLI_BUILD_PATH);
}

EvaluateDock::EvaluateDock(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  auto* form = new QFormLayout;
  episodes_ = new QSpinBox(this);
  episodes_->setRange(1, 10000);
  episodes_->setValue(20);
  jobs_ = new QSpinBox(this);
  jobs_->setRange(1, 64);
  jobs_->setValue(std::max(1, QThread::idealThreadCount()));
  seed_ = new QSpinBox(this);
  seed_->setRange(0, std::numeric_limits<int>::max());
  seed_->setValue(3000);
  seed_->setToolTip(tr("First seed; the episodes run on seeds first … first + K − 1"));
  for (QSpinBox* b : {episodes_, jobs_, seed_}) b->setFocusPolicy(Qt::ClickFocus);
  form->addRow(tr("episodes K"), episodes_);
  form->addRow(tr("first seed"), seed_);
  form->addRow(tr("processes"), jobs_);
  layout->addLayout(form);
  auto* buttons = new QHBoxLayout;
  run_ = new QPushButton(tr("Evaluate"), this);
  cancel_ = new QPushButton(tr("Cancel"), this);
  save_ = new QPushButton(tr("Save…"), this);
  cancel_->setEnabled(false);
  save_->setEnabled(false);
  for (QPushButton* b : {run_, cancel_, save_}) {
    b->setFocusPolicy(Qt::ClickFocus);
    buttons->addWidget(b);
  }
  layout->addLayout(buttons);
  bar_ = new QProgressBar(this);
  eta_ = new QLabel(tr("Runs the current setting on K seeds in background processes."), this);
  eta_->setWordWrap(true);
  table_ = new QTextBrowser(this);
  layout->addWidget(bar_);
  layout->addWidget(eta_);
  layout->addWidget(table_, 1);
  connect(run_, &QPushButton::clicked, this, [this] {
    if (settingSource_) settingSource_();
    start(episodes_->value(), static_cast<quint64>(seed_->value()), jobs_->value());
  });
  connect(cancel_, &QPushButton::clicked, this, &EvaluateDock::cancel);
  connect(save_, &QPushButton::clicked, this, [this] { emit saveRequested(); });
}

EvaluateDock::~EvaluateDock() { stopAll(); }

void EvaluateDock::setSetting(const session::Session& s, const QString& file,
                              const experiment::LiveTuning& tuning) {
  setting_ = s;
  file_ = file;
  tuning_ = tuning;
}

bool EvaluateDock::start(int episodes, quint64 first, int jobs) {
  if (running()) {
    emit failed(tr("Evaluate: an evaluation is running; cancel it first"));
    return false;
  }
  if (!setting_) {
    emit failed(tr("Evaluate: load a scene or open a session first"));
    return false;
  }
  work_ = std::make_unique<QTemporaryDir>();
  if (!work_->isValid()) {
    emit failed(tr("Evaluate: cannot make a temporary folder"));
    return false;
  }
  jobs = std::clamp(jobs, 1, episodes);
  session::Session all = *setting_;
  all.tuning.clear();
  all.recording.clear();
  session::setInitialTuning(all, tuning_);
  all.seed = first;
  all.episodes = episodes;
  pending_ = Result{{},
                    all,
                    file_,
                    tr("%1, seeds %2–%3")
                        .arg(QString::fromUtf8(enumName(all.runner.condition)))
                        .arg(first)
                        .arg(first + episodes - 1)};
  total_ = episodes;
  done_.assign(jobs, 0);
  quint64 seed = first;
  for (int j = 0; j < jobs; ++j) {
    const int n = episodes / jobs + (j < episodes % jobs ? 1 : 0);
    session::Session s = all;
    s.seed = seed;
    s.episodes = n;
    seed += n;
    const QString jobFile = work_->filePath(QStringLiteral("job%1.json").arg(j));
    if (!file_.isEmpty()) s = session::rebaseSession(s, file_.toStdString(), jobFile.toStdString());
    try {
      writeJsonFile(jobFile.toStdString(), session::sessionToJson(s));
    } catch (const std::exception& ex) {
      stopAll();
      emit failed(tr("Evaluate: %1").arg(QString::fromUtf8(ex.what())));
      return false;
    }
    auto* p = new QProcess(this);
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert("OMP_NUM_THREADS", "1");  // one core per child: the processes are the parallelism
    p->setProcessEnvironment(env);
    connect(p, &QProcess::readyReadStandardError, this, [this, p, j] {
      static const QRegularExpression line(QStringLiteral("^episode (\\d+)/\\d+"),
                                           QRegularExpression::MultilineOption);
      const QString text = QString::fromLocal8Bit(p->readAllStandardError());
      for (auto it = line.globalMatch(text); it.hasNext();)
        done_[j] = it.next().captured(1).toInt();
      p->setProperty("tail", (p->property("tail").toString() + text).right(2000));
      updateProgress();
    });
    connect(p, &QProcess::finished, this, &EvaluateDock::childFinished);
    // A child that never starts sends no finished(): end the evaluation here instead.
    connect(p, &QProcess::errorOccurred, this, [this, p](QProcess::ProcessError e) {
      if (e != QProcess::FailedToStart) return;
      const QString message =
          tr("Evaluate: cannot start %1: %2").arg(p->program(), p->errorString());
      stopAll();
      eta_->setText(message);
      emit failed(message);
    });
    procs_.push_back(p);
    p->start(cliPath(), {"episode", "--session", jobFile, "--out",
                         work_->filePath(QStringLiteral("job%1").arg(j))});
    if (procs_.empty()) return false;  // it failed to start at once (already reported)
  }
  clock_.start();
  run_->setEnabled(false);
  cancel_->setEnabled(true);
  updateProgress();
  return true;
}

void EvaluateDock::updateProgress() {
  int done = 0;
  for (int d : done_) done += d;
  bar_->setRange(0, total_);
  bar_->setValue(done);
  const double s = clock_.elapsed() / 1000.0;
  eta_->setText(done > 0 ? tr("%1 of %2 episodes, %3 elapsed, ETA %4")
                               .arg(done)
                               .arg(total_)
                               .arg(duration(s))
                               .arg(duration(s / done * (total_ - done)))
                         : tr("0 of %1 episodes, %2 elapsed").arg(total_).arg(duration(s)));
  emit progressed(done, total_);
}

void EvaluateDock::childFinished() {
  for (QProcess* p : procs_)
    if (p->state() != QProcess::NotRunning) return;
  std::vector<experiment::EpisodeRecord> records;
  QString error;
  for (std::size_t j = 0; j < procs_.size() && error.isEmpty(); ++j) {
    QProcess* p = procs_[j];
    if (p->exitStatus() != QProcess::NormalExit || p->exitCode() != 0) {
      error = tr("Evaluate: %1 failed (exit %2): %3")
                  .arg(cliPath())
                  .arg(p->exitCode())
                  .arg(p->errorString() + "\n" + p->property("tail").toString().trimmed());
      break;
    }
    try {
      const auto r = experiment::readEpisodes(
          work_->filePath(QStringLiteral("job%1/episodes.jsonl").arg(j)).toStdString());
      records.insert(records.end(), r.begin(), r.end());
    } catch (const std::exception& ex) {
      error = tr("Evaluate: %1").arg(QString::fromUtf8(ex.what()));
    }
  }
  stopAll();
  if (error.isEmpty() && static_cast<int>(records.size()) != total_)
    error = tr("Evaluate: %1 of %2 episodes came back").arg(records.size()).arg(total_);
  if (!error.isEmpty()) {
    eta_->setText(error);
    emit failed(error);
    return;
  }
  pending_.eval = experiment::evaluate(records);
  previous_ = std::move(latest_);
  latest_ = pending_;
  eta_->setText(tr("%1 episodes in %2").arg(total_).arg(duration(clock_.elapsed() / 1000.0)));
  save_->setEnabled(true);
  showTable();
  emit finished();
}

void EvaluateDock::cancel() {
  if (!running()) return;
  stopAll();
  eta_->setText(tr("Cancelled"));
}

void EvaluateDock::stopAll() {
  for (QProcess* p : procs_) {
    p->disconnect(this);
    if (p->state() != QProcess::NotRunning) {
      p->kill();
      p->waitForFinished(5000);
    }
    p->deleteLater();
  }
  procs_.clear();
  if (run_) run_->setEnabled(true);
  if (cancel_) cancel_->setEnabled(false);
}

QString EvaluateDock::tableText() const {
  if (!latest_) return {};
  if (!previous_)
    return QString::fromStdString(
        experiment::evaluationTable(latest_->eval, latest_->name.toStdString(), nullptr, ""));
  return QString::fromStdString(
      experiment::evaluationTable(previous_->eval, "A: " + previous_->name.toStdString(),
                                  &latest_->eval, "B: " + latest_->name.toStdString()));
}

void EvaluateDock::showTable() { table_->setMarkdown(tableText()); }

bool EvaluateDock::save(const QString& base, QString* error) const {
  if (!latest_) {
    if (error) *error = tr("nothing to save: no evaluation yet");
    return false;
  }
  auto write = [&](const Result& r, const QString& json) {
    session::Session s = r.session;
    if (!r.file.isEmpty()) s = session::rebaseSession(s, r.file.toStdString(), json.toStdString());
    writeJsonFile(json.toStdString(), session::sessionToJson(s));
  };
  try {
    write(*latest_, base + ".json");
    if (previous_) write(*previous_, base + "_A.json");
  } catch (const std::exception& ex) {
    if (error) *error = QString::fromUtf8(ex.what());
    return false;
  }
  QSaveFile md(base + ".md");
  if (md.open(QIODevice::WriteOnly | QIODevice::Text) && md.write(tableText().toUtf8()) >= 0 &&
      md.commit())
    return true;
  if (error) *error = md.fileName() + ": cannot write";
  return false;
}

}  // namespace toponav::widgets
