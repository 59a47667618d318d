// rostest: the landing node, hovering 4 m above a pad it sees, holds over it and shows its state
// in rviz (state_marker, track); when the pad poses stop it ascends (its safe action for a lost
// pad); when the odometry stops it sends no setpoint; when the odometry comes back it steers again.
// Every wait is for an event (a state, a marker, a setpoint of a later step) with a long timeout;
// the inputs are streamed while waiting.
#include <gtest/gtest.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/Marker.h>

#include <optional>
#include <string>
#include <vector>

#include "deckland/LandingStatus.h"
#include "deckland_ros/conversions.h"
#include "ros_test_util.h"

namespace {

using deckland_test::waitFor;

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
    state_sub_ = nh_.subscribe("state", 100, &LandingNode::onState, this);
    sp_sub_ = nh_.subscribe("setpoint", 100, &LandingNode::onSetpoint, this);
    marker_sub_ = nh_.subscribe("state_marker", 10, &LandingNode::onMarker, this);
    track_sub_ = nh_.subscribe("track", 2, &LandingNode::onTrack, this);
    geometry_msgs::TransformStamped mount = tf2::eigenToTransform(bMc_);
    mount.header.stamp = ros::Time::now();
    mount.header.frame_id = "base_link";
    mount.child_frame_id = "camera_optical";
    static_tf_.sendTransform(mount);
    ASSERT_TRUE(deckland_test::waitForSubscriber(odom_pub_));
    ASSERT_TRUE(deckland_test::waitForSubscriber(pad_pub_));
    ASSERT_TRUE(deckland_test::waitForPublisher(sp_sub_));
    ASSERT_TRUE(deckland_test::waitForPublisher(state_sub_));
    ASSERT_TRUE(deckland_test::waitForPublisher(marker_sub_));
  }

  void onState(const deckland::LandingStatus::ConstPtr& m) {
    state_ = *m;
    if (m->reason == "no fresh odometry") no_odometry_.push_back(m->header.stamp);
  }
  void onSetpoint(const geometry_msgs::PoseStamped::ConstPtr& m) {
    setpoints_.push_back(m->header.stamp);
  }
  void onMarker(const visualization_msgs::Marker::ConstPtr& m) { marker_ = *m; }
  void onTrack(const nav_msgs::Path::ConstPtr& m) { track_ = *m; }

  // The inputs, at about 30 Hz of wall time: odometry of a quad hovering at wMb_, and pad
  // poses of the pad at wMp_ while `pad_`. Called between the polls of a wait.
  void feed() {
    if (ros::WallTime::now() < next_feed_) return;
    next_feed_ = ros::WallTime::now() + ros::WallDuration(1.0 / 30);
    const ros::Time now = ros::Time::now();
    if (odometry_) {
      nav_msgs::Odometry o;
      o.header.stamp = now;
      o.header.frame_id = "map";
      o.child_frame_id = "base_link";
      o.pose.pose = tf2::toMsg(wMb_);
      odom_pub_.publish(o);  // no tf map -> base_link: the node places the pad with the odometry
    }
    if (pad_) {
      deckland::PadEstimate est;
      est.stamp_s = now.toSec() - 0.01;
      est.found = est.reliable = true;
      est.cMp = (wMb_ * bMc_).inverse() * wMp_;
      est.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-6;
      pad_pub_.publish(deckland_ros::toMsg(est, "camera_optical"));
    }
  }
  bool waitFeeding(const std::function<bool()>& holds) {
    return waitFor(holds, deckland_test::kPatienceS, [this] { feed(); });
  }
  // Setpoints of control steps at or after `t`.
  int setpointsSince(const ros::Time& t) const {
    int n = 0;
    for (const auto& s : setpoints_) n += deckland_test::notBefore(s, t) ? 1 : 0;
    return n;
  }

  ros::NodeHandle nh_;
  ros::Publisher odom_pub_, pad_pub_;
  ros::Subscriber state_sub_, sp_sub_, marker_sub_, track_sub_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  Eigen::Isometry3d bMc_ = downwardCamera();
  Eigen::Isometry3d wMb_ = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 4.5));
  Eigen::Isometry3d wMp_ = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 0.5));
  bool odometry_ = true, pad_ = true;
  ros::WallTime next_feed_;
  std::optional<deckland::LandingStatus> state_;
  std::vector<ros::Time> no_odometry_, setpoints_;
  std::optional<visualization_msgs::Marker> marker_;
  std::optional<nav_msgs::Path> track_;
};

TEST_F(LandingNode, SafeActionsWhenInputsStopAndTheStateInRviz) {
  // Hovering 4 m above the deck, right over the pad that it sees: it tracks (holding or on its
  // way down), never searching.
  auto tracking = [this] {
    return state_ && (state_->state == "holding" || state_->state == "descending");
  };
  ASSERT_TRUE(waitFeeding(tracking)) << (state_ ? state_->state : "no state");
  EXPECT_FALSE(setpoints_.empty());

  // rviz: the state as text above the quad, in base_link, with the state's name on its first line.
  ASSERT_TRUE(waitFeeding([&] {
    return marker_ && state_ && marker_->text.rfind(state_->state + "\n", 0) == 0;
  })) << (marker_ ? marker_->text : "no marker");
  EXPECT_EQ(marker_->type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(marker_->header.frame_id, "base_link");
  EXPECT_GT(marker_->pose.position.z, 0.0);
  EXPECT_NE(marker_->text.find("aborts 0"), std::string::npos) << marker_->text;
  // ... and the track of the odometry, in the world frame.
  ASSERT_TRUE(waitFeeding([&] { return track_ && !track_->poses.empty(); }));
  EXPECT_EQ(track_->header.frame_id, "map");
  EXPECT_NEAR(track_->poses.back().pose.position.z, 4.5, 1e-9);

  // The pad poses stop: pad lost -> ascending, and the marker says so.
  pad_ = false;
  ASSERT_TRUE(waitFeeding([&] { return state_->state == "ascending"; })) << state_->state;
  ASSERT_TRUE(waitFeeding([&] { return marker_->text.rfind("ascending\n", 0) == 0; }))
      << marker_->text;

  // The odometry stops: once the node says it has no fresh odometry, it sends no setpoint for
  // any later step (watched over the next 20 steps).
  no_odometry_.clear();  // (those of the start, before the first odometry)
  odometry_ = false;
  ASSERT_TRUE(waitFeeding([&] { return !no_odometry_.empty(); }));
  const ros::Time lost = no_odometry_.front();
  ASSERT_TRUE(waitFeeding([&] { return no_odometry_.size() >= 21; }));
  EXPECT_EQ(setpointsSince(lost), 0);
  ASSERT_TRUE(waitFeeding([&] { return marker_->text.find("no odometry") != std::string::npos; }))
      << marker_->text;

  // It comes back: setpoints resume.
  const ros::Time last_lost = no_odometry_.back();
  odometry_ = true;
  ASSERT_TRUE(waitFeeding([&] { return setpointsSince(last_lost + ros::Duration(1e-3)) >= 10; }));
}

// With ~publish_tf (landing.test sets it) the node publishes map -> base_link from the odometry.
TEST_F(LandingNode, PublishesTheVehiclePoseAsTfOnRequest) {
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);
  ASSERT_TRUE(waitFeeding([&] { return buffer.canTransform("map", "base_link", ros::Time(0)); }));
  const auto wTb = buffer.lookupTransform("map", "base_link", ros::Time(0));
  EXPECT_NEAR(wTb.transform.translation.z, 4.5, 1e-6);
}

// With ~landing_target (landing.test sets it) each placed pad goes out in the world frame, for
// PX4's precision landing.
TEST_F(LandingNode, PublishesThePadForPx4sPrecisionLandingOnRequest) {
  std::optional<geometry_msgs::PoseStamped> target;
  ros::Subscriber sub = nh_.subscribe<geometry_msgs::PoseStamped>(
      "landing_target", 5, [&](const geometry_msgs::PoseStamped::ConstPtr& m) { target = *m; });
  ASSERT_TRUE(waitFeeding([&] { return target.has_value(); }));
  EXPECT_EQ(target->header.frame_id, "map");
  EXPECT_NEAR(target->pose.position.z, wMp_.translation().z(), 1e-6);
  EXPECT_NEAR(target->pose.position.x, wMp_.translation().x(), 1e-6);
}

// One odometry stamped far in the future is dropped by the stamp gate: it must not make every
// later odometry look older and stop the setpoints.
TEST_F(LandingNode, AnOdometryFromTheFutureDoesNotStopTheOthers) {
  ASSERT_TRUE(waitFeeding([&] { return !setpoints_.empty(); }));
  nav_msgs::Odometry future;
  future.header.stamp = ros::Time::now() + ros::Duration(30.0);
  future.header.frame_id = "map";
  future.child_frame_id = "base_link";
  future.pose.pose = tf2::toMsg(wMb_);
  odom_pub_.publish(future);
  const ros::Time sent = ros::Time::now() + ros::Duration(0.5);
  no_odometry_.clear();
  ASSERT_TRUE(waitFeeding([&] { return setpointsSince(sent) >= 30; }));
  EXPECT_TRUE(no_odometry_.empty());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_landing_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
