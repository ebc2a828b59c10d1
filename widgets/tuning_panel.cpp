#include "widgets/tuning_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "core/assets/home_loader.h"
#include "core/common/pose2.h"
#include "core/experiment/noise_search.h"
#include "core/experiment/task.h"
#include "widgets/enum_choices.h"

namespace toponav::widgets {

namespace {
const double kDeg = 180.0 / M_PI;

/// The declared range of a live-tuning field, so the box never offers a value the run would
/// refuse.
Range declaredRange(const QString& path) {
  return experiment::tuningFieldRange(path.toStdString()).value_or(Range::atLeast(0));
}

QComboBox* combo(QWidget* parent, const QStringList& items) {
  auto* c = new QComboBox(parent);
  c->addItems(items);
  c->setFocusPolicy(Qt::ClickFocus);  // keep Space for stepping
  // Long names (scenes, checkpoints) must not widen the dock beyond its width.
  c->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  c->setMinimumContentsLength(6);
  return c;
}

void pick(QComboBox* c, const QString& v) {
  const int i = c->findText(v);
  if (i < 0) c->addItem(v);
  c->setCurrentIndex(i < 0 ? c->count() - 1 : i);
}

QString policyLabel(const QString& p) {
  return p == "oracle" || p == "random"
             ? p
             : QStringLiteral("checkpoint %1").arg(QFileInfo(p).fileName());
}
}  // namespace

TuningPanel::TuningPanel(QWidget* parent) : QWidget(parent) {
  auto* inner = new QWidget;
  auto* col = new QVBoxLayout(inner);
  col->setContentsMargins(4, 4, 4, 4);
  col->addWidget(buildLive());
  col->addWidget(buildEpisode());
  col->addStretch(1);
  auto* scroll = new QScrollArea(this);
  scroll->setWidget(inner);
  scroll->setWidgetResizable(true);
  scroll->setFrameShape(QFrame::NoFrame);
  scroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(0, 0, 0, 0);
  outer->addWidget(scroll);
  setTuning(Tuning{});
}

void TuningPanel::addLive(QFormLayout* form, const QString& path, const QString& label,
                          const QString& unit, double scale, double max, int decimals,
                          std::function<double&(Tuning&)> ref) {
  auto* box = new QDoubleSpinBox(this);
  box->setObjectName(path);
  const Range r = declaredRange(path);
  const double tick = std::pow(10.0, -decimals);
  const double lo = std::isfinite(r.lo) ? r.lo * scale + (r.loOpen ? tick : 0.0) : 0.0;
  box->setRange(std::max(0.0, lo), std::isfinite(r.hi) ? std::min(max, r.hi * scale) : max);
  box->setDecimals(decimals);
  box->setSingleStep(std::pow(10.0, -decimals + 1) / 2);
  box->setSuffix(unit.isEmpty() ? QString() : QStringLiteral(" ") + unit);
  box->setKeyboardTracking(false);  // one change per edit, not per typed digit
  box->setMinimumWidth(70);
  box->setFocusPolicy(Qt::ClickFocus);
  box->setToolTip(path);
  form->addRow(label, box);
  live_.push_back({path, scale, std::move(ref), box});
  connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this] { emit tuningChanged(tuning()); });
}

QWidget* TuningPanel::buildLive() {
  auto* group = new QGroupBox(tr("Live — from the next step"), this);
  auto* form = new QFormLayout(group);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  auto section = [&](const QString& t) {
    auto* l = new QLabel(QStringLiteral("<b>%1</b>").arg(t), group);
    form->addRow(l);
  };
  section(tr("Actuation noise (sd)"));
  addLive(form, "actuation.turnNoiseSdDeg", tr("turn"), "°", 1, 30, 2,
          [](Tuning& t) -> double& { return t.actuation.turnNoiseSdDeg; });
  addLive(form, "actuation.forwardNoiseSd", tr("forward"), "m", 1, 1, 3,
          [](Tuning& t) -> double& { return t.actuation.forwardNoiseSd; });
  addLive(form, "actuation.slipNoiseSd", tr("slip"), "m", 1, 1, 3,
          [](Tuning& t) -> double& { return t.actuation.slipNoiseSd; });
  section(tr("EKF process noise (sd)"));
  addLive(form, "ekf.forwardSd", tr("forward"), "m", 1, 1, 3,
          [](Tuning& t) -> double& { return t.ekf.forwardSd; });
  addLive(form, "ekf.slipSd", tr("slip"), "m", 1, 1, 3,
          [](Tuning& t) -> double& { return t.ekf.slipSd; });
  addLive(form, "ekf.turnSd", tr("turn"), "°", kDeg, 30, 2,
          [](Tuning& t) -> double& { return t.ekf.turnSd; });
  addLive(form, "ekf.noiseInflation", tr("inflation"), "×", 1, 20, 2,
          [](Tuning& t) -> double& { return t.ekf.noiseInflation; });
  section(tr("Measurement noise (Kabsch)"));
  addLive(form, "kabsch.sigmaFloor", tr("σ floor"), "m", 1, 5, 3,
          [](Tuning& t) -> double& { return t.kabsch.sigmaFloor; });
  addLive(form, "kabsch.residualGain", tr("σ per m residual"), "", 1, 20, 2,
          [](Tuning& t) -> double& { return t.kabsch.residualGain; });
  addLive(form, "kabsch.minYawSd", tr("min yaw σ"), "°", kDeg, 30, 2,
          [](Tuning& t) -> double& { return t.kabsch.minYawSd; });
  addLive(form, "kabsch.anchorErrorScale", tr("anchors' error (Full-Plus)"), "×", 1, 100, 2,
          [](Tuning& t) -> double& { return t.kabsch.anchorErrorScale; });
  section(tr("Depth odometry (Full-Plus)"));
  addLive(form, "odometry.covarianceScale", tr("covariance"), "×", 1, 1e3, 2,
          [](Tuning& t) -> double& { return t.odometry.covarianceScale; });
  addLive(form, "odometry.maxRms", tr("fit RMS ≤"), "m", 1, 1, 3,
          [](Tuning& t) -> double& { return t.odometry.maxRms; });
  section(tr("EKF gate"));
  addLive(form, "ekf.gateChi2", tr("Mahalanobis d² ≤"), "", 1, 1e6, 2,
          [](Tuning& t) -> double& { return t.ekf.gateChi2; });
  section(tr("Map-write gate"));
  maxSteps_ = new QSpinBox(group);
  maxSteps_->setObjectName("gate.maxStepsSinceAccepted");
  maxSteps_->setRange(0, 100000);
  maxSteps_->setSuffix(tr(" steps"));
  maxSteps_->setKeyboardTracking(false);
  maxSteps_->setFocusPolicy(Qt::ClickFocus);
  maxSteps_->setToolTip(tr("Full's age rule; Full-Plus keeps it only with the box below"));
  form->addRow(tr("since accepted ≤"), maxSteps_);
  connect(maxSteps_, qOverload<int>(&QSpinBox::valueChanged), this,
          [this] { emit tuningChanged(tuning()); });
  ageRule_ = new QCheckBox(tr("Full-Plus keeps the age rule"), group);
  ageRule_->setObjectName("gate.fullPlusAgeRule");
  ageRule_->setFocusPolicy(Qt::ClickFocus);
  ageRule_->setToolTip(tr("Off (default): Full-Plus's gate judges the covariance alone"));
  form->addRow(ageRule_);
  connect(ageRule_, &QCheckBox::toggled, this, [this] { emit tuningChanged(tuning()); });
  addLive(form, "gate.maxPositionVariance", tr("position var ≤"), "m²", 1, 100, 3,
          [](Tuning& t) -> double& { return t.gate.maxPositionVariance; });
  addLive(form, "gate.maxYawVariance", tr("yaw var ≤"), "rad²", 1, 10, 3,
          [](Tuning& t) -> double& { return t.gate.maxYawVariance; });
  auto* defaults = new QPushButton(tr("Defaults"), group);
  defaults->setFocusPolicy(Qt::ClickFocus);
  connect(defaults, &QPushButton::clicked, this, [this] {
    setTuning(Tuning{});
    emit tuningChanged(tuning());
  });
  form->addRow(defaults);
  return group;
}

QWidget* TuningPanel::buildEpisode() {
  auto* group = new QGroupBox(tr("Next episode (N)"), this);
  auto* form = new QFormLayout(group);
  form->setFieldGrowthPolicy(QFormLayout::AllNonFixedFieldsGrow);
  auto withButton = [&](QWidget* w, const QString& tip, auto slot) {
    auto* row = new QWidget(group);
    auto* h = new QHBoxLayout(row);
    h->setContentsMargins(0, 0, 0, 0);
    h->addWidget(w, 1);
    auto* b = new QToolButton(row);
    b->setText(QStringLiteral("…"));
    b->setToolTip(tip);
    b->setFocusPolicy(Qt::ClickFocus);
    connect(b, &QToolButton::clicked, this, slot);
    h->addWidget(b);
    return row;
  };
  QStringList homes;
  for (const auto& n : assets::exampleHomeNames()) homes << QString::fromStdString(n);
  scene_ = combo(group, homes);
  scene_->setObjectName("scene");
  scene_->setEditable(true);
  scene_->setInsertPolicy(QComboBox::NoInsert);
  pick(scene_, "2BedroomApartment");  // the command line's default
  form->addRow(tr("scene"), withButton(scene_, tr("Open a .sh3d or Home.xml file"),
                                       [this] { chooseSceneFile(); }));
  level_ = new QComboBox(group);
  level_->setObjectName("level");
  level_->setFocusPolicy(Qt::ClickFocus);
  level_->setToolTip(tr("Level of a multi-level home (sim.home.level); New episode loads it"));
  form->addRow(tr("level"), level_);
  setLevels({}, {}, -1);
  connect(scene_, &QComboBox::currentTextChanged, this, [this] { setLevels({}, {}, -1); });
  size_ = new QSpinBox(group);
  size_->setObjectName("imageSize");
  size_->setRange(16, 2048);
  size_->setValue(256);
  size_->setSuffix(tr(" px"));
  size_->setFocusPolicy(Qt::ClickFocus);
  form->addRow(tr("image size"), size_);
  condition_ = combo(group, enumChoices<localization::PoseCondition>());
  condition_->setObjectName("condition");
  form->addRow(tr("condition"), condition_);
  task_ = combo(group, enumChoices<experiment::TaskType>());
  task_->setObjectName("task");
  form->addRow(tr("task"), task_);
  policy_ = new QComboBox(group);
  policy_->setObjectName("policy");
  policy_->setFocusPolicy(Qt::ClickFocus);
  policy_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  policy_->setMinimumContentsLength(6);
  policy_->addItem("oracle", "oracle");
  policy_->addItem("random", "random");
  form->addRow(tr("policy"), withButton(policy_, tr("Choose a checkpoint directory"),
                                        [this] { chooseCheckpoint(); }));
  seed_ = new QSpinBox(group);
  seed_->setObjectName("seed");
  seed_->setRange(0, 2147483647);
  seed_->setFocusPolicy(Qt::ClickFocus);
  form->addRow(tr("seed"), seed_);
  budget_ = new QSpinBox(group);
  budget_->setObjectName("stepBudget");
  budget_->setRange(1, 1000000);
  budget_->setValue(10000);
  budget_->setSuffix(tr(" steps"));
  budget_->setFocusPolicy(Qt::ClickFocus);
  form->addRow(tr("budget"), budget_);
  return group;
}

Tuning TuningPanel::tuning() const {
  Tuning t = base_;
  for (const Live& f : live_) f.ref(t) = f.box->value() / f.scale;
  t.gate.maxStepsSinceAccepted = maxSteps_->value();
  t.gate.fullPlusAgeRule = ageRule_->isChecked();
  return t;
}

void TuningPanel::setTuning(const Tuning& t) {
  base_ = t;
  for (Live& f : live_) {
    const QSignalBlocker block(f.box);
    f.box->setValue(f.ref(base_) * f.scale);
  }
  const QSignalBlocker block(maxSteps_);
  maxSteps_->setValue(t.gate.maxStepsSinceAccepted);
  const QSignalBlocker blockAge(ageRule_);
  ageRule_->setChecked(t.gate.fullPlusAgeRule);
}

QDoubleSpinBox* TuningPanel::field(const QString& path) const {
  for (const Live& f : live_)
    if (f.path == path) return f.box;
  return nullptr;
}

EpisodeSettings TuningPanel::settings() const {
  EpisodeSettings s;
  s.condition = condition_->currentText().toStdString();
  s.task = task_->currentText().toStdString();
  s.policy = policy_->currentData().toString().toStdString();
  s.stepBudget = budget_->value();
  return s;
}

void TuningPanel::setSettings(const EpisodeSettings& s) {
  pick(condition_, QString::fromStdString(s.condition));
  pick(task_, QString::fromStdString(s.task));
  setCheckpoint(QString::fromStdString(s.policy));
  budget_->setValue(s.stepBudget);
}

void TuningPanel::setCheckpoint(const QString& p) {
  int i = policy_->findData(p);
  if (i < 0) {
    policy_->addItem(policyLabel(p), p);
    i = policy_->count() - 1;
    policy_->setItemData(i, p, Qt::ToolTipRole);
  }
  policy_->setCurrentIndex(i);
}

QString TuningPanel::scene() const { return scene_->currentText(); }
void TuningPanel::setScene(const QString& s) { pick(scene_, s); }
QString TuningPanel::level() const { return level_->currentData().toString(); }
void TuningPanel::setLevels(const QStringList& ids, const QStringList& labels, int loaded) {
  const QString chosen = level();
  level_->clear();
  const QString def = loaded >= 0 && loaded < labels.size() && chosen.isEmpty()
                          ? tr("default: %1").arg(labels[loaded])
                          : tr("default");
  level_->addItem(def, QString());
  for (int i = 0; i < ids.size() && i < labels.size(); ++i)
    level_->addItem(i == loaded ? tr("%1 (loaded)").arg(labels[i]) : labels[i], ids[i]);
  const int keep = level_->findData(chosen);
  level_->setCurrentIndex(keep >= 0 ? keep : 0);
  level_->setEnabled(!ids.isEmpty());
}
int TuningPanel::imageSize() const { return size_->value(); }
void TuningPanel::setImageSize(int px) { size_->setValue(px); }
quint64 TuningPanel::seed() const { return static_cast<quint64>(seed_->value()); }
void TuningPanel::setSeed(quint64 s) {
  seed_->setValue(static_cast<int>(std::min<quint64>(s, 2147483647u)));
}

void TuningPanel::chooseCheckpoint() {
  const QString dir =
      QFileDialog::getExistingDirectory(this, tr("Policy checkpoint directory (policy.json)"));
  if (!dir.isEmpty()) setCheckpoint(dir);
}

void TuningPanel::chooseSceneFile() {
  const QString f = QFileDialog::getOpenFileName(this, tr("Open a home"), QString(),
                                                 tr("Sweet Home 3D (*.sh3d Home.xml *.xml)"));
  if (!f.isEmpty()) setScene(f);
}

}  // namespace toponav::widgets
