#include "widgets/onboard_view.h"

#include <QComboBox>
#include <QPainter>
#include <QVBoxLayout>

namespace toponav::widgets {

OnboardView::OnboardView(QWidget* parent) : QWidget(parent) {
  chooser_ = new QComboBox(this);
  chooser_->addItems({tr("RGB"), tr("Depth"), tr("Instance ids")});
  connect(chooser_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { setChannel(static_cast<Channel>(i)); });
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(chooser_, 0, Qt::AlignLeft);
  layout->addStretch(1);
  setMinimumSize(260, 290);
}

void OnboardView::setChannel(Channel c) {
  channel_ = c;
  chooser_->setCurrentIndex(static_cast<int>(c));
  update();
}

void OnboardView::show(SnapshotPtr snapshot) {
  snap_ = std::move(snapshot);
  update();
}

const QImage* OnboardView::image() const {
  if (!snap_) return nullptr;
  switch (channel_) {
    case Channel::Rgb:
      return &snap_->rgb;
    case Channel::Depth:
      return &snap_->depth;
    case Channel::Ids:
      return &snap_->ids;
  }
  return nullptr;
}

void OnboardView::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), palette().window());
  const QRect area = rect().adjusted(4, chooser_->height() + 8, -4, -4);
  const QImage* img = image();
  if (!img || img->isNull()) {
    p.drawText(area, Qt::AlignCenter, tr("No view yet"));
    return;
  }
  const QSize s = img->size().scaled(area.size(), Qt::KeepAspectRatio);
  const QRect target(area.x() + (area.width() - s.width()) / 2, area.y(), s.width(), s.height());
  p.drawImage(target, *img);
  if (snap_->collided) {
    p.setPen(QPen(Qt::red, 3));
    p.drawRect(target.adjusted(1, 1, -2, -2));
  }
}

}  // namespace toponav::widgets
