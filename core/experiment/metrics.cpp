#include "core/experiment/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace toponav::experiment {

PoseError poseError(const Pose2& estimate, const Pose2& truth) {
  return {std::hypot(estimate.x() - truth.x(), estimate.z() - truth.z()),
          rad2deg(wrapAngle(estimate.yaw() - truth.yaw()))};
}

const PoseError& PoseErrorAccumulator::add(const Pose2& estimate, const Pose2& truth) {
  const double dx = estimate.x() - truth.x(), dz = estimate.z() - truth.z();
  const double dyaw = wrapAngle(estimate.yaw() - truth.yaw());
  sumPos2_ += dx * dx + dz * dz;
  sumYaw2_ += dyaw * dyaw;
  ++n_;
  last_ = {std::hypot(dx, dz), rad2deg(dyaw)};  // what poseError gives, from the same differences
  return last_;
}

double PoseErrorAccumulator::positionRmse() const { return n_ ? std::sqrt(sumPos2_ / n_) : 0.0; }
double PoseErrorAccumulator::yawRmseDeg() const {
  return n_ ? rad2deg(std::sqrt(sumYaw2_ / n_)) : 0.0;
}

namespace {
/// The paper's rule: the target was reached by arriving, not won by a give-up.
bool genuineFound(const FoundRecord& f) { return f.reached && f.cause == "arrived"; }
}  // namespace

void scoreFound(FoundRecord& f, std::uint32_t targetId) {
  f.genuine = genuineFound(f);
  f.deliberate = f.genuine && f.chosen == targetId;
}

void scoreFounds(EpisodeRecord& r) {
  int reached = 0;
  bool allGenuine = true, allDeliberate = true;
  for (const FoundRecord& f : r.founds) {
    if (!f.reached) continue;
    ++reached;
    allGenuine = allGenuine && f.genuine;
    allDeliberate = allDeliberate && f.deliberate;
  }
  r.targetsReached = reached;
  r.progress = r.numTargets > 0 ? static_cast<double>(reached) / r.numTargets : 0.0;
  r.success = reached >= r.numTargets;
  r.genuine = r.success && allGenuine;
  r.deliberate = r.success && allDeliberate;
}

void upgradeLegacyRecord(EpisodeRecord& r) {
  for (FoundRecord& f : r.founds) {
    f.deliberate = f.genuine;  // the old rule: reached, arrived, and chosen the target
    f.genuine = genuineFound(f);
  }
  scoreFounds(r);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Summary summarize(const std::vector<EpisodeRecord>& records) {
  Summary s;
  s.episodes = static_cast<int>(records.size());
  if (records.empty()) return s;
  std::vector<double> actions, macros, pos, yaw, nees, nis;
  int success = 0, genuine = 0, deliberate = 0;
  double spl = 0, progress = 0;
  for (const EpisodeRecord& r : records) {
    if (r.success) {
      ++success;
      actions.push_back(r.actions);
      macros.push_back(r.macros);
    }
    if (r.genuine) ++genuine;
    if (r.deliberate) ++deliberate;
    for (const DecisionRecord& d : r.decisions) {
      ++s.decisions;
      s.targetOffered += d.targetCandidate;
      s.targetTop += d.targetCandidate && d.targetRank == 1;
      s.targetChosen += d.chosenTarget >= 0 && d.chosenTarget == d.targetIndex;
      s.otherTargetChosen += d.chosenTarget >= 0 && d.chosenTarget != d.targetIndex;
    }
    pos.push_back(r.posRmse);
    yaw.push_back(r.yawRmseDeg);
    if (r.neesInBand >= 0) nees.push_back(r.neesInBand);
    if (r.nisInBand >= 0) nis.push_back(r.nisInBand);
    s.recoveries += r.recoveries;
    s.retraces += r.retraces;
    spl += r.spl;
    progress += r.progress;
    for (const FoundRecord& f : r.founds)
      (f.cause == "arrived" ? s.foundsArrived : s.foundsGaveUp)++;
  }
  const double n = static_cast<double>(records.size());
  s.successRate = success / n;
  s.genuineRate = genuine / n;
  s.deliberateRate = deliberate / n;
  s.actionsMedian = median(actions);
  s.macrosMedian = median(macros);
  s.posRmseMedian = median(pos);
  s.yawRmseMedian = median(yaw);
  if (!nees.empty()) s.neesInBandMedian = median(nees);
  if (!nis.empty()) s.nisInBandMedian = median(nis);
  s.splMean = spl / n;
  s.progressMean = progress / n;
  return s;
}

}  // namespace toponav::experiment
