// The pad in the world from an estimate, the camera mounting and the vehicle's state.
#include <gtest/gtest.h>

#include <cmath>

#include "deckland/estimation/pad_in_world.h"

using namespace deckland;

TEST(PadInWorld, ComposesMountingAttitudeAndEstimate) {
  // The deck: pad at (3, -2, 0.5), heading 30 deg, rolled 4 deg and pitched -3 deg.
  const double yaw = 30 * M_PI / 180, pitch = -3 * M_PI / 180, roll = 4 * M_PI / 180;
  Eigen::Isometry3d wMp = Eigen::Isometry3d::Identity();
  wMp.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  wMp.translation() = Eigen::Vector3d(3, -2, 0.5);
  // The quad 2 m above, banked; the camera looking down, 10 cm ahead of base_link.
  VehicleState vs;
  vs.stamp_s = 4.0;
  vs.position_w = Eigen::Vector3d(2.8, -1.9, 2.6);
  vs.q_wb = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX());
  Eigen::Isometry3d bMc = Eigen::Isometry3d::Identity();
  bMc.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;  // optical x = -body y, y = -body x, z = -body z
  bMc.translation() = Eigen::Vector3d(0.1, 0, -0.05);
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.linear() = vs.q_wb.toRotationMatrix();
  wMb.translation() = vs.position_w;

  PadEstimate est;
  est.found = est.reliable = true;
  est.stamp_s = 4.0;
  est.cMp = (wMb * bMc).inverse() * wMp;
  est.covariance.setZero();
  est.covariance.topLeftCorner<3, 3>() = Eigen::Vector3d(1e-4, 4e-4, 9e-4).asDiagonal();
  est.tags_used = {1, 4};
  const PadObservation obs = padInWorld(est, bMc, vs);
  EXPECT_TRUE(obs.valid);
  EXPECT_NEAR((obs.position_w - wMp.translation()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(obs.yaw_rad, yaw, 1e-12);
  EXPECT_NEAR(obs.deck_pitch_rad, pitch, 1e-12);
  EXPECT_NEAR(obs.deck_roll_rad, roll, 1e-12);
  EXPECT_EQ(obs.tags_used, est.tags_used);
  EXPECT_DOUBLE_EQ(obs.stamp_s, 4.0);
  // Horizontal std: between the smallest and the largest camera-frame std.
  EXPECT_GT(obs.position_std_m, 0.01 - 1e-9);
  EXPECT_LT(obs.position_std_m, 0.03 + 1e-9);

  est.reliable = false;
  EXPECT_FALSE(padInWorld(est, bMc, vs).valid);
  est.reliable = true;
  est.found = false;
  EXPECT_FALSE(padInWorld(est, bMc, vs).valid);
}

TEST(PadInWorld, YawPitchRollInvertsZYX) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(-2.0, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Vector3d ypr = yawPitchRoll(R);
  EXPECT_NEAR(ypr(0), -2.0, 1e-12);
  EXPECT_NEAR(ypr(1), 0.2, 1e-12);
  EXPECT_NEAR(ypr(2), -0.1, 1e-12);
}
