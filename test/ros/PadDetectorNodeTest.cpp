// rostest: pad_detector fed rendered views of config/pad.yaml gives the right pad_pose and tf,
// and survives bad input (all-zero camera_info, unsupported encodings).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <optional>

#include "deckland/camera_model.h"
#include "deckland/pad_layout.h"
#include "deckland/synthetic_view.h"
#include "deckland_ros/conversions.h"

namespace {

class PadDetectorNode : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = DECKLAND_SOURCE_DIR "/config/";
    pad_ = deckland::loadPadLayout(dir + "pad.yaml");
    camera_ = deckland::loadCameraModel(dir + "camera.yaml");
    image_pub_ = nh_.advertise<sensor_msgs::Image>("image", 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera_info", 2, true);
    pose_sub_ = nh_.subscribe("pad_pose", 10, &PadDetectorNode::onPose, this);
    for (int i = 0; i < 100 && (image_pub_.getNumSubscribers() == 0 || pose_sub_.getNumPublishers() == 0); ++i) {
      ros::Duration(0.05).sleep();
    }
  }

  void onPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) { pose_ = *msg; }

  sensor_msgs::Image view(const Eigen::Isometry3d& cMp, const ros::Time& stamp) {
    const deckland::GrayImage img = deckland::renderPadView(pad_, camera_, cMp);
    sensor_msgs::Image msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = "camera_optical";
    msg.width = img.width;
    msg.height = img.height;
    msg.step = img.width;
    msg.encoding = "mono8";
    msg.data = img.pixels;
    return msg;
  }

  // Publish `image` until a pose with its stamp arrives (or `seconds` pass).
  bool publishAndWait(const sensor_msgs::Image& image, double seconds) {
    pose_.reset();
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
    while (ros::WallTime::now() < end) {
      image_pub_.publish(image);
      for (int i = 0; i < 10; ++i) {
        ros::spinOnce();
        if (pose_ && pose_->header.stamp == image.header.stamp) return true;
        ros::WallDuration(0.02).sleep();
      }
    }
    return false;
  }

  ros::NodeHandle nh_;
  deckland::PadLayout pad_;
  deckland::CameraModel camera_;
  ros::Publisher image_pub_, info_pub_;
  ros::Subscriber pose_sub_;
  std::optional<geometry_msgs::PoseWithCovarianceStamped> pose_;
};

TEST_F(PadDetectorNode, NoEstimateWithoutACalibratedCameraThenTheRightPose) {
  const Eigen::Isometry3d cMp = deckland::lookDownPose(1.5, 0.1, -0.05, 0.15, 0.5, 0.3);
  sensor_msgs::CameraInfo zero;  // all-zero camera_info: refused, with a warning
  zero.header.frame_id = "camera_optical";
  info_pub_.publish(zero);
  EXPECT_FALSE(publishAndWait(view(cMp, ros::Time::now()), 1.5));

  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  ros::Duration(0.3).sleep();
  const ros::Time stamp = ros::Time::now();
  ASSERT_TRUE(publishAndWait(view(cMp, stamp), 10.0));
  EXPECT_EQ(pose_->header.frame_id, "camera_optical");
  Eigen::Isometry3d est;
  tf2::fromMsg(pose_->pose.pose, est);
  EXPECT_LT((est.translation() - cMp.translation()).norm(), 0.02);
  EXPECT_LT(Eigen::AngleAxisd(est.linear().transpose() * cMp.linear()).angle(), 0.02);

  // ... and the same as tf camera_optical -> pad.
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  const ros::Time stamp2 = ros::Time::now();
  ASSERT_TRUE(publishAndWait(view(cMp, stamp2), 10.0));
  geometry_msgs::TransformStamped t;
  ASSERT_NO_THROW(t = tf.lookupTransform("camera_optical", "pad", stamp2, ros::Duration(3.0)));
  EXPECT_LT((tf2::transformToEigen(t).translation() - cMp.translation()).norm(), 0.02);
}

TEST_F(PadDetectorNode, RefusesUnsupportedEncodingsAndKeepsRunning) {
  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  const Eigen::Isometry3d cMp = deckland::lookDownPose(2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  sensor_msgs::Image bad = view(cMp, ros::Time::now());
  bad.encoding = "16UC1";
  bad.step = bad.width * 2;
  bad.data.resize(bad.step * bad.height);
  EXPECT_FALSE(publishAndWait(bad, 1.5));
  ASSERT_TRUE(publishAndWait(view(cMp, ros::Time::now()), 10.0));  // still alive
}

TEST_F(PadDetectorNode, NoPadNoPose) {
  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  // Looking at the sea 20 m beside the pad.
  EXPECT_FALSE(publishAndWait(view(deckland::lookDownPose(2.0, 20.0, 0.0, 0.0, 0.0, 0.0), ros::Time::now()), 1.5));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_pad_detector_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
