#include "widgets/timeline_bar.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSlider>
#include <QToolButton>
#include <algorithm>

namespace toponav::widgets {

TimelineBar::TimelineBar(QWidget* parent) : QWidget(parent) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(6, 2, 6, 2);
  back_ = new QToolButton(this);
  back_->setArrowType(Qt::LeftArrow);
  back_->setToolTip(tr("One step back in the history"));
  forward_ = new QToolButton(this);
  forward_->setArrowType(Qt::RightArrow);
  forward_->setToolTip(tr("One step forward in the history"));
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setObjectName("timelineSlider");
  slider_->setRange(0, 0);
  // Keys stay with the window's shortcuts (Space steps the episode).
  slider_->setFocusPolicy(Qt::NoFocus);
  slider_->setToolTip(tr("Steps of this episode; drag (while paused) to look back"));
  label_ = new QLabel(this);
  label_->setMinimumWidth(120);
  branch_ = new QPushButton(tr("Branch here"), this);
  branch_->setFocusPolicy(Qt::NoFocus);
  branch_->setToolTip(
      tr("Re-simulate this episode up to the shown step and continue from there; the panel's "
         "tuning applies from the next step (the later tuning changes are dropped)"));
  for (QWidget* w : {static_cast<QWidget*>(back_), static_cast<QWidget*>(forward_)})
    w->setFocusPolicy(Qt::NoFocus);
  row->addWidget(new QLabel(tr("Timeline"), this));
  row->addWidget(back_);
  row->addWidget(slider_, 1);
  row->addWidget(forward_);
  row->addWidget(label_);
  row->addWidget(branch_);
  connect(slider_, &QSlider::valueChanged, this, [this](int k) {
    updateState();
    emit stepChosen(k);
  });
  connect(back_, &QToolButton::clicked, this, [this] { showStep(step() - 1); });
  connect(forward_, &QToolButton::clicked, this, [this] { showStep(step() + 1); });
  connect(branch_, &QPushButton::clicked, this, [this] { emit branchRequested(step()); });
  updateState();
}

int TimelineBar::step() const { return slider_->value(); }

void TimelineBar::setPinnedLength(int steps) {
  pinned_ = steps;
  updateState();
}

void TimelineBar::setLastStep(int last, bool follow) {
  follow = follow || live() || running_;
  last_ = std::max(0, last);
  {
    // Following is not a choice of the user: no stepChosen().
    const QSignalBlocker block(slider_);
    slider_->setMaximum(last_);
    if (follow) slider_->setValue(last_);
  }
  updateState();
}

void TimelineBar::setRunning(bool running) {
  running_ = running;
  if (running && !live()) showStep(last_);
  updateState();
}

void TimelineBar::showStep(int k) { slider_->setValue(std::clamp(k, 0, last_)); }

void TimelineBar::updateState() {
  const int k = step();
  slider_->setEnabled(!running_);
  back_->setEnabled(!running_ && k > 0);
  forward_->setEnabled(!running_ && k < last_);
  branch_->setEnabled(!running_ && k < last_);
  QString text = k == last_ ? tr("step %1 (live)").arg(k) : tr("step %1 of %2").arg(k).arg(last_);
  if (pinned_ >= 0) text = tr("B: %1 · A: %2 steps").arg(text).arg(pinned_);
  label_->setText(text);
}

}  // namespace toponav::widgets
