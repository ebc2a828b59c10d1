#include "widgets/onboard_view.h"

#include <QCheckBox>
#include <QComboBox>
#include <QHBoxLayout>
#include <QPainter>
#include <QVBoxLayout>

namespace toponav::widgets {

namespace {
const QColor kMatched(40, 230, 90);  // re-found anchor, used by Kabsch
const QColor kNew(255, 60, 200);     // no anchor yet
const QColor kHoming(255, 210, 0);   // the macro's target
}  // namespace

OnboardView::OnboardView(QWidget* parent) : QWidget(parent) {
  chooser_ = new QComboBox(this);
  chooser_->addItems({tr("RGB"), tr("Depth"), tr("Instance ids")});
  chooser_->setFocusPolicy(Qt::ClickFocus);
  connect(chooser_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { setChannel(static_cast<Channel>(i)); });
  overlayBox_ = new QCheckBox(tr("keypoints + target"), this);
  overlayBox_->setChecked(true);
  overlayBox_->setFocusPolicy(Qt::ClickFocus);
  connect(overlayBox_, &QCheckBox::toggled, this, &OnboardView::setOverlays);
  auto* row = new QHBoxLayout;
  row->addWidget(chooser_);
  row->addWidget(overlayBox_);
  row->addStretch(1);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(row);
  layout->addStretch(1);
  setMinimumSize(260, 310);
}

void OnboardView::setChannel(Channel c) {
  channel_ = c;
  chooser_->setCurrentIndex(static_cast<int>(c));
  update();
}

void OnboardView::setOverlays(bool on) {
  overlays_ = on;
  overlayBox_->setChecked(on);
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
  const int top = chooser_->geometry().bottom() + 6;
  const int legend = overlays_ ? 2 * fontMetrics().height() + 8 : 0;
  const QRect area = rect().adjusted(4, top, -4, -4 - legend);
  const QImage* img = image();
  if (!img || img->isNull()) {
    p.drawText(area, Qt::AlignCenter, tr("No view yet"));
    return;
  }
  const QSize s = img->size().scaled(area.size(), Qt::KeepAspectRatio);
  const QRect target(area.x() + (area.width() - s.width()) / 2, area.y(), s.width(), s.height());
  p.drawImage(target, *img);
  if (overlays_) paintOverlays(p, target);
  if (snap_->collided) {
    p.setPen(QPen(Qt::red, 3));
    p.drawRect(target.adjusted(1, 1, -2, -2));
  }
}

QImage OnboardView::frame() const {
  const QImage* img = image();
  if (!img || img->isNull()) return {};
  QImage out = img->convertToFormat(QImage::Format_RGB32);
  QPainter p(&out);
  if (overlays_) paintOverlays(p, out.rect());
  if (snap_->collided) {
    p.setPen(QPen(Qt::red, 1));
    p.drawRect(out.rect().adjusted(0, 0, -1, -1));
  }
  return out;
}

void OnboardView::paintOverlays(QPainter& p, const QRect& target) const {
  const FrameSnapshot& s = *snap_;
  if (s.rgb.isNull()) return;
  const double sx = double(target.width()) / s.rgb.width();
  const double sy = double(target.height()) / s.rgb.height();
  // Pixel centres: keypoint (u, v) is the centre of pixel (u, v).
  auto at = [&](double u, double v) {
    return QPointF(target.x() + (u + 0.5) * sx, target.y() + (v + 0.5) * sy);
  };
  p.save();
  p.setRenderHint(QPainter::Antialiasing);
  p.setClipRect(target);
  const double r = std::max(2.0, std::min(sx, sy) * 1.5);
  int matched = 0;
  for (const KeypointView& k : s.keypoints) {
    matched += k.matched;
    p.setPen(QPen(k.matched ? kMatched : kNew, k.matched ? 1.8 : 1.2));
    p.setBrush(Qt::NoBrush);
    p.drawEllipse(at(k.u, k.v), r, r);
  }
  const HomingView& h = s.homing;
  if (h.id && (h.visible || h.projected)) {
    p.setPen(QPen(kHoming, 2));
    QPointF label;
    if (h.visible) {
      const QRectF box(QPointF(target.x() + h.x0 * sx, target.y() + h.y0 * sy),
                       QPointF(target.x() + h.x1 * sx, target.y() + h.y1 * sy));
      p.drawRect(box.adjusted(1, 1, -1, -1));
      label = box.topLeft() + QPointF(3, 12);
    } else {
      const QPointF c = at(h.u, h.v);
      p.setPen(QPen(kHoming, 2, Qt::DashLine));
      p.drawEllipse(c, 10, 10);
      p.drawLine(c - QPointF(14, 0), c + QPointF(14, 0));
      p.drawLine(c - QPointF(0, 14), c + QPointF(0, 14));
      label = c + QPointF(12, -12);
    }
    p.drawText(label, tr("target %1%2").arg(h.id).arg(h.visible ? QString() : tr(" (map)")));
  }
  p.restore();
  // Legend under the image, wrapped to its width.
  int y = target.bottom() + fontMetrics().ascent() + 4;
  int x = target.x();
  auto key = [&](const QColor& c, const QString& text) {
    if (x > target.x() && x + 13 + fontMetrics().horizontalAdvance(text) > target.right()) {
      x = target.x();
      y += fontMetrics().height() + 2;
    }
    p.setPen(QPen(c, 2));
    p.drawEllipse(QPointF(x + 5, y - fontMetrics().ascent() / 2.0 + 1), 4, 4);
    p.setPen(palette().color(QPalette::WindowText));
    p.drawText(x + 13, y, text);
    x += 13 + fontMetrics().horizontalAdvance(text) + 12;
  };
  key(kMatched, tr("re-found %1").arg(matched));
  key(kNew, tr("new %1").arg(static_cast<int>(s.keypoints.size()) - matched));
  if (h.id) {
    key(kHoming, h.visible     ? tr("homing on %1 (in view)").arg(h.id)
                 : h.projected ? tr("homing on %1 (map position)").arg(h.id)
                               : tr("homing on %1 (not in view)").arg(h.id));
  }
}

}  // namespace toponav::widgets
