// PBVS look-and-move (vpServo, vpFeatureTranslation + vpFeatureThetaU, eye-in-hand).
#include <gtest/gtest.h>

#include <cmath>

#include "deckland/guidance/laws.h"

using deckland::PbvsParams;
using deckland::PbvsTracker;
using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

// A downward camera: optical z = -body z, image x = -body y, image y = -body x.
Isometry3d downwardCamera() {
  Isometry3d bMc = Isometry3d::Identity();
  bMc.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  bMc.translation() = Vector3d(0.05, 0.0, -0.05);
  return bMc;
}

Isometry3d pose(const Vector3d& t, const Eigen::Quaterniond& q) {
  Isometry3d M = Isometry3d::Identity();
  M.linear() = q.toRotationMatrix();
  M.translation() = t;
  return M;
}

struct Case {
  Vector3d start;
  double yaw, roll, deck_roll, lambda;
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << "start " << c.start.transpose() << ", yaw " << c.yaw << ", lambda " << c.lambda;
}

}  // namespace

class PbvsConverges : public ::testing::TestWithParam<Case> {};

TEST_P(PbvsConverges, CameraEndsAbovePadCentre) {
  const Case c = GetParam();
  PbvsParams params;
  params.lambda_per_s = c.lambda;
  PbvsTracker tracker(params);
  const Isometry3d bMc = downwardCamera();
  const Isometry3d wMp = pose(Vector3d(0.3, -0.2, 0.5),
                              Eigen::Quaterniond(AngleAxisd(0.4, Vector3d::UnitZ()) *
                                                 AngleAxisd(c.deck_roll, Vector3d::UnitX())));
  const Eigen::Quaterniond q_wb(AngleAxisd(c.yaw, Vector3d::UnitZ()) *
                                AngleAxisd(c.roll, Vector3d::UnitX()));
  Vector3d p = c.start;
  const double dt = 0.02, tau = 0.5;
  auto cameraError = [&] {
    const Isometry3d wMc = pose(p, q_wb) * bMc;
    // Where the camera should be: on the pad normal through the pad centre.
    const Vector3d c_in_p = wMp.inverse() * wMc.translation();
    return Vector2d(c_in_p.x(), c_in_p.y()).norm();
  };
  double prev = cameraError();
  const double first = prev;
  double prev_task = 1e9;
  for (int k = 0; k < 1500; ++k) {
    const Isometry3d cMp = (pose(p, q_wb) * bMc).inverse() * wMp;
    const Vector2d sp = tracker.step(cMp, bMc, q_wb, p.head<2>());
    EXPECT_LE(tracker.worldVelocity().norm(), params.max_speed_mps + 1e-9);
    // No vertical motion is asked of the camera (the state machine owns the height).
    EXPECT_NEAR((Eigen::Quaterniond(q_wb) * bMc.linear() * tracker.cameraVelocity().head<3>()).z(),
                0.0, 0.05 * (1 + std::abs(c.deck_roll) * 20));
    EXPECT_LE(tracker.errorSquared(), prev_task + 1e-9);  // the task error never grows
    prev_task = tracker.errorSquared();
    p.head<2>() += (sp - p.head<2>()) * (dt / tau);  // first-order position loop
    const double e = cameraError();
    EXPECT_LE(e, prev + 1e-9) << "k=" << k;
    prev = e;
  }
  EXPECT_GT(first, 0.5);
  EXPECT_LT(prev, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(StartsAndAttitudes, PbvsConverges,
                         ::testing::Values(Case{Vector3d(1.5, -1.0, 3.0), 0.0, 0.0, 0.0, 1.0},
                                           Case{Vector3d(-2.0, 1.2, 4.5), 0.7, 0.0, 0.0, 1.0},
                                           Case{Vector3d(0.9, 0.9, 1.5), -1.2, 0.04, 0.05, 0.6},
                                           Case{Vector3d(-0.6, -1.4, 2.0), 2.5, -0.03, -0.05,
                                                2.0}));

TEST(Pbvs, HorizontalVelocityIsLambdaTimesTheError) {
  // Camera looking straight down at a level pad: (wRc v)_xy = lambda e_xy, the documented
  // relation to the P part of eq. (4) (1 + Kp = lambda * lead_time).
  PbvsParams params;
  params.lambda_per_s = 0.8;
  params.max_speed_mps = 10;
  PbvsTracker tracker(params);
  Isometry3d bMc = downwardCamera();
  bMc.translation().setZero();
  const Eigen::Quaterniond q_wb(AngleAxisd(0.3, Vector3d::UnitZ()));
  const Vector3d p(1.0, 0.5, 3.0);
  const Isometry3d wMp = pose(Vector3d(0.2, -0.1, 0.5), Eigen::Quaterniond::Identity());
  const Isometry3d cMp = (pose(p, q_wb) * bMc).inverse() * wMp;
  const Vector2d sp = tracker.step(cMp, bMc, q_wb, p.head<2>());
  const Vector2d e(0.2 - 1.0, -0.1 - 0.5);
  EXPECT_NEAR((tracker.worldVelocity() - params.lambda_per_s * e).norm(), 0.0, 1e-9);
  EXPECT_NEAR((sp - (p.head<2>() + params.lead_time_s * params.lambda_per_s * e)).norm(), 0.0,
              1e-9);
  // Desired pose: camera on the pad normal at the current height, looking down at it.
  const Isometry3d cdMp = PbvsTracker::desiredPose(cMp);
  EXPECT_NEAR(cdMp.translation().head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(cdMp.translation().z(), 2.5, 1e-9);
  EXPECT_NEAR((cdMp.linear().col(2) - Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);
}

TEST(Pbvs, SpeedLimit) {
  PbvsParams params;
  params.max_speed_mps = 0.5;
  PbvsTracker tracker(params);
  const Isometry3d bMc = downwardCamera();
  const Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();
  const Vector3d p(6.0, 0.0, 4.0);
  const Isometry3d cMp = (pose(p, q_wb) * bMc).inverse() * Isometry3d::Identity();
  tracker.step(cMp, bMc, q_wb, p.head<2>());
  EXPECT_NEAR(tracker.worldVelocity().norm(), 0.5, 1e-12);
  EXPECT_LT(tracker.worldVelocity().x(), 0.0);
}
