#include "deckland/estimation/pad_in_world.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace deckland {

Eigen::Vector3d yawPitchRoll(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  return {yaw, pitch, roll};
}

bool isRigidTransform(const Eigen::Isometry3d& M) {
  return M.matrix().allFinite() && (M.linear().transpose() * M.linear()).isIdentity(1e-6) &&
         std::abs(M.linear().determinant() - 1.0) <= 1e-6;
}

PadObservation padInWorld(const PadEstimate& estimate, const Eigen::Isometry3d& bMc,
                          const VehicleState& vehicle) {
  PadObservation obs;
  obs.stamp_s = estimate.stamp_s;
  obs.tags_used = estimate.tags_used;
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.linear() = vehicle.q_wb.normalized().toRotationMatrix();
  wMb.translation() = vehicle.position_w;
  const Eigen::Isometry3d wMc = wMb * bMc;
  const Eigen::Isometry3d wMp = wMc * estimate.cMp;
  obs.position_w = wMp.translation();
  const Eigen::Vector3d ypr = yawPitchRoll(wMp.linear());
  obs.yaw_rad = ypr(0);
  obs.deck_pitch_rad = ypr(1);
  obs.deck_roll_rad = ypr(2);
  const Eigen::Matrix3d cov_w =
      wMc.linear() * estimate.covariance.topLeftCorner<3, 3>() * wMc.linear().transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov_w.topLeftCorner<2, 2>());
  obs.position_std_m = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
  obs.valid = estimate.found && estimate.reliable && wMp.matrix().allFinite() &&
              std::isfinite(obs.position_std_m);
  return obs;
}

}  // namespace deckland
