// Messages <-> libdeckland types: frames, units, covariance layout, the Odometry twist convention.
#include <gtest/gtest.h>

#include <cmath>

#include "deckland_ros/conversions.h"

using deckland_ros::fromMsg;
using deckland_ros::toMsg;

TEST(RosConversions, OdometryTwistIsRotatedFromBodyToWorld) {
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time(12, 500000000);
  odom.header.frame_id = "map";
  odom.child_frame_id = "base_link";
  odom.pose.pose.position.x = 1.0;
  odom.pose.pose.position.y = -2.0;
  odom.pose.pose.position.z = 3.0;
  // Heading 90 deg (nose to the world's +y): body-forward velocity is world +y.
  odom.pose.pose.orientation.w = std::cos(M_PI / 4);
  odom.pose.pose.orientation.z = std::sin(M_PI / 4);
  odom.twist.twist.linear.x = 2.0;
  const deckland::VehicleState s = fromMsg(odom);
  EXPECT_DOUBLE_EQ(s.stamp_s, 12.5);
  EXPECT_NEAR((s.position_w - Eigen::Vector3d(1, -2, 3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.velocity_w.x(), 0.0, 1e-12);
  EXPECT_NEAR(s.velocity_w.y(), 2.0, 1e-12);
}

TEST(RosConversions, PadEstimateRoundTripsWithCovariance) {
  deckland::PadEstimate est;
  est.stamp_s = 7.25;
  est.found = true;
  est.reliable = true;
  est.cMp = Eigen::Translation3d(0.1, -0.2, 2.5) *
            Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) est.covariance(r, c) = r * 10 + c;
  const auto msg = toMsg(est, "camera_optical");
  EXPECT_EQ(msg.header.frame_id, "camera_optical");
  EXPECT_DOUBLE_EQ(msg.pose.pose.position.z, 2.5);
  EXPECT_DOUBLE_EQ(msg.pose.covariance[1 * 6 + 4], 14.0);  // row-major
  const deckland::PadEstimate back = fromMsg(msg, true);
  EXPECT_NEAR(back.stamp_s, 7.25, 1e-9);
  EXPECT_TRUE(back.cMp.isApprox(est.cMp, 1e-12));
  EXPECT_TRUE(back.covariance.isApprox(est.covariance));
}

TEST(RosConversions, RangeAndRelativeHeight) {
  sensor_msgs::Range r;
  r.header.stamp = ros::Time(3.0);
  r.range = 1.25f;
  r.min_range = 0.02f;
  r.max_range = 4.0f;
  const auto reading = fromMsg(r);
  EXPECT_DOUBLE_EQ(reading.stamp_s, 3.0);
  EXPECT_FLOAT_EQ(reading.range_m, 1.25f);
  EXPECT_FLOAT_EQ(reading.max_range_m, 4.0f);

  deckland::RangeEstimate est;
  est.stamp_s = 4.0;
  est.height_m = 0.8;
  est.velocity_mps = -0.3;
  est.height_var_m2 = 1e-4;
  est.valid = true;
  est.stale = false;
  const auto msg = toMsg(est, "rangefinder");
  EXPECT_EQ(msg.header.frame_id, "rangefinder");
  const auto back = fromMsg(msg);
  EXPECT_DOUBLE_EQ(back.height_m, 0.8);
  EXPECT_DOUBLE_EQ(back.velocity_mps, -0.3);
  EXPECT_TRUE(back.valid);
  EXPECT_FALSE(back.stale);
}

TEST(RosConversions, SetpointBecomesPoseAndTwist) {
  deckland::Setpoint sp;
  sp.stamp_s = 1.0;
  sp.position_w = {1, 2, 3};
  sp.yaw_rad = M_PI / 2;
  const auto pose = deckland_ros::toPoseMsg(sp, "map");
  EXPECT_EQ(pose.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(pose.pose.position.y, 2.0);
  EXPECT_NEAR(pose.pose.orientation.z, std::sin(M_PI / 4), 1e-12);
  EXPECT_DOUBLE_EQ(deckland_ros::toTwistMsg(sp, "map").twist.linear.x, 0.0);
  sp.has_velocity_ff = true;
  sp.velocity_ff_w = {0.5, 0, -0.1};
  EXPECT_DOUBLE_EQ(deckland_ros::toTwistMsg(sp, "map").twist.linear.z, -0.1);
}
