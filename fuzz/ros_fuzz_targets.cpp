#include "ros_fuzz_targets.h"

#include <ros/serialization.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "deckland_ros/sensor_conversions.h"

namespace deckland::fuzz {
namespace {

[[noreturn]] void bug(const std::string& what) {
  std::fprintf(stderr, "deckland fuzz target ros_messages: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

#define DECKLAND_ROS_FUZZ_CHECK(cond)             \
  do {                                            \
    if (!(cond)) bug("invariant broken: " #cond); \
  } while (0)

/// roscpp's input stream, with one check more: an array (or string) may not claim more elements
/// than the bytes left could hold. roscpp resizes a vector to the length a message claims before
/// it reads the elements, so a few bytes claiming 2^32 elements allocate gigabytes (see
/// docs/ros.md, Security); the nodes get their messages from roscpp, the fuzz target only wants
/// the messages bytes can hold.
struct CheckedIStream : ros::serialization::IStream {
  using ros::serialization::IStream::IStream;
  template <typename T>
  void next(T& t) {
    ros::serialization::deserialize(*this, t);
  }
  template <typename T, typename A>
  void next(std::vector<T, A>& v) {
    checkLength(ros::message_traits::IsSimple<T>::value ? sizeof(T) : 1);
    ros::serialization::deserialize(*this, v);
  }
  void next(std::string& s) {
    checkLength(1);
    ros::serialization::deserialize(*this, s);
  }

 private:
  void checkLength(std::size_t element_bytes) {
    if (getLength() < 4) return;  // deserialize() throws the overrun
    std::uint32_t len = 0;
    std::memcpy(&len, getData(), sizeof len);
    if (static_cast<std::uint64_t>(len) * element_bytes > getLength() - 4) {
      throw ros::serialization::StreamOverrunException("an array longer than the message");
    }
  }
};

template <typename M>
bool deserialise(const std::uint8_t* data, std::size_t size, M* msg) {
  // One byte more than the message: never a null buffer, even for an empty message (roscpp's
  // receive buffer is never null; stream arithmetic on a null pointer is undefined).
  std::vector<std::uint8_t> bytes(size + 1, 0);
  std::copy(data, data + size, bytes.begin());
  CheckedIStream in(bytes.data(), static_cast<std::uint32_t>(size));
  try {
    ros::serialization::Serializer<M>::read(in, *msg);
  } catch (const ros::serialization::StreamOverrunException&) {
    return false;  // the bytes do not hold a message of this type
  }
  return true;
}

bool unitQuaternion(const Eigen::Quaterniond& q) {
  return q.coeffs().allFinite() && std::abs(q.norm() - 1.0) < 1e-9;
}

void image(const sensor_msgs::Image& msg) {
  std::vector<std::uint8_t> storage;
  deckland::GrayImageView view;
  std::string error;
  deckland_ros::ImageProblem problem = deckland_ros::ImageProblem::kNone;
  const bool ok = deckland_ros::toGray(msg, storage, &view, &error, &problem);
  DECKLAND_ROS_FUZZ_CHECK(ok == (problem == deckland_ros::ImageProblem::kNone));
  DECKLAND_ROS_FUZZ_CHECK(deckland_ros::checkImage(msg, nullptr) == problem);
  if (!ok) {
    DECKLAND_ROS_FUZZ_CHECK(!error.empty());
    return;
  }
  DECKLAND_ROS_FUZZ_CHECK(view.width == static_cast<int>(msg.width));
  DECKLAND_ROS_FUZZ_CHECK(view.height == static_cast<int>(msg.height));
  DECKLAND_ROS_FUZZ_CHECK(view.width > 0 && view.height > 0 && view.stride >= view.width);
  // Every pixel of the view is read: one past the data is an ASan report.
  unsigned sum = 0;
  for (int y = 0; y < view.height; ++y) {
    for (int x = 0; x < view.width; ++x)
      sum += view.data[static_cast<std::size_t>(y) * view.stride + x];
  }
  if (sum == 1) std::fprintf(stderr, "%s", "");  // keep the reads
}

void cameraInfo(const sensor_msgs::CameraInfo& msg) {
  deckland::CameraModel cam;
  std::string error;
  for (bool rectified : {false, true}) {
    const bool ok = rectified ? deckland_ros::rectifiedFromMsg(msg, &cam, &error)
                              : deckland_ros::fromMsg(msg, &cam, &error);
    if (!ok) {
      DECKLAND_ROS_FUZZ_CHECK(!error.empty());
      continue;
    }
    cam.validate();  // what was accepted validates (throws otherwise: a bug)
    DECKLAND_ROS_FUZZ_CHECK(cam.width_px > 0 && cam.height_px > 0);
    DECKLAND_ROS_FUZZ_CHECK(cam.width_px <= static_cast<int>(deckland_ros::kMaxImageSidePx));
    DECKLAND_ROS_FUZZ_CHECK(std::isfinite(cam.fx) && std::isfinite(cam.cy));
    if (rectified) DECKLAND_ROS_FUZZ_CHECK(!cam.hasDistortion());
    (void)cam.project(Eigen::Vector3d(0.1, -0.2, 2.0));
    (void)cam.undistortPixel(Eigen::Vector2d(cam.cx + 1.0, cam.cy - 1.0));
  }
}

void range(const sensor_msgs::Range& msg) {
  deckland_ros::RangeReading r;
  std::string error;
  (void)deckland_ros::fromMsg(msg);
  if (!deckland_ros::fromMsg(msg, &r, &error)) return;
  DECKLAND_ROS_FUZZ_CHECK(std::isfinite(r.min_range_m) && std::isfinite(r.max_range_m));
  DECKLAND_ROS_FUZZ_CHECK(r.min_range_m >= 0.0 && r.min_range_m < r.max_range_m);
}

void odometry(const nav_msgs::Odometry& msg) {
  deckland::VehicleState s;
  std::string error;
  (void)deckland_ros::fromMsg(msg);  // the unchecked conversion must not crash either
  if (!deckland_ros::fromMsg(msg, &s, &error)) {
    DECKLAND_ROS_FUZZ_CHECK(!error.empty());
  } else {
    DECKLAND_ROS_FUZZ_CHECK(unitQuaternion(s.q_wb));
    DECKLAND_ROS_FUZZ_CHECK(s.position_w.allFinite() && s.velocity_w.allFinite());
    // ... and back to a message and a tf
    (void)deckland_ros::toMsg(s, "map", "base_link");
  }
  geometry_msgs::TransformStamped t;
  t.header = msg.header;
  t.transform.translation.x = msg.pose.pose.position.x;
  t.transform.translation.y = msg.pose.pose.position.y;
  t.transform.translation.z = msg.pose.pose.position.z;
  t.transform.rotation = msg.pose.pose.orientation;
  if (deckland_ros::fromTransform(t, Eigen::Vector3d::Zero(), &s, &error)) {
    DECKLAND_ROS_FUZZ_CHECK(unitQuaternion(s.q_wb) && s.position_w.allFinite());
    (void)deckland_ros::toTransform(s, "map", "base_link");
  }
}

void padPose(const geometry_msgs::PoseWithCovarianceStamped& msg) {
  deckland::PadEstimate est;
  std::string error;
  (void)deckland_ros::fromMsg(msg, true);
  if (!deckland_ros::fromMsg(msg, true, &est, &error)) return;
  DECKLAND_ROS_FUZZ_CHECK(est.cMp.matrix().allFinite());
  const Eigen::Matrix3d R = est.cMp.linear();
  DECKLAND_ROS_FUZZ_CHECK((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9);
  DECKLAND_ROS_FUZZ_CHECK(est.covariance.allFinite() &&
                          (est.covariance.diagonal().array() >= 0).all());
  (void)deckland_ros::toMsg(est, "camera_optical");
}

void imu(const sensor_msgs::Imu& msg) {
  deckland_ros::ImuReading r;
  std::string error;
  if (!deckland_ros::fromMsg(msg, &r, &error)) return;
  if (r.has_orientation) DECKLAND_ROS_FUZZ_CHECK(unitQuaternion(r.q_wb));
  DECKLAND_ROS_FUZZ_CHECK(r.angular_velocity_b.allFinite() && r.linear_acceleration_b.allFinite());
}

template <typename M>
void run(const std::uint8_t* data, std::size_t size, void (*convert)(const M&)) {
  M msg;
  if (!deserialise(data, size, &msg)) return;
  (void)deckland_ros::toRosTime(deckland_ros::toSeconds(msg.header.stamp));
  try {
    convert(msg);
  } catch (const std::exception& e) {
    bug(std::string("escaped exception: ") + e.what());
  } catch (...) {
    bug("escaped exception of unknown type");
  }
}

template <typename M>
std::pair<std::string, std::vector<std::uint8_t>> seed(const std::string& name, RosMessage type,
                                                       const M& msg) {
  const std::uint32_t n = ros::serialization::serializationLength(msg);
  std::vector<std::uint8_t> bytes(n + 1);
  bytes[0] = static_cast<std::uint8_t>(type);
  ros::serialization::OStream out(bytes.data() + 1, n);
  ros::serialization::serialize(out, msg);
  return {name, bytes};
}

}  // namespace

void rosMessages(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return;
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  switch (static_cast<RosMessage>(data[0] % static_cast<std::uint8_t>(RosMessage::kCount))) {
    case RosMessage::kImage:
      run<sensor_msgs::Image>(body, n, image);
      break;
    case RosMessage::kCameraInfo:
      run<sensor_msgs::CameraInfo>(body, n, cameraInfo);
      break;
    case RosMessage::kRange:
      run<sensor_msgs::Range>(body, n, range);
      break;
    case RosMessage::kOdometry:
      run<nav_msgs::Odometry>(body, n, odometry);
      break;
    case RosMessage::kPoseWithCovariance:
      run<geometry_msgs::PoseWithCovarianceStamped>(body, n, padPose);
      break;
    case RosMessage::kImu:
      run<sensor_msgs::Imu>(body, n, imu);
      break;
    case RosMessage::kCount:
      break;
  }
}

std::vector<std::pair<std::string, std::vector<std::uint8_t>>> rosMessageSeeds() {
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> seeds;
  sensor_msgs::Image img;
  img.header.stamp = ros::Time(100, 5);
  img.header.frame_id = "camera_optical";
  img.encoding = "mono8";
  img.width = 8;
  img.height = 6;
  img.step = 10;  // padded rows
  img.data.assign(60, 128);
  seeds.push_back(seed("image_mono8", RosMessage::kImage, img));
  img.encoding = "rgb8";
  img.step = 24;
  img.data.assign(144, 200);
  seeds.push_back(seed("image_rgb8", RosMessage::kImage, img));
  // width * 3 wraps to 2 in 32 bits: once accepted with its 2 bytes, then read 4 GiB past them
  img.width = 0x55555556u;
  img.height = 1;
  img.step = 2;
  img.data.assign(2, 0);
  seeds.push_back(seed("image_rgb8_width_wraps", RosMessage::kImage, img));

  sensor_msgs::CameraInfo info;
  info.header = img.header;
  info.width = 640;
  info.height = 480;
  info.distortion_model = "plumb_bob";
  info.D = {-0.05, 0.01, 0.0, 0.0, 0.0};
  info.K = {530, 0, 319.5, 0, 531, 239.5, 0, 0, 1};
  info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  info.P = {530, 0, 319.5, 0, 0, 531, 239.5, 0, 0, 0, 1, 0};
  seeds.push_back(seed("camera_info_plumb_bob", RosMessage::kCameraInfo, info));
  info.distortion_model = "equidistant";
  info.D = {0.01, -0.002, 0.0005, 0.0};
  seeds.push_back(seed("camera_info_equidistant", RosMessage::kCameraInfo, info));

  sensor_msgs::Range r;
  r.header = img.header;
  r.radiation_type = sensor_msgs::Range::ULTRASOUND;
  r.field_of_view = 0.26f;
  r.min_range = 0.02f;
  r.max_range = 4.0f;
  r.range = 1.5f;
  seeds.push_back(seed("range", RosMessage::kRange, r));

  nav_msgs::Odometry odom;
  odom.header = img.header;
  odom.child_frame_id = "base_link";
  seeds.push_back(seed("odometry_zero_quaternion", RosMessage::kOdometry, odom));
  odom.pose.pose.position.z = 3.0;
  odom.pose.pose.orientation.z = std::sin(0.3);
  odom.pose.pose.orientation.w = std::cos(0.3);
  odom.twist.twist.linear.x = 1.0;
  seeds.push_back(seed("odometry", RosMessage::kOdometry, odom));

  geometry_msgs::PoseWithCovarianceStamped pose;
  pose.header = img.header;
  pose.pose.pose.position.z = 2.0;
  pose.pose.pose.orientation.x = 1.0;  // the pad seen from above: z towards the camera
  for (int i = 0; i < 6; ++i) pose.pose.covariance[i * 7] = 1e-4;
  seeds.push_back(seed("pad_pose", RosMessage::kPoseWithCovariance, pose));

  sensor_msgs::Imu imu;
  imu.header = img.header;
  imu.orientation.w = 1.0;
  imu.linear_acceleration.z = 9.81;
  seeds.push_back(seed("imu", RosMessage::kImu, imu));
  imu.orientation.w = 0.0;
  seeds.push_back(seed("imu_zero_quaternion", RosMessage::kImu, imu));
  return seeds;
}

}  // namespace deckland::fuzz
