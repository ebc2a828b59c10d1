#pragma once
// The tuning dock: live parameters (actuation noise, EKF process noise and gate, measurement
// noise, map-write thresholds) that apply from the next step of the running episode, and the
// next episode's setting (scene, image size, condition, task, policy, seed, budget), which
// applies at the next episode. Every live field has the object name of its JSON path in Tuning
// (e.g. "ekf.gateChi2") so that tests and settings can address it.

#include <QString>
#include <QWidget>
#include <functional>
#include <vector>

#include "widgets/snapshot.h"
#include "widgets/tuning.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QFormLayout;
class QSpinBox;

namespace toponav::widgets {

class TuningPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TuningPanel(QWidget* parent = nullptr);

  Tuning tuning() const;
  /// Shows `t` without emitting tuningChanged().
  void setTuning(const Tuning& t);
  /// The live field for a JSON path ("actuation.turnNoiseSdDeg"), or null.
  QDoubleSpinBox* field(const QString& path) const;

  EpisodeSettings settings() const;
  /// Unknown condition / task names are shown as they are (the worker reports them).
  void setSettings(const EpisodeSettings& s);
  QString scene() const;
  void setScene(const QString& scene);
  /// The level to load next: an id, or empty for the home's default.
  QString level() const;
  /// Lists the loaded home's levels after "default"; `loaded` (an index) is marked. A choice
  /// that is still among them stays selected. Empty lists: a home without levels.
  void setLevels(const QStringList& ids, const QStringList& labels, int loaded);
  int imageSize() const;
  void setImageSize(int px);
  quint64 seed() const;
  void setSeed(quint64 seed);
  /// Selects (and adds, if new) a checkpoint as the policy.
  void setCheckpoint(const QString& dir);

 signals:
  /// A live value was changed by the user.
  void tuningChanged(const toponav::widgets::Tuning& t);

 private:
  struct Live {
    QString path;
    double scale;  ///< shown value = stored value × scale (radians shown in degrees)
    std::function<double&(Tuning&)> ref;
    QDoubleSpinBox* box;
  };
  QWidget* buildLive();
  QWidget* buildEpisode();
  void addLive(QFormLayout* form, const QString& path, const QString& label, const QString& unit,
               double scale, double max, int decimals, std::function<double&(Tuning&)> ref);
  void chooseCheckpoint();
  void chooseSceneFile();

  Tuning base_;  ///< fields without a widget keep these values
  std::vector<Live> live_;
  QSpinBox* maxSteps_ = nullptr;
  QCheckBox* ageRule_ = nullptr;
  QComboBox* scene_ = nullptr;
  QComboBox* level_ = nullptr;
  QSpinBox* size_ = nullptr;
  QComboBox* condition_ = nullptr;
  QComboBox* task_ = nullptr;
  QComboBox* policy_ = nullptr;
  QSpinBox* seed_ = nullptr;
  QSpinBox* budget_ = nullptr;
};

}  // namespace toponav::widgets
