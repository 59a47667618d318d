// rostest: the landing node, hovering 4 m above a pad it sees, holds over it; when the pad poses
// stop it ascends (its safe action for a lost pad); when the odometry stops it sends no setpoint.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include <optional>
#include <string>

#include "deckland/LandingStatus.h"
#include "deckland_ros/conversions.h"

namespace {

// base_link -> camera_optical of a downward camera (image top towards the nose).
Eigen::Isometry3d downwardCamera() {
  Eigen::Isometry3d bMc = Eigen::Isometry3d::Identity();
  bMc.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  bMc.translation() = Eigen::Vector3d(0.05, 0, -0.06);
  return bMc;
}

class LandingNode : public ::testing::Test {
 protected:
  void SetUp() override {
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odometry", 10);
    pad_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pad_pose", 10);
    state_sub_ = nh_.subscribe("state", 50, &LandingNode::onState, this);
    sp_sub_ = nh_.subscribe("setpoint", 50, &LandingNode::onSetpoint, this);
    geometry_msgs::TransformStamped mount = tf2::eigenToTransform(bMc_);
    mount.header.stamp = ros::Time::now();
    mount.header.frame_id = "base_link";
    mount.child_frame_id = "camera_optical";
    static_tf_.sendTransform(mount);
    for (int i = 0; i < 100 && (odom_pub_.getNumSubscribers() == 0 || sp_sub_.getNumPublishers() == 0); ++i) {
      ros::Duration(0.05).sleep();
    }
  }

  void onState(const deckland::LandingStatus::ConstPtr& m) { state_ = m->state; }
  void onSetpoint(const geometry_msgs::PoseStamped::ConstPtr&) { ++setpoints_; }

  // Run for `seconds`: odometry and tf of a quad hovering at wMb_, pad poses when `pad`.
  void run(double seconds, bool odometry, bool pad) {
    ros::Rate rate(30);
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::ok() && ros::WallTime::now() < end) {
      const ros::Time now = ros::Time::now();
      if (odometry) {
        nav_msgs::Odometry o;
        o.header.stamp = now;
        o.header.frame_id = "map";
        o.child_frame_id = "base_link";
        o.pose.pose = tf2::toMsg(wMb_);
        odom_pub_.publish(o);
        geometry_msgs::TransformStamped t = tf2::eigenToTransform(wMb_);
        t.header.stamp = now;
        t.header.frame_id = "map";
        t.child_frame_id = "base_link";
        tf_.sendTransform(t);
      }
      if (pad) {
        deckland::PadEstimate est;
        est.stamp_s = now.toSec() - 0.01;
        est.found = est.reliable = true;
        est.cMp = (wMb_ * bMc_).inverse() * wMp_;
        est.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-6;
        pad_pub_.publish(deckland_ros::toMsg(est, "camera_optical"));
      }
      ros::spinOnce();
      rate.sleep();
    }
  }

  ros::NodeHandle nh_;
  ros::Publisher odom_pub_, pad_pub_;
  ros::Subscriber state_sub_, sp_sub_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  Eigen::Isometry3d bMc_ = downwardCamera();
  Eigen::Isometry3d wMb_ = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 4.5));
  Eigen::Isometry3d wMp_ = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.5));
  std::string state_;
  int setpoints_ = 0;
};

TEST_F(LandingNode, SafeActionsWhenInputsStop) {
  // Hovering 4 m above the deck, right over the pad that it sees: it tracks (holding or on its
  // way down), never searching.
  run(4.0, true, true);
  EXPECT_TRUE(state_ == "holding" || state_ == "descending") << state_;
  EXPECT_GT(setpoints_, 60);

  // The pad poses stop: pad lost -> ascending.
  run(1.5, true, false);
  EXPECT_EQ(state_, "ascending");

  // The odometry stops: within vehicle_timeout_s no more setpoints go out.
  run(0.7, false, false);
  const int before = setpoints_;
  run(1.5, false, false);
  EXPECT_EQ(setpoints_, before);

  // It comes back: setpoints resume.
  run(1.0, true, false);
  EXPECT_GT(setpoints_, before + 10);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_landing_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
