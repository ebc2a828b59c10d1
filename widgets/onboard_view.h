#pragma once
// The agent's camera: RGB, depth or the instance mask of the newest snapshot, with overlays:
// this frame's ORB keypoints (re-found anchors used by Kabsch vs. new ones) and the running
// macro's homing target (its mask's box, or its map position projected through the estimate).

#include <QWidget>

#include "widgets/snapshot.h"

class QCheckBox;
class QComboBox;

namespace toponav::widgets {

class OnboardView : public QWidget {
  Q_OBJECT
 public:
  enum class Channel { Rgb, Depth, Ids };
  explicit OnboardView(QWidget* parent = nullptr);
  void setChannel(Channel c);
  void setOverlays(bool on);
  /// The shown channel at the camera's resolution, with the overlays if they are on (null
  /// before the first snapshot): what Export writes.
  QImage frame() const;

 public slots:
  void show(toponav::widgets::SnapshotPtr snapshot);

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  const QImage* image() const;
  void paintOverlays(QPainter& p, const QRect& target) const;
  SnapshotPtr snap_;
  Channel channel_ = Channel::Rgb;
  bool overlays_ = true;
  QComboBox* chooser_ = nullptr;
  QCheckBox* overlayBox_ = nullptr;
};

}  // namespace toponav::widgets
