#include "core/localization/localizer.h"

#include <algorithm>
#include <map>
#include <numeric>

#include "core/common/check.h"

namespace toponav::localization {

namespace {

/// Camera frame (x right, y down, z forward) to the agent's Pose2-local ground plane
/// (x right, z backward).
Vec2 groundLocal(const double cam[3]) { return {cam[0], -cam[2]}; }

bool usesVision(PoseCondition c) { return usesFilterUpdate(c) || c == PoseCondition::NoEkf; }

EkfConfig effectiveEkf(const LocalizerConfig& c, PoseCondition condition) {
  EkfConfig e = c.ekf;
  if (condition == PoseCondition::FullPlus) e.bumpSensor = true;
  return e;
}

}  // namespace

namespace {
const LocalizerConfig& checked(const LocalizerConfig& c) {
  checkRanges(c, "localizer");  // before any part is built from it
  return c;
}
}  // namespace

Localizer::Localizer(const LocalizerConfig& config, PoseCondition condition,
                     const ActionSpace& actions)
    : config_(checked(config)),
      condition_(condition),
      actions_(actions),
      filter_(makePoseFilter(config.filter, effectiveEkf(config, condition))),
      orb_(config.orb),
      bank_(config.orb),
      gate_(config.gate),
      recovery_(config.recovery) {
  setConfig(config);
  reset();
}

Localizer::~Localizer() = default;

void Localizer::setConfig(const LocalizerConfig& c) {
  checkRanges(c, "localizer");
  if (c.filter != config_.filter) {  // a new kind of filter takes over the belief
    auto f = makePoseFilter(c.filter, effectiveEkf(c, condition_));
    f->reset(filter_->pose(), filter_->covariance());
    filter_ = std::move(f);
  }
  config_ = c;
  filter_->setConfig(effectiveEkf(c, condition_));
  recovery_.setConfig(c.recovery);
  MapWriteGateConfig g = c.gate;
  g.alwaysOpen = g.alwaysOpen || !usesVision(condition_);
  gate_.setConfig(g);
  gate_.setAgeRule(condition_ != PoseCondition::FullPlus || g.fullPlusAgeRule);
}

void Localizer::reset() {
  filter_->reset(Pose2());
  bank_.clear();
  gate_.reset();
  recovery_.reset();
  held_ = Pose2();
  scan_ = DepthScan{};
  origins_.clear();
  mapShare_.setZero();
  frame_ = 0;
  kps_.clear();
  matched_.clear();
  last_ = LocalizationStep{};
  last_.trustworthy = gate_.open();
}

const LocalizationStep& Localizer::observeStart(const Observation& obs, const Pose2* truth) {
  return step(Action::Found, obs, truth);
}

const LocalizationStep& Localizer::step(Action commanded, const Observation& obs,
                                        const Pose2* truth) {
  ++frame_;
  LocalizationStep s;
  switch (condition_) {
    case PoseCondition::GtPose:
      TOPONAV_ASSERT_MSG(truth, "GT-Pose needs the true pose");
      s.estimate = *truth;
      break;
    case PoseCondition::MotionOnly:
    case PoseCondition::Full:
    case PoseCondition::FullPlus:
      s.odometry = predict(commanded, obs);
      s.estimate = filter_->pose();
      s.covariance = filter_->covariance();
      break;
    case PoseCondition::NoEkf:
      s.estimate = held_;
      s.covariance = last_.covariance;
      break;
  }
  last_ = s;
  if (usesVision(condition_)) measure(obs);
  gate_.update(last_.accepted || last_.recovered, last_.covariance);
  last_.trustworthy = gate_.open();
  // Full-Plus reports its error against the truth: the filter's, relative to the map it last
  // measured against, plus that map's own (anchor_error.h).
  if (condition_ == PoseCondition::FullPlus) last_.covariance += mapShare_;
  // Extend the banks only while the pose is trustworthy (anchors are never moved later).
  if (usesVision(condition_) && gate_.open()) extendBanks();
  return last_;
}

bool Localizer::predict(Action commanded, const Observation& obs) {
  const Motion m{actions_.forward(commanded), actions_.turn(commanded)};
  const bool odometry = condition_ == PoseCondition::FullPlus && config_.odometry.enabled;
  DepthScan scan = odometry ? extractScan(obs, config_.odometry) : DepthScan{};
  OdometryResult o;
  if (odometry && commanded != Action::Found)
    o = matchScans(scan_, scan, commandedBodyMotion(filter_->config(), m, obs.collided),
                   config_.odometry);
  if (o.valid)
    filter_->predictRelative(o.motion.delta, o.motion.covariance);
  else if (commanded != Action::Found)
    filter_->predict(m, obs.collided);
  scan_ = std::move(scan);
  return o.valid;
}

void Localizer::measure(const Observation& obs) {
  kps_ = orb_.extract(obs);
  const std::vector<Keypoint>& kps = kps_;
  last_.keypoints = static_cast<int>(kps.size());
  // Keypoints grouped by object (ascending id, frame order inside a group), one sort instead of
  // a map of vectors per frame.
  std::vector<int> order(kps.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return kps[a].object != kps[b].object ? kps[a].object < kps[b].object : a < b;
  });

  std::vector<Correspondence> pairs;
  std::vector<std::uint32_t> pairObjects;
  matched_.assign(kps.size(), 0);
  std::vector<const Keypoint*> list;
  list.reserve(kps.size());
  for (std::size_t g = 0; g < order.size();) {
    const std::uint32_t id = kps[order[g]].object;
    std::size_t end = g;
    list.clear();
    while (end < order.size() && kps[order[end]].object == id) list.push_back(&kps[order[end++]]);
    const auto ms = bank_.match(id, list, frame_);
    if (!ms.empty()) ++last_.objectsMatched;
    const std::vector<Anchor>& anchors = bank_.anchors(id);
    for (const Match& mm : ms) {
      const Anchor& a = anchors[mm.anchor];
      pairs.push_back({groundLocal(list[mm.keypoint]->camera), {a.map[0], a.map[2]}});
      pairObjects.push_back(id);
      matched_[order[g + mm.keypoint]] = 1;
    }
    g = end;
  }
  last_.matches = static_cast<int>(pairs.size());

  const KabschResult k = estimatePose(pairs, config_.kabsch);
  if (k.valid) {
    last_.measured = true;
    last_.measurement = k.pose;
    last_.rmsResidual = k.rmsResidual;
    if (usesFilterUpdate(condition_)) {
      const Pose2 before = filter_->pose();
      const Eigen::Matrix3d beforeCov = filter_->covariance();
      const bool plus = condition_ == PoseCondition::FullPlus;
      const UpdateResult u = filter_->update(k.pose, k.covariance);
      if (u.accepted && plus) mapShare_ = inherited(k, pairObjects);
      last_.accepted = u.accepted;
      last_.mahalanobis2 = u.mahalanobis2;
      if (plus) {
        if (u.accepted) {
          recovery_.accepted();
        } else if (recovery_.rejected({frame_, before, beforeCov, k.pose, k.covariance, k.matches,
                                       last_.objectsMatched})) {
          filter_->reset(k.pose, k.covariance);
          mapShare_ = inherited(k, pairObjects);
          last_.recovered = true;
        }
      }
      last_.estimate = filter_->pose();
      last_.covariance = filter_->covariance();
    } else {  // No-EKF: the raw measurement is the pose, no gate
      held_ = k.pose;
      last_.accepted = true;
      last_.estimate = k.pose;
      last_.covariance = k.covariance;
    }
  }
}

Eigen::Matrix3d Localizer::inherited(const KabschResult& k,
                                     const std::vector<std::uint32_t>& pairObjects) const {
  const double scale = config_.kabsch.anchorErrorScale;
  if (scale <= 0.0) return Eigen::Matrix3d::Zero();
  std::vector<FitShare> shares;  // pairs come grouped by object
  for (std::size_t i = 0; i < pairObjects.size(); ++i) {
    if (i == 0 || pairObjects[i] != pairObjects[i - 1]) {
      const auto it = origins_.find(pairObjects[i]);
      shares.push_back({0.0, it == origins_.end() ? nullptr : &it->second});
    }
    shares.back().weight += k.weights[i];
  }
  return scale * inheritedCovariance(k.pose, shares);
}

void Localizer::extendBanks() {
  const std::vector<Keypoint>& kps = kps_;
  std::map<std::uint32_t, std::vector<Anchor>> fresh;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    if (matched_[i] || !bank_.accepting(kps[i].object, frame_)) continue;
    const Vec2 w = last_.estimate.transform(groundLocal(kps[i].camera));
    Anchor a;
    a.descriptor = kps[i].descriptor;
    a.map[0] = w.x;
    a.map[1] = actions_.cameraHeight - kps[i].camera[1];
    a.map[2] = w.z;
    a.created = frame_;
    fresh[kps[i].object].push_back(a);
    ++last_.anchorsAdded;
  }
  for (auto& [id, anchors] : fresh)
    if (bank_.add(id, anchors) && condition_ == PoseCondition::FullPlus)
      origins_.try_emplace(id, AnchorOrigin{last_.estimate.position(), last_.covariance});
}

}  // namespace toponav::localization
