// rostest: what range_filter and pad_detector report on /diagnostics (diagnostic_updater) when fed
// known bad inputs: every rejection counted exactly, the input rate positive. Waits are on events
// (a diagnostics status with the expected count, a message with a known stamp), never on a sleep.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Range.h>

#include <algorithm>
#include <limits>
#include <optional>

#include "deckland/PadDetection.h"
#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/synthetic_view.h"
#include "deckland_ros/conversions.h"
#include "ros_test_util.h"

namespace {

using deckland_test::DiagnosticsListener;
using deckland_test::kPatienceS;
using deckland_test::Status;

// A stamp after `last` (and now): the filters refuse equal or decreasing stamps.
ros::Time freshStamp(ros::Time* last) {
  ros::Time t = ros::Time::now();
  if (!last->isZero() && t <= *last) t = *last + ros::Duration(0.001);
  *last = t;
  return t;
}

TEST(Diagnostics, RangeFilterCountsEveryRejection) {
  ros::NodeHandle nh;
  DiagnosticsListener diagnostics(nh);
  ros::Publisher pub = nh.advertise<sensor_msgs::Range>("range", 100);
  ASSERT_TRUE(deckland_test::waitForSubscriber(pub));

  sensor_msgs::Range r = deckland_test::ultrasoundRange();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  ros::Time last;
  int sent = 0;
  auto send = [&](float range, const ros::Time& stamp) {
    r.header.stamp = stamp;
    r.range = range;
    pub.publish(r);
    ++sent;
    ros::WallDuration(0.01).sleep();  // pacing only; nothing below depends on it
  };
  for (int i = 0; i < 10; ++i) send(1.0f, freshStamp(&last));
  for (float bad : {nan, nan, nan, inf, -inf}) send(bad, freshStamp(&last));  // 5 not finite
  send(0.0f, freshStamp(&last));   // no echo (HC-SR04 reads 0): below min
  send(0.01f, freshStamp(&last));  // below min
  send(4.5f, freshStamp(&last));   // above max
  for (int i = 0; i < 10; ++i) send(1.0f, freshStamp(&last));
  send(1.0f, ros::Time::now() - ros::Duration(30.0));  // stale: 30 s old (max_age_s 10)
  send(1.0f, ros::Time::now() - ros::Duration(60.0));
  send(1.0f, ros::Time::now() + ros::Duration(30.0));  // from the future
  ASSERT_EQ(sent, 31);

  const auto s = diagnostics.waitFor("range_filter: range filter", [](const Status& st) {
    return st.count("readings") + st.count("dropped stamps too old") +
               st.count("dropped stamps in the future") >=
           31;
  });
  ASSERT_TRUE(s) << "range_filter never reported the 31 readings";
  EXPECT_EQ(s->count("readings"), 28);  // what passed the stamp gate
  EXPECT_EQ(s->count("accepted"), 20);
  EXPECT_EQ(s->count("rejected not finite"), 5);
  EXPECT_EQ(s->count("rejected below min"), 2);
  EXPECT_EQ(s->count("rejected above max"), 1);
  EXPECT_EQ(s->count("rejected by the gate (spikes)"), 0);
  EXPECT_EQ(s->count("rejected tilted"), 0);
  EXPECT_EQ(s->count("rejected out of order"), 0);
  EXPECT_EQ(s->count("dropped stamps too old"), 2);
  EXPECT_EQ(s->count("dropped stamps in the future"), 1);
  // The input rate: published in the same DiagnosticArray, so it has seen the same 31 messages.
  const auto rate = diagnostics.latest("range_filter: range input");
  ASSERT_TRUE(rate);
  EXPECT_EQ(rate->published, s->published);
  EXPECT_EQ(rate->count("Events since startup"), 31);
  EXPECT_GT(rate->number("Actual frequency (Hz)"), 0.0);
}

// The default latency.compensation filters the deck's height in the world, which needs the
// vehicle's state at each reading: without odometry every reading is refused, and the status says
// why instead of a bare "stale".
TEST(Diagnostics, RangeFilterWithCompensationAndNoOdometrySaysSo) {
  ros::NodeHandle nh;
  DiagnosticsListener diagnostics(nh);
  ros::Publisher pub = nh.advertise<sensor_msgs::Range>("deck/range", 100);
  ASSERT_TRUE(deckland_test::waitForSubscriber(pub));
  sensor_msgs::Range r = deckland_test::ultrasoundRange();
  r.range = 1.0f;
  ros::Time last;
  for (int i = 0; i < 5; ++i) {
    r.header.stamp = freshStamp(&last);
    pub.publish(r);
    ros::WallDuration(0.01).sleep();  // pacing only
  }
  const auto s = diagnostics.waitFor("deck/range_filter: range filter", [](const Status& st) {
    return st.count("rejected without a vehicle state") >= 5;
  });
  ASSERT_TRUE(s) << "deck/range_filter never reported the 5 readings refused";
  EXPECT_EQ(s->values.at("latency compensation"), "on");
  EXPECT_EQ(s->count("rejected without a vehicle state"), 5);
  EXPECT_EQ(s->count("readings"), 0);  // none reached the filter
  EXPECT_EQ(s->level, diagnostic_msgs::DiagnosticStatus::WARN);
  EXPECT_NE(s->message.find("the last 5 readings refused without a vehicle state"),
            std::string::npos)
      << s->message;
  EXPECT_NE(s->message.find("/deck/odometry"), std::string::npos) << s->message;
}

class PadDetectorDiagnostics : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string dir = DECKLAND_SOURCE_DIR "/config/";
    pad_ = deckland::loadPadLayout(dir + "pad.yaml");
    camera_ = deckland::loadCameraModel(dir + "camera.yaml");
    image_pub_ = nh_.advertise<sensor_msgs::Image>("image", 10);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera_info", 1, true);
    detection_sub_ = nh_.subscribe("pad_detection", 10, &PadDetectorDiagnostics::onDetection, this);
    ASSERT_TRUE(deckland_test::waitForSubscriber(image_pub_));
    ASSERT_TRUE(deckland_test::waitForPublisher(detection_sub_));
    const deckland::GrayImage img = deckland::renderPadView(
        pad_, camera_, deckland::lookDownPose(1.5, 0.0, 0.0, 0.0, 0.0, 0.0));
    good_.header.frame_id = "camera_optical";
    good_.width = img.width;
    good_.height = img.height;
    good_.step = img.width;
    good_.encoding = "mono8";
    good_.data = img.pixels;
  }
  void onDetection(const deckland::PadDetection::ConstPtr& m) { detection_ = *m; }

  // Publishes good images, freshly stamped, every 0.2 s until one is reported on pad_detection;
  // returns when the node has handled every image sent before (in order on the one connection).
  bool goodImageThrough() {
    const ros::Time since = ros::Time::now();
    ros::WallTime next;
    return deckland_test::waitFor([&] { return detection_ && detection_->header.stamp >= since; },
                                  kPatienceS,
                                  [&] {
                                    if (ros::WallTime::now() < next) return;
                                    good_.header.stamp = freshStamp(&last_);
                                    image_pub_.publish(good_);
                                    next = ros::WallTime::now() + ros::WallDuration(0.2);
                                  });
  }

  ros::NodeHandle nh_;
  deckland::PadLayout pad_;
  deckland::CameraModel camera_;
  ros::Publisher image_pub_, info_pub_;
  ros::Subscriber detection_sub_;
  std::optional<deckland::PadDetection> detection_;
  sensor_msgs::Image good_;
  ros::Time last_;
};

TEST_F(PadDetectorDiagnostics, CountsEveryRejection) {
  DiagnosticsListener diagnostics(nh_);
  const std::string name = "pad_detector: pad detector", input = "pad_detector: image input";
  info_pub_.publish(deckland_ros::toMsg(camera_, "camera_optical"));
  ASSERT_TRUE(goodImageThrough());
  // The baseline: a status published after the node had handled every image sent so far (the
  // images the camera_info may have overtaken count as "without camera_info").
  const ros::Time handled = ros::Time::now();
  const auto base =
      diagnostics.waitFor(name, [&](const Status& s) { return s.published > handled; });
  ASSERT_TRUE(base);
  const auto base_input = diagnostics.latest(input);
  ASSERT_TRUE(base_input);
  EXPECT_GE(base->count("images processed"), 1);

  // One bad input at a time (the detector's image queue is short, as a camera's should be), each
  // followed until its own counter moves.
  auto sendAndWait = [&](sensor_msgs::Image image, const ros::Time& stamp, const std::string& key) {
    image.header.stamp = stamp;
    const long long before = diagnostics.latest(name)->count(key);
    image_pub_.publish(image);
    return diagnostics.waitFor(name, [&](const Status& s) { return s.count(key) == before + 1; })
        .has_value();
  };
  sensor_msgs::Image wrong = good_;
  wrong.encoding = "16UC1";  // a depth camera's encoding
  wrong.step = wrong.width * 2;
  wrong.data.resize(static_cast<std::size_t>(wrong.step) * wrong.height);
  ASSERT_TRUE(sendAndWait(wrong, freshStamp(&last_), "images refused (encoding, size)"));
  ASSERT_TRUE(sendAndWait(good_, ros::Time::now() - ros::Duration(30.0), "dropped stamps too old"));
  ASSERT_TRUE(sendAndWait(good_, ros::Time::now() - ros::Duration(60.0), "dropped stamps too old"));
  ASSERT_TRUE(
      sendAndWait(good_, ros::Time::now() + ros::Duration(30.0), "dropped stamps in the future"));
  ASSERT_TRUE(sendAndWait(good_, last_ - ros::Duration(0.05), "dropped stamps out of order"));
  ASSERT_TRUE(goodImageThrough());  // and it goes on with good images
  const ros::Time done = ros::Time::now();
  const auto s = diagnostics.waitFor(name, [&](const Status& st) { return st.published > done; });
  ASSERT_TRUE(s);
  const auto in = diagnostics.latest(input);
  ASSERT_TRUE(in);

  auto delta = [&](const std::string& key) { return s->count(key) - base->count(key); };
  EXPECT_EQ(delta("images refused (encoding, size)"), 1);
  EXPECT_EQ(delta("dropped stamps too old"), 2);
  EXPECT_EQ(delta("dropped stamps in the future"), 1);
  EXPECT_EQ(delta("dropped stamps out of order"), 1);
  EXPECT_EQ(delta("images without camera_info"), 0);
  EXPECT_EQ(s->count("bad camera_info"), 0);
  EXPECT_GE(delta("images processed"), 1);
  EXPECT_EQ(s->level, diagnostic_msgs::DiagnosticStatus::WARN);  // images were refused
  // Every image that reached the node is in exactly one of the counts.
  EXPECT_EQ(in->count("Events since startup"),
            s->count("images processed") + s->count("images refused (encoding, size)") +
                s->count("images without camera_info") + s->count("dropped stamps too old") +
                s->count("dropped stamps in the future") + s->count("dropped stamps out of order"));
  EXPECT_GE(in->count("Events since startup") - base_input->count("Events since startup"), 6);
  EXPECT_GT(in->number("Actual frequency (Hz)"), 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_diagnostics");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
