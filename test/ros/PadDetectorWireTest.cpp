// rostest: pad_detector (node or nodelet) fed hostile input on the wire: the image whose
// width * channels wraps in 32 bits (it once killed the node with SIGSEGV), zero-stamped images,
// a camera_info from the future. Each is refused and counted on /diagnostics by its reason, and
// the node goes on publishing poses of good images afterwards.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <optional>
#include <string>

#include "deckland/PadDetection.h"
#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/synthetic_view.h"
#include "deckland_ros/conversions.h"
#include "ros_test_util.h"

namespace {

using deckland_test::kPatienceS;
using deckland_test::Status;

class PadDetectorWire : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = DECKLAND_SOURCE_DIR "/config/";
    pad_ = deckland::loadPadLayout(dir + "pad.yaml");
    camera_ = deckland::loadCameraModel(dir + "camera.yaml");
    image_pub_ = nh_.advertise<sensor_msgs::Image>("image", 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera_info", 2, true);
    pose_sub_ = nh_.subscribe("pad_pose", 10, &PadDetectorWire::onPose, this);
    ASSERT_TRUE(deckland_test::waitForSubscriber(image_pub_));
    ASSERT_TRUE(deckland_test::waitForPublisher(pose_sub_));
    const deckland::GrayImage img = deckland::renderPadView(
        pad_, camera_, deckland::lookDownPose(2.0, 0.0, 0.0, 0.0, 0.0, 0.0));
    good_.header.frame_id = "camera_optical";
    good_.width = img.width;
    good_.height = img.height;
    good_.step = img.width;
    good_.encoding = "mono8";
    good_.data = img.pixels;
    name_ = ros::names::resolve("pad_detector").substr(1) + ": pad detector";
  }

  void onPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) { pose_ = *msg; }

  // Good images, freshly stamped, every 0.2 s until a pose of one of them comes back.
  bool poseOfAGoodImage() {
    const ros::Time since = ros::Time::now();
    ros::WallTime next;
    return deckland_test::waitFor(
        [&] { return pose_ && deckland_test::notBefore(pose_->header.stamp, since); }, kPatienceS,
        [&] {
          if (ros::WallTime::now() < next) return;
          sensor_msgs::Image im = good_;
          im.header.stamp = std::max(ros::Time::now(), since);
          image_pub_.publish(im);
          next = ros::WallTime::now() + ros::WallDuration(0.2);
        });
  }

  // Publishes `image` once and waits until the count `key` of the detector's status moves by one.
  bool refusedAndCounted(deckland_test::DiagnosticsListener& diagnostics,
                         const sensor_msgs::Image& image, const std::string& key) {
    const auto before = diagnostics.waitFor(name_, [](const Status&) { return true; });
    if (!before) return false;
    const long long n = before->count(key);
    image_pub_.publish(image);
    const auto after =
        diagnostics.waitFor(name_, [&](const Status& s) { return s.count(key) >= n + 1; });
    return after && after->count(key) == n + 1;
  }

  ros::NodeHandle nh_;
  deckland::PadLayout pad_;
  deckland::CameraModel camera_;
  ros::Publisher image_pub_, info_pub_;
  ros::Subscriber pose_sub_;
  std::optional<geometry_msgs::PoseWithCovarianceStamped> pose_;
  sensor_msgs::Image good_;
  std::string name_;
};

TEST_F(PadDetectorWire, AnImageWhoseSizeWrapsIsRefusedAndTheNodeGoesOn) {
  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  ASSERT_TRUE(poseOfAGoodImage());  // the camera is in place
  deckland_test::DiagnosticsListener diagnostics(nh_);
  sensor_msgs::Image wraps;
  wraps.header.frame_id = "camera_optical";
  wraps.header.stamp = ros::Time::now();
  wraps.encoding = "rgb8";
  wraps.width = 0x55555556u;  // * 3 = 2 in 32 bits
  wraps.height = 1;
  wraps.step = 2;
  wraps.data = {0, 0};
  ASSERT_TRUE(refusedAndCounted(diagnostics, wraps, "images refused: too large"));
  const auto s = diagnostics.latest(name_);
  ASSERT_TRUE(s);
  EXPECT_GE(s->count("images refused (encoding, size)"), 1);
  EXPECT_EQ(s->level, diagnostic_msgs::DiagnosticStatus::WARN);  // images were refused
  // A truncated one (step x height beyond the data) the same way.
  sensor_msgs::Image truncated = good_;
  truncated.header.stamp = ros::Time::now();
  truncated.data.resize(truncated.data.size() / 2);
  ASSERT_TRUE(refusedAndCounted(diagnostics, truncated, "images refused: truncated"));
  pose_.reset();
  ASSERT_TRUE(poseOfAGoodImage());  // alive, and publishing
}

TEST_F(PadDetectorWire, ZeroStampsAreRefusedAndCounted) {
  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  ASSERT_TRUE(poseOfAGoodImage());
  deckland_test::DiagnosticsListener diagnostics(nh_);
  sensor_msgs::Image unstamped = good_;  // ros::Time(0)
  ASSERT_TRUE(refusedAndCounted(diagnostics, unstamped, "dropped stamps zero"));
  pose_.reset();
  ASSERT_TRUE(poseOfAGoodImage());
}

// A camera_info from the future is dropped and counted; the camera in place stays in use.
TEST_F(PadDetectorWire, ACameraInfoFromTheFutureIsDropped) {
  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  ASSERT_TRUE(poseOfAGoodImage());
  deckland_test::DiagnosticsListener diagnostics(nh_);
  const auto before = diagnostics.waitFor(name_, [](const Status&) { return true; });
  ASSERT_TRUE(before);
  const long long n = before->count("camera_info dropped (stamps)");
  ASSERT_GE(n, 0);
  deckland::CameraModel other = camera_;
  other.fx *= 2;  // would double the pad's distance, if it were taken
  other.fy *= 2;
  sensor_msgs::CameraInfo future = deckland_ros::toMsg(other, "camera_optical");
  future.header.stamp = ros::Time::now() + ros::Duration(3600.0);
  info_pub_.publish(future);
  const auto after = diagnostics.waitFor(
      name_, [&](const Status& s) { return s.count("camera_info dropped (stamps)") == n + 1; });
  ASSERT_TRUE(after);
  EXPECT_EQ(after->count("bad camera_info"), before->count("bad camera_info"));
  pose_.reset();
  ASSERT_TRUE(poseOfAGoodImage());
  EXPECT_NEAR(pose_->pose.pose.position.z, 2.0, 0.05);  // still the real camera's scale
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_pad_detector_wire");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
