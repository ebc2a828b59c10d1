#pragma once
// The agent's camera: RGB, depth or the instance mask of the newest snapshot.

#include <QWidget>

#include "widgets/snapshot.h"

class QComboBox;
class QLabel;

namespace toponav::widgets {

class OnboardView : public QWidget {
  Q_OBJECT
 public:
  enum class Channel { Rgb, Depth, Ids };
  explicit OnboardView(QWidget* parent = nullptr);
  void setChannel(Channel c);
  Channel channel() const { return channel_; }

 public slots:
  void show(toponav::widgets::SnapshotPtr snapshot);

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  const QImage* image() const;
  SnapshotPtr snap_;
  Channel channel_ = Channel::Rgb;
  QComboBox* chooser_ = nullptr;
};

}  // namespace toponav::widgets
