#include "deckland_ros/sensor_conversions.h"

#include <tf2_eigen/tf2_eigen.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

namespace deckland_ros {
namespace {

std::string number(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

bool finite(const geometry_msgs::Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
bool finite(const geometry_msgs::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// Channels and the R, G, B byte offsets of an 8-bit encoding; 0 channels: not supported.
struct Layout {
  int channels = 0;
  int r = 0, g = 1, b = 2;
};
Layout layoutOf(const std::string& encoding) {
  if (encoding == "mono8") return {1, 0, 0, 0};
  if (encoding == "rgb8") return {3, 0, 1, 2};
  if (encoding == "bgr8") return {3, 2, 1, 0};
  if (encoding == "rgba8") return {4, 0, 1, 2};
  if (encoding == "bgra8") return {4, 2, 1, 0};
  return {};
}

bool setError(std::string* error, const std::string& what) {
  if (error) *error = what;
  return false;
}

}  // namespace

double toSeconds(const ros::Time& t) { return t.toSec(); }

ros::Time toRosTime(double seconds) {
  // ros::Time throws on a value it cannot hold: clamp into its range (NaN gives zero).
  if (!(seconds > 0.0)) return ros::Time(0, 0);
  if (seconds >= 4294967294.0) return ros::Time(std::numeric_limits<std::uint32_t>::max(), 0);
  return ros::Time(seconds);
}

// --- images ------------------------------------------------------------------------------------

const char* toString(ImageProblem problem) {
  switch (problem) {
    case ImageProblem::kNone:
      return "none";
    case ImageProblem::kEncoding:
      return "encoding";
    case ImageProblem::kEmpty:
      return "empty";
    case ImageProblem::kTooLarge:
      return "too large";
    case ImageProblem::kStepTooShort:
      return "step too short";
    case ImageProblem::kTruncated:
      return "truncated";
  }
  return "unknown";
}

ImageProblem checkImage(const sensor_msgs::Image& msg, std::string* error) {
  const Layout layout = layoutOf(msg.encoding);
  if (layout.channels == 0) {
    setError(error, "unsupported image encoding '" + msg.encoding +
                        "' (expected mono8, rgb8, bgr8, rgba8 or bgra8)");
    return ImageProblem::kEncoding;
  }
  const std::string size = std::to_string(msg.width) + "x" + std::to_string(msg.height) + " " +
                           msg.encoding + " image with step " + std::to_string(msg.step) + " and " +
                           std::to_string(msg.data.size()) + " bytes";
  // Every product in 64 bits: the message's fields are 32-bit and a hostile one makes them wrap.
  const std::uint64_t width = msg.width, height = msg.height, step = msg.step;
  const std::uint64_t row_bytes = width * static_cast<std::uint64_t>(layout.channels);
  if (width == 0 || height == 0) {
    setError(error, "empty image: " + size);
    return ImageProblem::kEmpty;
  }
  if (width > kMaxImageSidePx || height > kMaxImageSidePx || width * height > kMaxImagePixels ||
      step > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
    setError(error, "image too large: " + size + " (at most " + std::to_string(kMaxImageSidePx) +
                        " px a side, " + std::to_string(kMaxImagePixels) + " px)");
    return ImageProblem::kTooLarge;
  }
  if (step < row_bytes) {
    setError(error, "malformed image: " + size + ": the step is shorter than a row of " +
                        std::to_string(row_bytes) + " bytes");
    return ImageProblem::kStepTooShort;
  }
  if (static_cast<std::uint64_t>(msg.data.size()) < step * height) {
    setError(error, "malformed image: " + size + ": expected " + std::to_string(step * height) +
                        " bytes (step x height)");
    return ImageProblem::kTruncated;
  }
  return ImageProblem::kNone;
}

bool toGray(const sensor_msgs::Image& msg, std::vector<std::uint8_t>& storage,
            deckland::GrayImageView* view, std::string* error, ImageProblem* problem) {
  const ImageProblem p = checkImage(msg, error);
  if (problem) *problem = p;
  if (p != ImageProblem::kNone) return false;
  const Layout layout = layoutOf(msg.encoding);
  // Within the limits of checkImage(): every size below fits an int and the data.
  const std::size_t width = msg.width, height = msg.height, step = msg.step;
  view->width = static_cast<int>(width);
  view->height = static_cast<int>(height);
  if (layout.channels == 1) {
    view->data = msg.data.data();
    view->stride = static_cast<int>(step);
    return true;
  }
  const std::size_t channels = static_cast<std::size_t>(layout.channels);
  storage.resize(width * height);
  for (std::size_t y = 0; y < height; ++y) {
    const std::uint8_t* row = msg.data.data() + y * step;
    std::uint8_t* out = storage.data() + y * width;
    for (std::size_t x = 0; x < width; ++x) {
      const std::uint8_t* px = row + x * channels;
      // ITU-R BT.601 luma, in integers: (77 R + 150 G + 29 B) / 256
      out[x] = static_cast<std::uint8_t>(
          (77 * px[layout.r] + 150 * px[layout.g] + 29 * px[layout.b]) >> 8);
    }
  }
  view->data = storage.data();
  view->stride = static_cast<int>(width);
  return true;
}

sensor_msgs::Image toMsg(const deckland::GrayImageView& image, double stamp_s,
                         const std::string& frame) {
  sensor_msgs::Image m;
  m.header.stamp = toRosTime(stamp_s);
  m.header.frame_id = frame;
  m.encoding = "mono8";
  m.width = static_cast<unsigned>(image.width);
  m.height = static_cast<unsigned>(image.height);
  m.step = static_cast<unsigned>(image.width);
  m.data.resize(static_cast<std::size_t>(image.width) * image.height);
  for (int y = 0; y < image.height; ++y) {
    std::copy_n(image.data + static_cast<std::size_t>(y) * image.stride, image.width,
                m.data.begin() + static_cast<std::size_t>(y) * image.width);
  }
  return m;
}

// --- camera_info -------------------------------------------------------------------------------

namespace {

// The parts of a camera_info both conversions check: fx, fy set, the image size, then all finite.
bool intrinsics(const sensor_msgs::CameraInfo& msg, double fx, double fy, double cx, double cy,
                const char* matrix, deckland::CameraModel* cam, std::string* error) {
  if (fx == 0.0 && fy == 0.0) {
    return setError(error, std::string("camera_info has an all-zero camera matrix ") + matrix +
                               " (uncalibrated camera)");
  }
  if (msg.width == 0 || msg.height == 0 || msg.width > kMaxImageSidePx ||
      msg.height > kMaxImageSidePx) {
    return setError(error, "camera_info image size " + std::to_string(msg.width) + "x" +
                               std::to_string(msg.height) + ": expected 1 to " +
                               std::to_string(kMaxImageSidePx) + " px a side");
  }
  if (!std::isfinite(fx) || !std::isfinite(fy) || !std::isfinite(cx) || !std::isfinite(cy)) {
    return setError(error, std::string("camera_info ") + matrix + " is not finite");
  }
  cam->name = msg.header.frame_id;
  cam->width_px = static_cast<int>(msg.width);
  cam->height_px = static_cast<int>(msg.height);
  cam->fx = fx;
  cam->fy = fy;
  cam->cx = cx;
  cam->cy = cy;
  return true;
}

bool validated(const deckland::CameraModel& cam, deckland::CameraModel* camera,
               std::string* error) {
  try {
    cam.validate();
  } catch (const std::exception& e) {
    return setError(error, std::string("camera_info: ") + e.what());
  }
  *camera = cam;
  return true;
}

}  // namespace

bool fromMsg(const sensor_msgs::CameraInfo& msg, deckland::CameraModel* camera,
             std::string* error) {
  deckland::CameraModel cam;
  if (!intrinsics(msg, msg.K[0], msg.K[4], msg.K[2], msg.K[5], "K", &cam, error)) return false;
  if (msg.distortion_model == "equidistant" || msg.distortion_model == "fisheye") {
    return setError(error, "camera_info distortion model '" + msg.distortion_model +
                               "' (fisheye) is not supported on the raw image: rectify it "
                               "with image_proc and give pad_detector image_rect with "
                               "~rectified true");
  }
  if (!msg.distortion_model.empty() && msg.distortion_model != "plumb_bob") {
    return setError(error, "camera_info distortion model '" + msg.distortion_model +
                               "' is not supported (plumb_bob; or rectify the image with "
                               "image_proc and use ~rectified true)");
  }
  if (!msg.D.empty() && msg.D.size() != 5) {
    return setError(
        error, "camera_info plumb_bob needs 5 coefficients, got " + std::to_string(msg.D.size()));
  }
  for (std::size_t i = 0; i < msg.D.size(); ++i) {
    if (!std::isfinite(msg.D[i])) return setError(error, "camera_info D is not finite");
    cam.distortion[i] = msg.D[i];
  }
  return validated(cam, camera, error);
}

bool rectifiedFromMsg(const sensor_msgs::CameraInfo& msg, deckland::CameraModel* camera,
                      std::string* error) {
  deckland::CameraModel cam;
  if (msg.P[0] == 0.0 && msg.P[5] == 0.0 && (msg.K[0] != 0.0 || msg.K[4] != 0.0)) {
    return setError(error,
                    "camera_info has K but an all-zero projection matrix P: a rectified image "
                    "needs P (calibrate with camera_calibration, which writes it)");
  }
  if (!intrinsics(msg, msg.P[0], msg.P[5], msg.P[2], msg.P[6], "P", &cam, error)) return false;
  cam.distortion = {0, 0, 0, 0, 0};  // already undistorted
  return validated(cam, camera, error);
}

sensor_msgs::CameraInfo toMsg(const deckland::CameraModel& camera, const std::string& frame) {
  sensor_msgs::CameraInfo msg;
  msg.header.frame_id = frame;
  msg.width = static_cast<unsigned>(camera.width_px);
  msg.height = static_cast<unsigned>(camera.height_px);
  msg.distortion_model = "plumb_bob";
  msg.D.assign(camera.distortion.begin(), camera.distortion.end());
  msg.K = {camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1};
  msg.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  msg.P = {camera.fx, 0, camera.cx, 0, 0, camera.fy, camera.cy, 0, 0, 0, 1, 0};
  return msg;
}

// --- range -------------------------------------------------------------------------------------

RangeReading fromMsg(const sensor_msgs::Range& msg) {
  RangeReading r;
  r.stamp_s = toSeconds(msg.header.stamp);
  r.range_m = msg.range;
  r.min_range_m = msg.min_range;
  r.max_range_m = msg.max_range;
  return r;
}

bool fromMsg(const sensor_msgs::Range& msg, RangeReading* reading, std::string* error) {
  if (!std::isfinite(msg.min_range) || !std::isfinite(msg.max_range) || msg.min_range < 0.0f ||
      !(msg.min_range < msg.max_range)) {
    return setError(error, "range limits [" + number(msg.min_range) + ", " + number(msg.max_range) +
                               "] m: expected finite, non-negative, min < max");
  }
  *reading = fromMsg(msg);
  return true;
}

sensor_msgs::Range toMsg(const RangeReading& reading, const std::string& frame,
                         double field_of_view_rad) {
  sensor_msgs::Range m;
  m.header.stamp = toRosTime(reading.stamp_s);
  m.header.frame_id = frame;
  m.radiation_type = sensor_msgs::Range::ULTRASOUND;
  m.field_of_view = static_cast<float>(field_of_view_rad);
  m.min_range = static_cast<float>(reading.min_range_m);
  m.max_range = static_cast<float>(reading.max_range_m);
  m.range = static_cast<float>(reading.range_m);
  return m;
}

// --- quaternions -------------------------------------------------------------------------------

const char* toString(QuaternionProblem problem) {
  switch (problem) {
    case QuaternionProblem::kNone:
      return "none";
    case QuaternionProblem::kNotFinite:
      return "not finite";
    case QuaternionProblem::kZero:
      return "zero";
    case QuaternionProblem::kNotUnit:
      return "not unit";
  }
  return "unknown";
}

QuaternionProblem toUnitQuaternion(const geometry_msgs::Quaternion& q, Eigen::Quaterniond* out,
                                   std::string* error) {
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w)) {
    setError(error, "quaternion with a NaN or Inf component");
    return QuaternionProblem::kNotFinite;
  }
  const Eigen::Quaterniond e(q.w, q.x, q.y, q.z);
  const double norm = e.norm();  // finite components can still overflow the norm: Inf
  if (norm < kQuaternionNormTolerance) {
    setError(error, "zero quaternion (an unset orientation)");
    return QuaternionProblem::kZero;
  }
  if (!(std::abs(norm - 1.0) < kQuaternionNormTolerance)) {
    setError(error, "quaternion of norm " + number(norm) + " (expected unit, within " +
                        number(kQuaternionNormTolerance) + ")");
    return QuaternionProblem::kNotUnit;
  }
  *out = e.normalized();
  return QuaternionProblem::kNone;
}

namespace {

// The quaternion check of the checked conversions: `what` names the field in the error.
bool unit(const geometry_msgs::Quaternion& q, const char* what, Eigen::Quaterniond* out,
          std::string* error, QuaternionProblem* problem) {
  std::string why;
  const QuaternionProblem p = toUnitQuaternion(q, out, &why);
  if (problem) *problem = p;
  if (p == QuaternionProblem::kNone) return true;
  return setError(error, std::string(what) + ": " + why);
}

}  // namespace

// --- vehicle state -----------------------------------------------------------------------------

nav_msgs::Odometry toMsg(const deckland::VehicleState& state, const std::string& world_frame,
                         const std::string& base_frame) {
  nav_msgs::Odometry m;
  m.header.stamp = toRosTime(state.stamp_s);
  m.header.frame_id = world_frame;
  m.child_frame_id = base_frame;
  m.pose.pose.position = tf2::toMsg(state.position_w);
  m.pose.pose.orientation = tf2::toMsg(state.q_wb);
  tf2::toMsg(state.q_wb.conjugate() * state.velocity_w, m.twist.twist.linear);  // body frame
  return m;
}

deckland::VehicleState fromMsg(const nav_msgs::Odometry& msg) {
  deckland::VehicleState s;
  s.stamp_s = toSeconds(msg.header.stamp);
  tf2::fromMsg(msg.pose.pose.position, s.position_w);
  tf2::fromMsg(msg.pose.pose.orientation, s.q_wb);
  s.q_wb.normalize();
  Eigen::Vector3d v_b;
  tf2::fromMsg(msg.twist.twist.linear, v_b);
  s.velocity_w = s.q_wb * v_b;
  return s;
}

bool fromMsg(const nav_msgs::Odometry& msg, deckland::VehicleState* state, std::string* error,
             QuaternionProblem* problem) {
  Eigen::Quaterniond q_wb;
  if (!unit(msg.pose.pose.orientation, "odometry orientation", &q_wb, error, problem)) {
    return false;
  }
  if (!finite(msg.pose.pose.position)) return setError(error, "odometry position is not finite");
  if (!finite(msg.twist.twist.linear)) return setError(error, "odometry velocity is not finite");
  deckland::VehicleState s;
  s.stamp_s = toSeconds(msg.header.stamp);
  tf2::fromMsg(msg.pose.pose.position, s.position_w);
  s.q_wb = q_wb;
  Eigen::Vector3d v_b;
  tf2::fromMsg(msg.twist.twist.linear, v_b);
  s.velocity_w = q_wb * v_b;
  if (!s.velocity_w.allFinite()) return setError(error, "odometry velocity is not finite");
  *state = s;
  return true;
}

deckland::VehicleState fromTransform(const geometry_msgs::TransformStamped& wTb,
                                     const Eigen::Vector3d& velocity_w) {
  deckland::VehicleState s;
  s.stamp_s = toSeconds(wTb.header.stamp);
  tf2::fromMsg(wTb.transform.translation, s.position_w);
  tf2::fromMsg(wTb.transform.rotation, s.q_wb);
  s.q_wb.normalize();
  s.velocity_w = velocity_w;
  return s;
}

bool fromTransform(const geometry_msgs::TransformStamped& wTb, const Eigen::Vector3d& velocity_w,
                   deckland::VehicleState* state, std::string* error, QuaternionProblem* problem) {
  Eigen::Quaterniond q_wb;
  if (!unit(wTb.transform.rotation, "transform rotation", &q_wb, error, problem)) return false;
  if (!finite(wTb.transform.translation)) {
    return setError(error, "transform translation is not finite");
  }
  if (!velocity_w.allFinite()) return setError(error, "velocity is not finite");
  deckland::VehicleState s;
  s.stamp_s = toSeconds(wTb.header.stamp);
  tf2::fromMsg(wTb.transform.translation, s.position_w);
  s.q_wb = q_wb;
  s.velocity_w = velocity_w;
  *state = s;
  return true;
}

geometry_msgs::TransformStamped toTransform(const deckland::VehicleState& state,
                                            const std::string& world_frame,
                                            const std::string& base_frame) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = toRosTime(state.stamp_s);
  t.header.frame_id = world_frame;
  t.child_frame_id = base_frame;
  tf2::toMsg(state.position_w, t.transform.translation);
  t.transform.rotation = tf2::toMsg(state.q_wb);
  return t;
}

bool fromMsg(const sensor_msgs::Imu& msg, ImuReading* reading, std::string* error,
             QuaternionProblem* problem) {
  if (problem) *problem = QuaternionProblem::kNone;
  ImuReading r;
  r.stamp_s = toSeconds(msg.header.stamp);
  // REP-145: a first covariance element of -1 says the field is not provided.
  r.has_orientation = msg.orientation_covariance[0] != -1.0;
  r.has_angular_velocity = msg.angular_velocity_covariance[0] != -1.0;
  r.has_linear_acceleration = msg.linear_acceleration_covariance[0] != -1.0;
  if (r.has_orientation && !unit(msg.orientation, "imu orientation", &r.q_wb, error, problem)) {
    return false;
  }
  if (r.has_angular_velocity) {
    if (!finite(msg.angular_velocity)) return setError(error, "imu angular velocity not finite");
    tf2::fromMsg(msg.angular_velocity, r.angular_velocity_b);
  }
  if (r.has_linear_acceleration) {
    if (!finite(msg.linear_acceleration)) {
      return setError(error, "imu linear acceleration not finite");
    }
    tf2::fromMsg(msg.linear_acceleration, r.linear_acceleration_b);
  }
  *reading = r;
  return true;
}

// --- pad pose ----------------------------------------------------------------------------------

geometry_msgs::PoseWithCovarianceStamped toMsg(const deckland::PadEstimate& est,
                                               const std::string& camera_frame) {
  geometry_msgs::PoseWithCovarianceStamped msg;
  msg.header.stamp = toRosTime(est.stamp_s);
  msg.header.frame_id = camera_frame;
  msg.pose.pose = tf2::toMsg(est.cMp);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) msg.pose.covariance[r * 6 + c] = est.covariance(r, c);
  }
  return msg;
}

deckland::PadEstimate fromMsg(const geometry_msgs::PoseWithCovarianceStamped& msg, bool reliable) {
  deckland::PadEstimate est;
  est.stamp_s = toSeconds(msg.header.stamp);
  est.found = true;
  est.reliable = reliable;
  Eigen::Isometry3d cMp;
  tf2::fromMsg(msg.pose.pose, cMp);
  est.cMp = cMp;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) est.covariance(r, c) = msg.pose.covariance[r * 6 + c];
  }
  return est;
}

bool fromMsg(const geometry_msgs::PoseWithCovarianceStamped& msg, bool reliable,
             deckland::PadEstimate* est, std::string* error, QuaternionProblem* problem) {
  Eigen::Quaterniond q_cp;
  if (!unit(msg.pose.pose.orientation, "pad pose orientation", &q_cp, error, problem)) {
    return false;
  }
  if (!finite(msg.pose.pose.position)) return setError(error, "pad pose position is not finite");
  for (int i = 0; i < 36; ++i) {
    if (!std::isfinite(msg.pose.covariance[i])) {
      return setError(error, "pad pose covariance is not finite");
    }
  }
  for (int i = 0; i < 6; ++i) {
    if (msg.pose.covariance[i * 7] < 0.0) {
      return setError(error, "pad pose covariance has a negative variance");
    }
  }
  deckland::PadEstimate e = fromMsg(msg, reliable);
  Eigen::Vector3d t;
  tf2::fromMsg(msg.pose.pose.position, t);
  e.cMp = Eigen::Translation3d(t) * q_cp;
  *est = e;
  return true;
}

}  // namespace deckland_ros
