#include "core/localization/kabsch.h"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace toponav::localization {

KabschResult estimatePose(const std::vector<Correspondence>& pairs, const KabschConfig& cfg) {
  std::vector<double> w;
  w.reserve(pairs.size());
  for (const auto& c : pairs)
    w.push_back(1.0 / std::max(cfg.minDistance, std::hypot(c.observed.x, c.observed.z)));
  return estimatePoseWeighted(pairs, std::move(w), cfg);
}

KabschResult estimatePoseWeighted(const std::vector<Correspondence>& pairs,
                                  std::vector<double> weights, const KabschConfig& cfg) {
  KabschResult r;
  r.matches = static_cast<int>(pairs.size());
  if (r.matches < std::max(cfg.minMatches, 2) || weights.size() != pairs.size()) return r;
  double sum = 0.0;
  for (double w : weights) sum += std::max(w, 0.0);
  if (!(sum > 0.0)) return r;
  for (double& w : weights) w = std::max(w, 0.0) / sum;

  Eigen::Vector2d pBar = Eigen::Vector2d::Zero(), qBar = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    pBar += weights[i] * Eigen::Vector2d(pairs[i].observed.x, pairs[i].observed.z);
    qBar += weights[i] * Eigen::Vector2d(pairs[i].anchor.x, pairs[i].anchor.z);
  }
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  double spread2 = 0.0;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Eigen::Vector2d p = Eigen::Vector2d(pairs[i].observed.x, pairs[i].observed.z) - pBar;
    const Eigen::Vector2d q = Eigen::Vector2d(pairs[i].anchor.x, pairs[i].anchor.z) - qBar;
    C += weights[i] * p * q.transpose();
    spread2 += weights[i] * p.squaredNorm();
  }
  if (spread2 < 1e-12) return r;  // all points coincide: rotation undetermined

  Eigen::JacobiSVD<Eigen::Matrix2d> svd(C, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix2d U = svd.matrixU(), V = svd.matrixV();
  Eigen::Matrix2d D = Eigen::Matrix2d::Identity();
  D(1, 1) = (V * U.transpose()).determinant() < 0 ? -1.0 : 1.0;  // no reflections
  const Eigen::Matrix2d R = V * D * U.transpose();
  const Eigen::Vector2d t = qBar - R * pBar;
  // Pose2 rotates local (x, z) by [[c, s], [-s, c]].
  r.pose = Pose2(t.x(), t.y(), std::atan2(R(0, 1), R(0, 0)));
  r.weights = weights;

  double rms2 = 0.0;
  r.residuals.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const Vec2 m = r.pose.transform(pairs[i].observed);
    r.residuals[i] = std::hypot(m.x - pairs[i].anchor.x, m.z - pairs[i].anchor.z);
    rms2 += weights[i] * r.residuals[i] * r.residuals[i];
  }
  r.rmsResidual = std::sqrt(rms2);
  r.spread = std::sqrt(spread2);
  if (r.rmsResidual > cfg.maxRmsResidual || r.spread < cfg.minSpread) return r;

  // Noise grows with the misfit and shrinks like 1/sqrt(M) with the match count; the heading's
  // lever arm is the spread of the points.
  const double scale = std::sqrt(double(cfg.refMatches) / r.matches);
  const double sPos = (cfg.sigmaFloor + cfg.residualGain * r.rmsResidual) * scale;
  const double sYaw = std::max(cfg.minYawSd, sPos / r.spread);
  r.covariance = Eigen::Vector3d(sPos * sPos, sPos * sPos, sYaw * sYaw).asDiagonal();
  r.valid = true;
  return r;
}

}  // namespace toponav::localization
