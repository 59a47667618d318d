// Messages <-> libdeckland types: frames, units, covariance layout, the Odometry twist convention.
#include <gtest/gtest.h>
#include <tf2_eigen/tf2_eigen.h>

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

TEST(RosConversions, VehicleStateAndRangeRoundTrip) {
  deckland::VehicleState s;
  s.stamp_s = 3.5;
  s.position_w = {1, 2, 3};
  s.velocity_w = {0.5, -0.2, 0.1};
  s.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.1, 1).normalized()));
  const nav_msgs::Odometry m = deckland_ros::toMsg(s, "map", "base_link");
  EXPECT_EQ(m.child_frame_id, "base_link");
  const deckland::VehicleState back = fromMsg(m);
  EXPECT_NEAR(back.stamp_s, 3.5, 1e-9);
  EXPECT_NEAR((back.velocity_w - s.velocity_w).norm(), 0.0, 1e-12);  // twist went through the body
  EXPECT_NEAR((back.position_w - s.position_w).norm(), 0.0, 1e-12);
  const deckland_ros::RangeReading r{2.0, 1.25, 0.02, 4.0};
  const sensor_msgs::Range rm = deckland_ros::toMsg(r, "rangefinder", 0.26);
  EXPECT_EQ(rm.radiation_type, sensor_msgs::Range::ULTRASOUND);
  const deckland_ros::RangeReading rb = fromMsg(rm);
  EXPECT_NEAR(rb.range_m, 1.25, 1e-6);
  EXPECT_NEAR(rb.max_range_m, 4.0, 1e-6);
  const std::uint8_t px[6] = {1, 2, 9, 3, 4, 9};  // 2x2 image with a padded stride of 3
  const sensor_msgs::Image im =
      deckland_ros::toMsg(deckland::GrayImageView{px, 2, 2, 3}, 1.0, "cam");
  EXPECT_EQ(im.step, 2u);
  EXPECT_EQ(im.data, (std::vector<std::uint8_t>{1, 2, 3, 4}));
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
  // Not given: NaN both ways (the motor cut reads the height alone; the velocity is of the stamp).
  EXPECT_TRUE(std::isnan(back.reading_height_m));
  EXPECT_TRUE(std::isnan(back.velocity_stamp_s));
  est.reading_height_m = 0.85;
  est.velocity_stamp_s = 3.85;
  const auto given = fromMsg(toMsg(est, "rangefinder"));
  EXPECT_DOUBLE_EQ(given.reading_height_m, 0.85);
  EXPECT_NEAR(given.velocity_stamp_s, 3.85, 1e-9);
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

namespace {
sensor_msgs::Image image(const std::string& encoding, int channels) {
  sensor_msgs::Image img;
  img.width = 4;
  img.height = 2;
  img.encoding = encoding;
  img.step = 4 * channels + 3;  // padded rows
  img.data.assign(img.step * img.height, 0);
  for (int c = 0; c < channels; ++c) img.data[img.step + 2 * channels + c] = (c == 0 ? 200 : 10);
  return img;
}
}  // namespace

TEST(RosConversions, Mono8IsUsedInPlace) {
  const auto img = image("mono8", 1);
  std::vector<std::uint8_t> storage;
  deckland::GrayImageView view;
  std::string error;
  ASSERT_TRUE(deckland_ros::toGray(img, storage, &view, &error)) << error;
  EXPECT_EQ(view.data, img.data.data());
  EXPECT_EQ(view.stride, 7);  // the padded step, kept
  EXPECT_EQ(view.data[view.stride + 2], 200);
}

TEST(RosConversions, ColourBecomesLumaWithTheRightChannelOrder) {
  std::vector<std::uint8_t> storage;
  deckland::GrayImageView view;
  std::string error;
  ASSERT_TRUE(deckland_ros::toGray(image("rgb8", 3), storage, &view, &error)) << error;
  EXPECT_EQ(view.stride, 4);
  EXPECT_EQ(view.data[4 + 2], (77 * 200 + 150 * 10 + 29 * 10) >> 8);  // red pixel
  ASSERT_TRUE(deckland_ros::toGray(image("bgr8", 3), storage, &view, &error)) << error;
  EXPECT_EQ(view.data[4 + 2], (77 * 10 + 150 * 10 + 29 * 200) >> 8);  // first byte is blue
}

TEST(RosConversions, RefusesOtherEncodingsAndMalformedImages) {
  std::vector<std::uint8_t> storage;
  deckland::GrayImageView view;
  std::string error;
  EXPECT_FALSE(deckland_ros::toGray(image("16UC1", 2), storage, &view, &error));
  EXPECT_NE(error.find("16UC1"), std::string::npos);
  auto img = image("mono8", 1);
  img.data.resize(5);
  EXPECT_FALSE(deckland_ros::toGray(img, storage, &view, &error));
  EXPECT_NE(error.find("malformed"), std::string::npos);
}

TEST(RosConversions, CameraInfo) {
  sensor_msgs::CameraInfo info;
  deckland::CameraModel cam;
  std::string error;
  EXPECT_FALSE(deckland_ros::fromMsg(info, &cam, &error));  // all zero
  EXPECT_NE(error.find("all-zero"), std::string::npos);
  info.width = 640;
  info.height = 480;
  info.K = {530, 0, 319.5, 0, 531, 239.5, 0, 0, 1};
  info.distortion_model = "plumb_bob";
  info.D = {0.1, -0.1, 0, 0, 0};
  ASSERT_TRUE(deckland_ros::fromMsg(info, &cam, &error)) << error;
  EXPECT_DOUBLE_EQ(cam.fy, 531);
  EXPECT_DOUBLE_EQ(cam.distortion[1], -0.1);
  const auto back = deckland_ros::toMsg(cam, "camera_optical");  // and back again
  EXPECT_EQ(back.K, info.K);
  EXPECT_EQ(back.D, info.D);
  EXPECT_EQ(back.header.frame_id, "camera_optical");
  info.distortion_model = "equidistant";
  EXPECT_FALSE(deckland_ros::fromMsg(info, &cam, &error));
  info.distortion_model = "plumb_bob";
  info.width = 0;
  EXPECT_FALSE(deckland_ros::fromMsg(info, &cam, &error));
}

TEST(RosConversions, VehicleStateFromATfLookup) {
  // world -> base_link as tf2 returns it: 1 m east, 2 m north, 3 m up, heading 90 deg, rolled.
  const Eigen::Quaterniond q_wb(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  geometry_msgs::TransformStamped wTb;
  wTb.header.stamp = ros::Time(42, 250000000);
  wTb.header.frame_id = "map";
  wTb.child_frame_id = "base_link";
  wTb.transform.translation.x = 1.0;
  wTb.transform.translation.y = 2.0;
  wTb.transform.translation.z = 3.0;
  // not quite unit, as a hand-written transform may be: normalised on the way in
  wTb.transform.rotation.w = 2.0 * q_wb.w();
  wTb.transform.rotation.x = 2.0 * q_wb.x();
  wTb.transform.rotation.y = 2.0 * q_wb.y();
  wTb.transform.rotation.z = 2.0 * q_wb.z();
  const deckland::VehicleState s = deckland_ros::fromTransform(wTb, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_DOUBLE_EQ(s.stamp_s, 42.25);
  EXPECT_NEAR((s.position_w - Eigen::Vector3d(1, 2, 3)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.q_wb.angularDistance(q_wb), 0.0, 1e-9);
  EXPECT_NEAR(s.q_wb.norm(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.velocity_w.x(), 0.5);  // as given: tf has no velocity
  // The body's x axis (nose) points to the world's +y.
  EXPECT_NEAR((s.q_wb * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-9);
  EXPECT_TRUE(deckland_ros::fromTransform(wTb).velocity_w.isZero());

  // Inverse, through tf2's own conversion: the same isometry as tf2_eigen makes of it.
  const geometry_msgs::TransformStamped back = deckland_ros::toTransform(s, "map", "base_link");
  EXPECT_EQ(back.header.frame_id, "map");
  EXPECT_EQ(back.child_frame_id, "base_link");
  EXPECT_EQ(back.header.stamp, wTb.header.stamp);
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.translation() = Eigen::Vector3d(1, 2, 3);
  wMb.linear() = q_wb.toRotationMatrix();
  EXPECT_TRUE(tf2::transformToEigen(back).isApprox(wMb, 1e-9));
}

TEST(RosConversions, LandingStateAsAnRvizText) {
  deckland::LandingStatus status;
  status.state = "descending";
  status.aborts = 2;
  deckland::RangeEstimate h;
  h.valid = true;
  h.stale = false;
  h.height_m = 1.234;
  const auto m = deckland_ros::toMarker(status, &h, true, "base_link", 0.6);
  EXPECT_EQ(m.type, visualization_msgs::Marker::TEXT_VIEW_FACING);
  EXPECT_EQ(m.action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(m.header.frame_id, "base_link");
  EXPECT_TRUE(m.header.stamp.isZero());
  EXPECT_TRUE(m.frame_locked);
  EXPECT_DOUBLE_EQ(m.pose.position.z, 0.6);
  EXPECT_DOUBLE_EQ(m.pose.orientation.w, 1.0);
  EXPECT_GT(m.scale.z, 0.0);
  EXPECT_EQ(m.color.a, 1.0f);
  EXPECT_EQ(m.text, "descending\nh 1.23 m\naborts 2");
  h.stale = true;  // a stale or invalid height is not shown
  EXPECT_EQ(deckland_ros::toMarker(status, &h, true, "base_link", 0.6).text,
            "descending\nh --\naborts 2");
  h.stale = false;
  h.valid = false;
  EXPECT_EQ(deckland_ros::toMarker(status, &h, true, "base_link", 0.6).text,
            "descending\nh --\naborts 2");
  status.state = "ascending";
  const auto lost = deckland_ros::toMarker(status, nullptr, false, "base_link", 0.6);
  EXPECT_EQ(lost.text, "ascending\nh --\naborts 2\nno odometry");
  EXPECT_LT(lost.color.b, lost.color.r);  // amber
}

// --- images off the wire: every size in 64 bits, held against the data -------------------------

namespace {
using deckland_ros::ImageProblem;

ImageProblem problemOf(const sensor_msgs::Image& img, std::string* error) {
  std::vector<std::uint8_t> storage;
  deckland::GrayImageView view;
  ImageProblem problem = ImageProblem::kNone;
  const bool ok = deckland_ros::toGray(img, storage, &view, error, &problem);
  EXPECT_EQ(ok, problem == ImageProblem::kNone);
  EXPECT_EQ(deckland_ros::checkImage(img, nullptr), problem);  // the same verdict alone
  return problem;
}

sensor_msgs::Image sized(const std::string& encoding, std::uint32_t width, std::uint32_t height,
                         std::uint32_t step, std::size_t bytes) {
  sensor_msgs::Image img;
  img.encoding = encoding;
  img.width = width;
  img.height = height;
  img.step = step;
  img.data.assign(bytes, 0);
  return img;
}
}  // namespace

// width * 3 wraps to 2 in 32 bits: this message passed the check and the conversion then read
// 4 GiB past its 2 bytes.
TEST(RosConversions, WidthTimesChannelsDoesNotWrap) {
  std::string error;
  EXPECT_EQ(problemOf(sized("rgb8", 0x55555556u, 1, 2, 2), &error), ImageProblem::kTooLarge);
  EXPECT_NE(error.find("too large"), std::string::npos) << error;
  EXPECT_NE(error.find("1431655766x1"), std::string::npos) << error;  // the message's own numbers
  // ... and with 4 channels (0x40000001 * 4 wraps to 4)
  EXPECT_EQ(problemOf(sized("bgra8", 0x40000001u, 1, 4, 4), &error), ImageProblem::kTooLarge);
}

// step * height wraps to 0 in 32 bits (0x10000000 * 16): refused as truncated, not accepted.
TEST(RosConversions, StepTimesHeightDoesNotWrap) {
  std::string error;
  EXPECT_EQ(problemOf(sized("mono8", 1, 16, 0x10000000u, 0), &error), ImageProblem::kTruncated);
  EXPECT_NE(error.find("4294967296"), std::string::npos) << error;  // step x height, in 64 bits
}

TEST(RosConversions, StepShorterThanARowIsRefused) {
  std::string error;
  EXPECT_EQ(problemOf(sized("rgb8", 10, 2, 29, 58), &error), ImageProblem::kStepTooShort);
  EXPECT_NE(error.find("30 bytes"), std::string::npos) << error;
  EXPECT_EQ(problemOf(sized("rgb8", 10, 2, 30, 60), &error), ImageProblem::kNone) << error;
}

TEST(RosConversions, DataShorterThanStepTimesHeightIsRefused) {
  std::string error;
  EXPECT_EQ(problemOf(sized("mono8", 10, 3, 12, 35), &error), ImageProblem::kTruncated);
  EXPECT_NE(error.find("expected 36 bytes"), std::string::npos) << error;
  // More data than step x height is harmless: used as far as the rows go.
  EXPECT_EQ(problemOf(sized("mono8", 10, 3, 12, 40), &error), ImageProblem::kNone) << error;
}

TEST(RosConversions, UnknownEncodingsAreRefused) {
  std::string error;
  for (const char* e : {"", "16UC1", "mono16", "yuv422", "bayer_rggb8", "MONO8", "32FC1"}) {
    EXPECT_EQ(problemOf(sized(e, 4, 4, 16, 64), &error), ImageProblem::kEncoding) << e;
    EXPECT_NE(error.find("unsupported image encoding"), std::string::npos) << error;
  }
}

TEST(RosConversions, ZeroSizesAreRefused) {
  std::string error;
  EXPECT_EQ(problemOf(sized("mono8", 0, 4, 0, 0), &error), ImageProblem::kEmpty);
  EXPECT_EQ(problemOf(sized("mono8", 4, 0, 4, 0), &error), ImageProblem::kEmpty);
  EXPECT_EQ(problemOf(sized("rgb8", 0, 0, 0, 0), &error), ImageProblem::kEmpty);
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
}

TEST(RosConversions, HugeSizesAreRefusedBeforeAnyAllocation) {
  std::string error;
  const std::uint32_t side = deckland_ros::kMaxImageSidePx;
  // One past the side limit, one past the pixel limit, a step over 2 GiB: no byte of data needed.
  EXPECT_EQ(problemOf(sized("mono8", side + 1, 1, side + 1, 0), &error), ImageProblem::kTooLarge);
  EXPECT_EQ(problemOf(sized("mono8", 1, side + 1, 1, 0), &error), ImageProblem::kTooLarge);
  EXPECT_EQ(problemOf(sized("mono8", side, side, side, 0), &error), ImageProblem::kTooLarge);
  EXPECT_EQ(problemOf(sized("mono8", 1, 1, 0x80000000u, 0), &error), ImageProblem::kTooLarge);
  // At the side limit with a small height: accepted once the data is there.
  EXPECT_EQ(problemOf(sized("mono8", side, 2, side, 2 * side), &error), ImageProblem::kNone)
      << error;
}

TEST(RosConversions, ImageProblemsHaveNames) {
  EXPECT_STREQ(deckland_ros::toString(ImageProblem::kTruncated), "truncated");
  EXPECT_STREQ(deckland_ros::toString(ImageProblem::kStepTooShort), "step too short");
}

// --- camera_info ---------------------------------------------------------------------------------

namespace {
sensor_msgs::CameraInfo calibrated() {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = "camera_optical";
  info.width = 640;
  info.height = 480;
  info.K = {530, 0, 319.5, 0, 531, 239.5, 0, 0, 1};
  info.distortion_model = "plumb_bob";
  info.D = {0.1, -0.1, 0, 0, 0};
  info.P = {520, 0, 318, 0, 0, 521, 238, 0, 0, 0, 1, 0};
  return info;
}
}  // namespace

TEST(RosConversions, CameraInfoRefusesWhatCannotBeACamera) {
  deckland::CameraModel cam;
  std::string error;
  auto info = calibrated();
  info.K[0] = std::nan("");
  EXPECT_FALSE(deckland_ros::fromMsg(info, &cam, &error));
  EXPECT_NE(error.find("not finite"), std::string::npos) << error;
  info = calibrated();
  info.D[2] = INFINITY;
  EXPECT_FALSE(deckland_ros::fromMsg(info, &cam, &error));
  info = calibrated();
  info.width = 0x80000000u;  // an int of -2^31 once cast
  EXPECT_FALSE(deckland_ros::fromMsg(info, &cam, &error));
  EXPECT_NE(error.find("image size"), std::string::npos) << error;
  info = calibrated();
  info.K[4] = -531;
  EXPECT_FALSE(deckland_ros::fromMsg(info, &cam, &error));
  info = calibrated();
  info.D.resize(8);  // rational_polynomial's length under plumb_bob
  EXPECT_FALSE(deckland_ros::fromMsg(info, &cam, &error));
  EXPECT_NE(error.find("5 coefficients"), std::string::npos) << error;
}

// The fisheye model is not modelled: the error says what to do instead.
TEST(RosConversions, EquidistantOnTheRawImageSaysToRectify) {
  deckland::CameraModel cam;
  std::string error;
  auto info = calibrated();
  info.distortion_model = "equidistant";
  info.D = {0.01, -0.002, 0.0005, 0.0};
  EXPECT_FALSE(deckland_ros::fromMsg(info, &cam, &error));
  EXPECT_NE(error.find("image_proc"), std::string::npos) << error;
  EXPECT_NE(error.find("image_rect"), std::string::npos) << error;
  // ... and the rectified image of the same camera is accepted.
  ASSERT_TRUE(deckland_ros::rectifiedFromMsg(info, &cam, &error)) << error;
  EXPECT_FALSE(cam.hasDistortion());
}

// image_rect: the intrinsics are P's, the distortion none, whatever D says.
TEST(RosConversions, RectifiedCameraComesFromP) {
  deckland::CameraModel cam;
  std::string error;
  ASSERT_TRUE(deckland_ros::rectifiedFromMsg(calibrated(), &cam, &error)) << error;
  EXPECT_DOUBLE_EQ(cam.fx, 520);
  EXPECT_DOUBLE_EQ(cam.fy, 521);
  EXPECT_DOUBLE_EQ(cam.cx, 318);
  EXPECT_DOUBLE_EQ(cam.cy, 238);
  EXPECT_FALSE(cam.hasDistortion());
  EXPECT_EQ(cam.name, "camera_optical");
  // A rectified image with zero distortion in camera_info is also fine as a raw one.
  auto zero_d = calibrated();
  zero_d.D = {0, 0, 0, 0, 0};
  ASSERT_TRUE(deckland_ros::fromMsg(zero_d, &cam, &error)) << error;
  EXPECT_FALSE(cam.hasDistortion());
  auto no_p = calibrated();
  no_p.P = {};
  EXPECT_FALSE(deckland_ros::rectifiedFromMsg(no_p, &cam, &error));
  EXPECT_NE(error.find("needs P"), std::string::npos) << error;
  EXPECT_FALSE(deckland_ros::rectifiedFromMsg(sensor_msgs::CameraInfo(), &cam, &error));
  EXPECT_NE(error.find("all-zero"), std::string::npos) << error;
}

// --- quaternions ---------------------------------------------------------------------------------

namespace {
geometry_msgs::Quaternion quaternion(double x, double y, double z, double w) {
  geometry_msgs::Quaternion q;
  q.x = x;
  q.y = y;
  q.z = z;
  q.w = w;
  return q;
}
}  // namespace

TEST(RosConversions, QuaternionsNearUnitAreNormalisedOthersRefused) {
  using deckland_ros::QuaternionProblem;
  Eigen::Quaterniond q;
  std::string error;
  const double s = std::sqrt(0.5);
  EXPECT_EQ(deckland_ros::toUnitQuaternion(quaternion(0, 0, s, s), &q, &error),
            QuaternionProblem::kNone);
  EXPECT_NEAR(q.norm(), 1.0, 1e-15);
  // 0.05 % long: normalised
  EXPECT_EQ(deckland_ros::toUnitQuaternion(quaternion(0, 0, 0, 1.0005), &q, &error),
            QuaternionProblem::kNone);
  EXPECT_NEAR(q.w(), 1.0, 1e-15);
  // 0.2 % long, and half: refused
  EXPECT_EQ(deckland_ros::toUnitQuaternion(quaternion(0, 0, 0, 1.002), &q, &error),
            QuaternionProblem::kNotUnit);
  EXPECT_NE(error.find("norm 1.002"), std::string::npos) << error;
  EXPECT_EQ(deckland_ros::toUnitQuaternion(quaternion(0, 0, 0, 0.5), &q, &error),
            QuaternionProblem::kNotUnit);
  EXPECT_EQ(deckland_ros::toUnitQuaternion(quaternion(0, 0, 0, 0), &q, &error),
            QuaternionProblem::kZero);
  EXPECT_NE(error.find("zero quaternion"), std::string::npos) << error;
  EXPECT_EQ(deckland_ros::toUnitQuaternion(quaternion(NAN, 0, 0, 1), &q, &error),
            QuaternionProblem::kNotFinite);
  EXPECT_EQ(deckland_ros::toUnitQuaternion(quaternion(0, INFINITY, 0, 1), &q, &error),
            QuaternionProblem::kNotFinite);
  // Finite components whose norm overflows
  EXPECT_EQ(deckland_ros::toUnitQuaternion(quaternion(1e300, 1e300, 0, 0), &q, &error),
            QuaternionProblem::kNotUnit);
}

// A default-constructed Odometry has the zero quaternion: it used to read as a level vehicle.
TEST(RosConversions, CheckedOdometryRefusesZeroQuaternionAndNonFinite) {
  deckland::VehicleState s;
  std::string error;
  deckland_ros::QuaternionProblem problem{};
  nav_msgs::Odometry odom;
  EXPECT_FALSE(deckland_ros::fromMsg(odom, &s, &error, &problem));
  EXPECT_EQ(problem, deckland_ros::QuaternionProblem::kZero);
  EXPECT_NE(error.find("odometry orientation"), std::string::npos) << error;
  odom.pose.pose.orientation.w = 1.0;
  odom.pose.pose.position.z = 2.0;
  odom.twist.twist.linear.x = 0.5;
  ASSERT_TRUE(deckland_ros::fromMsg(odom, &s, &error, &problem)) << error;
  EXPECT_EQ(problem, deckland_ros::QuaternionProblem::kNone);
  EXPECT_DOUBLE_EQ(s.position_w.z(), 2.0);
  EXPECT_DOUBLE_EQ(s.velocity_w.x(), 0.5);
  odom.pose.pose.position.x = NAN;
  EXPECT_FALSE(deckland_ros::fromMsg(odom, &s, &error));
  EXPECT_NE(error.find("position"), std::string::npos) << error;
  odom.pose.pose.position.x = 0.0;
  odom.twist.twist.linear.y = -INFINITY;
  EXPECT_FALSE(deckland_ros::fromMsg(odom, &s, &error));
  EXPECT_NE(error.find("velocity"), std::string::npos) << error;
  odom.twist.twist.linear.y = 0.0;
  odom.pose.pose.orientation.w = 1.01;  // 1 % long
  EXPECT_FALSE(deckland_ros::fromMsg(odom, &s, &error, &problem));
  EXPECT_EQ(problem, deckland_ros::QuaternionProblem::kNotUnit);
}

TEST(RosConversions, CheckedTransformRefusesBadRotations) {
  deckland::VehicleState s;
  std::string error;
  geometry_msgs::TransformStamped wTb;
  EXPECT_FALSE(deckland_ros::fromTransform(wTb, Eigen::Vector3d::Zero(), &s, &error));
  EXPECT_NE(error.find("transform rotation"), std::string::npos) << error;
  wTb.transform.rotation.z = 1.0;
  wTb.transform.translation.x = 4.0;
  ASSERT_TRUE(deckland_ros::fromTransform(wTb, Eigen::Vector3d(1, 0, 0), &s, &error)) << error;
  EXPECT_NEAR((s.q_wb * Eigen::Vector3d::UnitX() - Eigen::Vector3d(-1, 0, 0)).norm(), 0, 1e-12);
  EXPECT_FALSE(deckland_ros::fromTransform(wTb, Eigen::Vector3d(NAN, 0, 0), &s, &error));
  wTb.transform.translation.y = INFINITY;
  EXPECT_FALSE(deckland_ros::fromTransform(wTb, Eigen::Vector3d::Zero(), &s, &error));
}

TEST(RosConversions, CheckedPadPoseRefusesBadQuaternionAndCovariance) {
  deckland::PadEstimate est;
  deckland::PadEstimate good;
  good.cMp = Eigen::Translation3d(0.1, 0.2, 2.0) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  good.covariance = 0.01 * Eigen::Matrix<double, 6, 6>::Identity();
  std::string error;
  auto msg = toMsg(good, "camera_optical");
  ASSERT_TRUE(deckland_ros::fromMsg(msg, true, &est, &error)) << error;
  EXPECT_TRUE(est.cMp.isApprox(good.cMp, 1e-12));
  EXPECT_TRUE(est.reliable);
  auto bad = msg;
  bad.pose.pose.orientation = quaternion(0, 0, 0, 0);  // would read as a level deck
  EXPECT_FALSE(deckland_ros::fromMsg(bad, true, &est, &error));
  EXPECT_NE(error.find("zero quaternion"), std::string::npos) << error;
  bad = msg;
  bad.pose.pose.position.z = NAN;
  EXPECT_FALSE(deckland_ros::fromMsg(bad, true, &est, &error));
  bad = msg;
  bad.pose.covariance[7] = -0.01;
  EXPECT_FALSE(deckland_ros::fromMsg(bad, true, &est, &error));
  EXPECT_NE(error.find("negative variance"), std::string::npos) << error;
  bad = msg;
  bad.pose.covariance[3] = INFINITY;
  EXPECT_FALSE(deckland_ros::fromMsg(bad, true, &est, &error));
}

TEST(RosConversions, CheckedImuFollowsRep145AndRefusesBadOrientation) {
  deckland_ros::ImuReading r;
  std::string error;
  sensor_msgs::Imu imu;
  imu.header.stamp = ros::Time(5.0);
  imu.orientation_covariance[0] = -1;  // no orientation: its zero quaternion is not read
  imu.linear_acceleration.z = 9.81;
  imu.angular_velocity.x = 0.1;
  ASSERT_TRUE(deckland_ros::fromMsg(imu, &r, &error)) << error;
  EXPECT_FALSE(r.has_orientation);
  EXPECT_TRUE(r.has_linear_acceleration);
  EXPECT_DOUBLE_EQ(r.linear_acceleration_b.z(), 9.81);
  EXPECT_DOUBLE_EQ(r.angular_velocity_b.x(), 0.1);
  EXPECT_DOUBLE_EQ(r.stamp_s, 5.0);
  imu.orientation_covariance[0] = 0.0;  // now it claims one: the zero quaternion is refused
  deckland_ros::QuaternionProblem problem{};
  EXPECT_FALSE(deckland_ros::fromMsg(imu, &r, &error, &problem));
  EXPECT_EQ(problem, deckland_ros::QuaternionProblem::kZero);
  imu.orientation.w = 1.0;
  ASSERT_TRUE(deckland_ros::fromMsg(imu, &r, &error)) << error;
  EXPECT_TRUE(r.has_orientation);
  imu.linear_acceleration.x = NAN;
  EXPECT_FALSE(deckland_ros::fromMsg(imu, &r, &error));
  EXPECT_NE(error.find("linear acceleration"), std::string::npos) << error;
  imu.linear_acceleration_covariance[0] = -1;  // not provided: not read
  EXPECT_TRUE(deckland_ros::fromMsg(imu, &r, &error)) << error;
}

TEST(RosConversions, CheckedRangeRefusesUnusableLimits) {
  deckland_ros::RangeReading r;
  std::string error;
  sensor_msgs::Range m;
  m.min_range = 0.02f;
  m.max_range = 4.0f;
  m.range = INFINITY;  // REP-117 "too far": passed on for the filter to count
  ASSERT_TRUE(deckland_ros::fromMsg(m, &r, &error)) << error;
  EXPECT_TRUE(std::isinf(r.range_m));
  m.max_range = NAN;
  EXPECT_FALSE(deckland_ros::fromMsg(m, &r, &error));
  m.max_range = 0.01f;  // below min
  EXPECT_FALSE(deckland_ros::fromMsg(m, &r, &error));
  EXPECT_NE(error.find("min < max"), std::string::npos) << error;
}

TEST(RosConversions, TimesOutOfRangeAreClamped) {
  EXPECT_TRUE(deckland_ros::toRosTime(-5.0).isZero());
  EXPECT_TRUE(deckland_ros::toRosTime(NAN).isZero());
  EXPECT_EQ(deckland_ros::toRosTime(1e12).sec, 4294967295u);  // ros::Time would throw
  EXPECT_EQ(deckland_ros::toRosTime(INFINITY).sec, 4294967295u);
  EXPECT_DOUBLE_EQ(deckland_ros::toRosTime(12.5).toSec(), 12.5);
}
