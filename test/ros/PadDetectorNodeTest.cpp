// rostest: pad_detector (the node, or deckland/PadDetectorNodelet in a manager: the same test runs
// against both launch files) fed rendered views of config/pad.yaml gives the right pad_pose and
// tf, and survives bad input (all-zero camera_info, unsupported encodings). Every wait is on an
// event (a message, a diagnostics count) with a long timeout.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <optional>
#include <set>

#include "deckland/PadDetection.h"
#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/synthetic_view.h"
#include "deckland_ros/conversions.h"
#include "ros_test_util.h"

namespace {

using deckland_test::kPatienceS;
using deckland_test::waitFor;

class PadDetectorNode : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = DECKLAND_SOURCE_DIR "/config/";
    pad_ = deckland::loadPadLayout(dir + "pad.yaml");
    camera_ = deckland::loadCameraModel(dir + "camera.yaml");
    image_pub_ = nh_.advertise<sensor_msgs::Image>("image", 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera_info", 2, true);
    pose_sub_ = nh_.subscribe("pad_pose", 10, &PadDetectorNode::onPose, this);
    detection_sub_ = nh_.subscribe("pad_detection", 10, &PadDetectorNode::onDetection, this);
    ASSERT_TRUE(deckland_test::waitForSubscriber(image_pub_));
    ASSERT_TRUE(deckland_test::waitForPublisher(pose_sub_));
    ASSERT_TRUE(deckland_test::waitForPublisher(detection_sub_));
  }

  void onPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
    pose_ = *msg;
    pose_stamps_.insert(msg->header.stamp);
    ++poses_;
  }
  void onDetection(const deckland::PadDetection::ConstPtr& msg) { detection_ = *msg; }

  sensor_msgs::Image view(const Eigen::Isometry3d& cMp) {
    const deckland::GrayImage img = deckland::renderPadView(pad_, camera_, cMp);
    sensor_msgs::Image msg;
    msg.header.frame_id = "camera_optical";
    msg.width = img.width;
    msg.height = img.height;
    msg.step = img.width;
    msg.encoding = "mono8";
    msg.data = img.pixels;
    return msg;
  }

  // Publishes `image`, freshly stamped, every 0.2 s until `done()` or kPatienceS pass; `since` is
  // the stamp of the first one.
  bool publishUntil(sensor_msgs::Image image,
                    const std::function<bool(const ros::Time& since)>& done) {
    const ros::Time since = ros::Time::now();
    ros::WallTime next;
    return waitFor([&] { return done(since); }, kPatienceS,
                   [&] {
                     if (ros::WallTime::now() < next) return;
                     image.header.stamp = std::max(ros::Time::now(), since);
                     image_pub_.publish(image);
                     next = ros::WallTime::now() + ros::WallDuration(0.2);
                   });
  }
  // ... until a pose of one of these images arrives.
  bool publishUntilPose(const sensor_msgs::Image& image) {
    return publishUntil(image, [&](const ros::Time& since) {
      return pose_ && deckland_test::notBefore(pose_->header.stamp, since);
    });
  }
  // ... until the detector reports on one of these images (pad_detection).
  bool publishUntilDetection(const sensor_msgs::Image& image) {
    return publishUntil(image, [&](const ros::Time& since) {
      return detection_ && detection_->header.stamp >= since;
    });
  }

  ros::NodeHandle nh_;
  deckland::PadLayout pad_;
  deckland::CameraModel camera_;
  ros::Publisher image_pub_, info_pub_;
  ros::Subscriber pose_sub_, detection_sub_;
  std::optional<geometry_msgs::PoseWithCovarianceStamped> pose_;
  std::optional<deckland::PadDetection> detection_;
  std::set<ros::Time> pose_stamps_;
  int poses_ = 0;
};

// Runs first (gtest keeps the order of definition): the detector has no camera yet.
TEST_F(PadDetectorNode, NoEstimateWithoutACalibratedCameraThenTheRightPose) {
  const Eigen::Isometry3d cMp = deckland::lookDownPose(1.5, 0.1, -0.05, 0.15, 0.5, 0.3);
  deckland_test::DiagnosticsListener diagnostics(nh_);
  sensor_msgs::CameraInfo zero;  // all-zero camera_info: refused, with a warning
  zero.header.frame_id = "camera_optical";
  info_pub_.publish(zero);
  // The detector says (diagnostics) it refused the camera_info and had images without one ...
  const sensor_msgs::Image image = view(cMp);
  const std::string name = ros::names::resolve("pad_detector").substr(1) + ": pad detector";
  const auto refused = diagnostics.waitFor(
      name,
      [](const deckland_test::Status& s) {
        return s.count("bad camera_info") >= 1 && s.count("images without camera_info") >= 1;
      },
      kPatienceS,
      [&] {
        sensor_msgs::Image im = image;
        im.header.stamp = ros::Time::now();
        image_pub_.publish(im);
        ros::WallDuration(0.1).sleep();
      });
  ASSERT_TRUE(refused) << "no diagnostics from " << name;
  EXPECT_EQ(refused->count("images processed"), 0);
  EXPECT_EQ(refused->level, diagnostic_msgs::DiagnosticStatus::WARN);
  ros::spinOnce();
  EXPECT_EQ(poses_, 0);  // ... and published no pose

  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  ASSERT_TRUE(publishUntilPose(image));
  EXPECT_EQ(pose_->header.frame_id, "camera_optical");
  Eigen::Isometry3d est;
  tf2::fromMsg(pose_->pose.pose, est);
  EXPECT_LT((est.translation() - cMp.translation()).norm(), 0.02);
  EXPECT_LT(Eigen::AngleAxisd(est.linear().transpose() * cMp.linear()).angle(), 0.02);

  // ... and the same as tf camera_optical -> pad, once a pose has been published while the
  // listener listens.
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  ASSERT_TRUE(publishUntil(image, [&](const ros::Time& since) {
    return pose_ && deckland_test::notBefore(pose_->header.stamp, since) &&
           tf.canTransform("camera_optical", "pad", ros::Time(0));
  }));
  const geometry_msgs::TransformStamped t =
      tf.lookupTransform("camera_optical", "pad", ros::Time(0));
  EXPECT_LT((tf2::transformToEigen(t).translation() - cMp.translation()).norm(), 0.02);
}

TEST_F(PadDetectorNode, RefusesUnsupportedEncodingsAndKeepsRunning) {
  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  const Eigen::Isometry3d cMp = deckland::lookDownPose(2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  ASSERT_TRUE(publishUntilPose(view(cMp)));  // the camera is in place
  deckland_test::DiagnosticsListener diagnostics(nh_);
  const std::string name = ros::names::resolve("pad_detector").substr(1) + ": pad detector";
  const auto before = diagnostics.waitFor(name, [](const deckland_test::Status&) { return true; });
  ASSERT_TRUE(before);
  sensor_msgs::Image bad = view(cMp);
  bad.encoding = "16UC1";
  bad.step = bad.width * 2;
  bad.data.resize(bad.step * bad.height);
  bad.header.stamp = ros::Time::now();
  image_pub_.publish(bad);  // one, refused and counted
  const auto after = diagnostics.waitFor(name, [&](const deckland_test::Status& s) {
    return s.count("images refused (encoding, size)") >
           before->count("images refused (encoding, size)");
  });
  ASSERT_TRUE(after);
  EXPECT_EQ(after->count("images refused (encoding, size)"),
            before->count("images refused (encoding, size)") + 1);
  for (const ros::Time& t : pose_stamps_)
    EXPECT_FALSE(deckland_test::sameStamp(t, bad.header.stamp));  // no pose of it
  ASSERT_TRUE(publishUntilPose(view(cMp)));                       // still alive
}

// debug_image: the gray image in rgb8 with the tags' ids (yellow) and the pad's axes (x red, y
// green) drawn; pure colours only come from the drawing, the input being gray.
TEST_F(PadDetectorNode, DebugImageShowsTagIdsAndThePadsAxes) {
  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  std::optional<sensor_msgs::Image> debug;
  ros::Subscriber sub = nh_.subscribe<sensor_msgs::Image>(
      "debug_image", 1, [&](const sensor_msgs::Image::ConstPtr& m) { debug = *m; });
  ASSERT_TRUE(deckland_test::waitForPublisher(sub));
  const Eigen::Isometry3d cMp = deckland::lookDownPose(1.5, 0.0, 0.0, 0.3, 0.0, 0.0);
  ASSERT_TRUE(publishUntil(view(cMp), [&](const ros::Time& since) {
    return debug && deckland_test::notBefore(debug->header.stamp, since) && pose_ &&
           deckland_test::notBefore(pose_->header.stamp, since);
  }));
  EXPECT_EQ(debug->encoding, "rgb8");
  EXPECT_EQ(debug->width, static_cast<unsigned>(camera_.width_px));
  EXPECT_EQ(debug->height, static_cast<unsigned>(camera_.height_px));
  ASSERT_EQ(debug->data.size(), static_cast<std::size_t>(debug->step) * debug->height);
  int red = 0, green = 0, yellow = 0;
  for (std::size_t i = 0; i + 2 < debug->data.size(); i += 3) {
    const int r = debug->data[i], g = debug->data[i + 1], b = debug->data[i + 2];
    red += r == 255 && g == 0 && b == 0;
    green += r == 0 && g == 255 && b == 0;
    yellow += r == 255 && g == 220 && b == 0;
  }
  EXPECT_GT(red, 50);     // the x axis, a 3 px wide line
  EXPECT_GT(green, 50);   // the y axis
  EXPECT_GT(yellow, 20);  // the ids' digits
}

TEST_F(PadDetectorNode, NoPadNoPose) {
  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  ASSERT_TRUE(publishUntilPose(view(deckland::lookDownPose(2.0, 0.0, 0.0, 0.0, 0.0, 0.0))));
  // Looking at the sea 20 m beside the pad: the detector reports the image, found nothing.
  ASSERT_TRUE(publishUntilDetection(view(deckland::lookDownPose(2.0, 20.0, 0.0, 0.0, 0.0, 0.0))));
  EXPECT_FALSE(detection_->found);
  EXPECT_FALSE(detection_->reliable);
  EXPECT_TRUE(detection_->tags.empty());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_pad_detector_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
