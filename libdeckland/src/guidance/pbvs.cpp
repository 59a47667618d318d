// PBVS look-and-move with ViSP's vpServo (kept out of the public header).
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/visual_features/vpFeatureThetaU.h>
#include <visp3/visual_features/vpFeatureTranslation.h>
#include <visp3/vs/vpServo.h>

#include <cmath>

#include "deckland/guidance/laws.h"

namespace deckland {

namespace {
vpHomogeneousMatrix toVisp(const Eigen::Isometry3d& M) {
  vpHomogeneousMatrix out;
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 4; ++j) out[i][j] = M.matrix()(i, j);
  }
  return out;
}
}  // namespace

PbvsTracker::PbvsTracker(const PbvsParams& params) : params_(params) { params_.validate(); }

PbvsTracker::~PbvsTracker() = default;

Eigen::Isometry3d PbvsTracker::desiredPose(const Eigen::Isometry3d& cMp) {
  const Eigen::Isometry3d pMc = cMp.inverse();
  const double height_m = pMc.translation().z();  // camera above the pad plane
  Eigen::Vector3d x = pMc.linear().col(0);
  x.z() = 0.0;
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();  // camera x along the pad normal: any will do
  x.normalize();
  const Eigen::Vector3d z(0.0, 0.0, -1.0);  // optical axis straight down onto the pad
  Eigen::Isometry3d pMcd = Eigen::Isometry3d::Identity();
  pMcd.linear().col(0) = x;
  pMcd.linear().col(1) = z.cross(x);
  pMcd.linear().col(2) = z;
  pMcd.translation() = Eigen::Vector3d(0.0, 0.0, height_m);
  return pMcd.inverse();  // cdMp
}

Eigen::Vector2d PbvsTracker::step(const Eigen::Isometry3d& cMp, const Eigen::Isometry3d& bMc,
                                  const Eigen::Quaterniond& q_wb,
                                  const Eigen::Vector2d& vehicle_xy_w) {
  const Eigen::Isometry3d cdMc = desiredPose(cMp) * cMp.inverse();
  vpHomogeneousMatrix cdMc_v = toVisp(cdMc);

  vpFeatureTranslation t(vpFeatureTranslation::cdMc);
  vpFeatureThetaU tu(vpFeatureThetaU::cdRc);
  t.buildFrom(cdMc_v);
  tu.buildFrom(cdMc_v);
  vpFeatureTranslation t_star(vpFeatureTranslation::cdMc);  // s* = 0
  vpFeatureThetaU tu_star(vpFeatureThetaU::cdRc);

  vpServo task;
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT);
  task.setLambda(params_.lambda_per_s);
  task.addFeature(t, t_star);
  task.addFeature(tu, tu_star);
  const vpColVector v = task.computeControlLaw();
  error_sq_ = task.getError().sumSquare();
  for (unsigned i = 0; i < 6; ++i) v_c_(i) = v[i];

  const Eigen::Matrix3d wRc = q_wb.normalized().toRotationMatrix() * bMc.linear();
  const Eigen::Vector3d v_w = wRc * v_c_.head<3>();
  v_w_ = v_w.head<2>();
  const double n = v_w_.norm();
  if (n > params_.max_speed_mps) v_w_ *= params_.max_speed_mps / n;
  return vehicle_xy_w + params_.lead_time_s * v_w_;
}

}  // namespace deckland
