#include "widgets/tune_dialog.h"

#include <QCheckBox>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QFormLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <cmath>
#include <exception>

#include "core/common/check.h"

namespace toponav::widgets {

namespace {
// The estimator's noise terms a user tunes first (docs/localization.md); the gate stays as is.
const char* const kParams[] = {"ekf.forwardSd", "ekf.slipSd", "ekf.turnSd", "kabsch.sigmaFloor",
                               "kabsch.residualGain"};

QString eta(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const int s = static_cast<int>(seconds + 0.5);
  return s >= 60 ? QStringLiteral("%1 min %2 s").arg(s / 60).arg(s % 60, 2, 10, QChar('0'))
                 : QStringLiteral("%1 s").arg(s);
}
}  // namespace

TuneDialog::TuneDialog(session::LoadedSession session, const Tuning& current, QWidget* parent)
    : QDialog(parent), session_(std::move(session)), current_(current) {
  setWindowTitle(tr("Tune on this session"));
  session::setEstimator(session_.session.runner, current_);  // start from what is in effect
  session_.session.tuning.clear();
  auto* form = new QFormLayout;
  for (const char* p : kParams) {
    auto* box = new QCheckBox(QString::fromUtf8(p), this);
    box->setObjectName(QString::fromUtf8(p));
    box->setChecked(std::string(p) != "kabsch.residualGain");
    params_.push_back(box);
    form->addRow(params_.size() == 1 ? tr("search") : QString(), box);
  }
  episodes_ = new QSpinBox(this);
  episodes_->setRange(1, 100);
  episodes_->setValue(5);
  episodes_->setToolTip(tr("Episodes per trial, seeds from the current episode's"));
  form->addRow(tr("episodes per trial"), episodes_);
  trials_ = new QSpinBox(this);
  trials_->setRange(1, 500);
  trials_->setValue(20);
  form->addRow(tr("trials"), trials_);
  validation_ = new QSpinBox(this);
  validation_->setRange(0, 100);
  validation_->setValue(0);
  validation_->setToolTip(
      tr("Episodes on seeds after the tuning ones: the %1 best trials and the start are measured "
         "again there and the lowest objective wins (0: the tuning seeds' best)")
          .arg(session::ValidationPlan{}.top));
  form->addRow(tr("validation episodes"), validation_);
  floor_ = new QDoubleSpinBox(this);
  floor_->setRange(0, 1);
  floor_->setSingleStep(0.05);
  floor_->setValue(0.7);
  floor_->setToolTip(tr("Median share of steps with NEES inside the chi2 95 % band"));
  form->addRow(tr("NEES floor"), floor_);
  progress_ = new QProgressBar(this);
  status_ = new QLabel(tr("Lowest median position RMSE with a consistent filter."), this);
  status_->setWordWrap(true);
  status_->setTextFormat(Qt::RichText);
  status_->setMinimumWidth(420);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  auto* buttons = new QDialogButtonBox(this);
  startButton_ = buttons->addButton(tr("Start"), QDialogButtonBox::ActionRole);
  cancelButton_ = buttons->addButton(tr("Cancel search"), QDialogButtonBox::ActionRole);
  applyButton_ = buttons->addButton(tr("Apply"), QDialogButtonBox::AcceptRole);
  buttons->addButton(QDialogButtonBox::Close);
  cancelButton_->setEnabled(false);
  applyButton_->setEnabled(false);
  connect(startButton_, &QPushButton::clicked, this, &TuneDialog::start);
  connect(cancelButton_, &QPushButton::clicked, this, &TuneDialog::cancel);
  connect(applyButton_, &QPushButton::clicked, this,
          [this] { emit applyRequested(tunedTuning()); });
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(progress_);
  layout->addWidget(status_);
  layout->addWidget(buttons);
}

TuneDialog::~TuneDialog() {
  if (thread_) {  // closing mid-search: stop after the running trial, then go
    cancel_ = true;
    thread_->wait();
    delete thread_;
  }
}

void TuneDialog::setEpisodes(int n) { episodes_->setValue(n); }
void TuneDialog::setTrials(int n) { trials_->setValue(n); }
void TuneDialog::setValidation(int episodes) { validation_->setValue(episodes); }

void TuneDialog::start() {
  if (thread_) return;
  std::vector<std::string> specs;
  for (QCheckBox* b : params_)
    if (b->isChecked()) specs.push_back(b->text().toStdString());
  std::vector<std::uint64_t> seeds;
  for (int i = 0; i < episodes_->value(); ++i)
    seeds.push_back(session_.session.seed + static_cast<std::uint64_t>(i));
  session::ValidationPlan plan;
  for (int i = 0; i < validation_->value(); ++i)
    plan.seeds.push_back(seeds.back() + 1 + static_cast<std::uint64_t>(i));
  plan.progress = [this](const experiment::Trial& t, int k) {
    QMetaObject::invokeMethod(
        this, [this, t, k] { showValidation(t, k); }, Qt::QueuedConnection);
  };
  experiment::SearchConfig sc;
  sc.maxEvaluations = trials_->value();
  sc.minNeesShare = floor_->value();
  cancel_ = false;
  error_.clear();
  pendingError_.clear();
  pending_.reset();
  progress_->setRange(0, sc.maxEvaluations);
  progress_->setValue(0);
  status_->setText(tr("Trial 1 of %1 ...").arg(sc.maxEvaluations));
  startButton_->setEnabled(false);
  cancelButton_->setEnabled(true);
  applyButton_->setEnabled(false);
  const session::LoadedSession ls = session_;
  thread_ = QThread::create([this, ls, seeds, specs, sc, plan] {
    QElapsedTimer clock;
    clock.start();
    try {
      pending_ = session::tuneCells(
          {ls}, seeds, specs, sc,
          [&](const experiment::Trial& t, int k) {
            const double s = clock.elapsed() / 1000.0;
            QMetaObject::invokeMethod(
                this, [this, t, k, s] { showTrial(t, k, s); }, Qt::QueuedConnection);
          },
          [this] { return cancel_.load(); }, plan);
    } catch (const std::exception& e) {  // nothing leaves the thread as an exception
      pendingError_ = QString::fromStdString(e.what());
    }
  });
  connect(thread_, &QThread::finished, this, &TuneDialog::finish);
  thread_->start();
}

void TuneDialog::cancel() {
  cancel_ = true;
  if (thread_) status_->setText(status_->text() + tr(" (stopping after this trial)"));
}

void TuneDialog::showTrial(const experiment::Trial& t, int index, double seconds) {
  const int n = progress_->maximum();
  progress_->setValue(index + 1);
  status_->setText(tr("Trial %1 of %2: position RMSE %3 m, NEES in band %4 %%5; ETA %6")
                       .arg(index + 1)
                       .arg(n)
                       .arg(t.measured.posRmse, 0, 'f', 3)
                       .arg(100 * t.measured.neesShare, 0, 'f', 0)
                       .arg(t.feasible ? QString() : tr(" (below the floor)"))
                       .arg(eta(seconds / (index + 1) * (n - index - 1))));
}

void TuneDialog::showValidation(const experiment::Trial& t, int index) {
  status_->setText(tr("Validating on %1 episodes of their own: candidate %2, position RMSE %3 m, "
                      "NEES in band %4 %")
                       .arg(validation_->value())
                       .arg(index + 1)
                       .arg(t.measured.posRmse, 0, 'f', 3)
                       .arg(100 * t.measured.neesShare, 0, 'f', 0));
}

void TuneDialog::finish() {
  thread_->deleteLater();
  thread_ = nullptr;
  startButton_->setEnabled(true);
  cancelButton_->setEnabled(false);
  error_ = pendingError_;
  if (!error_.isEmpty()) {
    status_->setText(
        tr("<span style='color:#b00'>Cannot tune: %1</span>").arg(error_.toHtmlEscaped()));
    emit tuningFinished();
    return;
  }
  result_ = pending_;
  if (!result_ || result_->chosen < 0) {
    status_->setText(tr("Cancelled before the first trial ended."));
    emit tuningFinished();
    return;
  }
  const auto& r = *result_;
  const auto& best = r.search.trials[r.chosen];
  const auto& first = r.search.trials.front();
  QString text = tr("%1 trials%2. Best: trial %3, position RMSE %4 m (start %5), NEES in band "
                    "%6 % (start %7 %).")
                     .arg(r.search.trials.size())
                     .arg(r.cancelled ? tr(" (cancelled)") : QString())
                     .arg(r.chosen + 1)
                     .arg(best.measured.posRmse, 0, 'f', 3)
                     .arg(first.measured.posRmse, 0, 'f', 3)
                     .arg(100 * best.measured.neesShare, 0, 'f', 0)
                     .arg(100 * first.measured.neesShare, 0, 'f', 0);
  for (std::size_t i = 0; i < r.params.size(); ++i)
    text += QStringLiteral("<br>%1 = %2 (was %3)")
                .arg(QString::fromStdString(r.params[i].path))
                .arg(best.values[i], 0, 'g', 4)
                .arg(r.start[i], 0, 'g', 4);
  if (!best.feasible) text += tr("<br>No trial reached the NEES floor.");
  const auto& v = r.validation;
  if (v.best >= 0) {
    const auto& m = v.measured[static_cast<std::size_t>(v.best)];
    text += tr("<br>Chosen on %1 validation episodes among trials %2: position RMSE %3 m, NEES "
               "in band %4 % there.")
                .arg(validation_->value())
                .arg([&] {
                  QStringList l;
                  for (int k : v.trials) l << QString::number(k + 1);
                  return l.join(", ");
                }())
                .arg(m.measured.posRmse, 0, 'f', 3)
                .arg(100 * m.measured.neesShare, 0, 'f', 0);
  }
  status_->setText(text);
  adjustSize();  // the value list below the summary
  applyButton_->setEnabled(true);
  emit tuningFinished();
}

Tuning TuneDialog::tunedTuning() const {
  if (!result_ || result_->chosen < 0) return current_;
  Tuning t = result_->best;  // the estimator searched; the actuation is the world's, kept
  t.actuation = current_.actuation;
  return t;
}

}  // namespace toponav::widgets
