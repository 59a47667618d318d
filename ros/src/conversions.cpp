#include "deckland_ros/conversions.h"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <cstdio>

namespace deckland_ros {

double toSeconds(const ros::Time& t) { return t.toSec(); }

ros::Time toRosTime(double seconds) { return ros::Time(std::max(0.0, seconds)); }

bool toGray(const sensor_msgs::Image& msg, std::vector<std::uint8_t>& storage,
            deckland::GrayImageView* view, std::string* error) {
  int channels = 0;
  int r = 0, g = 1, b = 2;
  if (msg.encoding == "mono8") {
    channels = 1;
  } else if (msg.encoding == "rgb8") {
    channels = 3;
  } else if (msg.encoding == "bgr8") {
    channels = 3;
    std::swap(r, b);
  } else if (msg.encoding == "rgba8") {
    channels = 4;
  } else if (msg.encoding == "bgra8") {
    channels = 4;
    std::swap(r, b);
  } else {
    *error = "unsupported image encoding '" + msg.encoding + "' (expected mono8, rgb8 or bgr8)";
    return false;
  }
  if (msg.width == 0 || msg.height == 0 || msg.step < msg.width * static_cast<unsigned>(channels) ||
      msg.data.size() < static_cast<std::size_t>(msg.step) * msg.height) {
    *error = "malformed image: " + std::to_string(msg.width) + "x" + std::to_string(msg.height) +
             " " + msg.encoding + " with step " + std::to_string(msg.step) + " and " +
             std::to_string(msg.data.size()) + " bytes";
    return false;
  }
  view->width = static_cast<int>(msg.width);
  view->height = static_cast<int>(msg.height);
  if (channels == 1) {
    view->data = msg.data.data();
    view->stride = static_cast<int>(msg.step);
    return true;
  }
  storage.resize(static_cast<std::size_t>(msg.width) * msg.height);
  for (unsigned y = 0; y < msg.height; ++y) {
    const std::uint8_t* row = msg.data.data() + static_cast<std::size_t>(y) * msg.step;
    std::uint8_t* out = storage.data() + static_cast<std::size_t>(y) * msg.width;
    for (unsigned x = 0; x < msg.width; ++x) {
      const std::uint8_t* p = row + x * channels;
      // ITU-R BT.601 luma, in integers: (77 R + 150 G + 29 B) / 256
      out[x] = static_cast<std::uint8_t>((77 * p[r] + 150 * p[g] + 29 * p[b]) >> 8);
    }
  }
  view->data = storage.data();
  view->stride = static_cast<int>(msg.width);
  return true;
}

bool fromMsg(const sensor_msgs::CameraInfo& msg, deckland::CameraModel* camera,
             std::string* error) {
  deckland::CameraModel cam;
  cam.name = msg.header.frame_id;
  cam.width_px = static_cast<int>(msg.width);
  cam.height_px = static_cast<int>(msg.height);
  cam.fx = msg.K[0];
  cam.cx = msg.K[2];
  cam.fy = msg.K[4];
  cam.cy = msg.K[5];
  if (cam.fx == 0.0 && cam.fy == 0.0) {
    *error = "camera_info has an all-zero camera matrix K (uncalibrated camera)";
    return false;
  }
  if (!msg.distortion_model.empty() && msg.distortion_model != "plumb_bob") {
    *error =
        "camera_info distortion model '" + msg.distortion_model + "' is not supported (plumb_bob)";
    return false;
  }
  if (!msg.D.empty() && msg.D.size() != 5) {
    *error = "camera_info plumb_bob needs 5 coefficients, got " + std::to_string(msg.D.size());
    return false;
  }
  for (std::size_t i = 0; i < msg.D.size(); ++i) cam.distortion[i] = msg.D[i];
  try {
    cam.validate();
  } catch (const std::exception& e) {
    *error = std::string("camera_info: ") + e.what();
    return false;
  }
  *camera = cam;
  return true;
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

RangeReading fromMsg(const sensor_msgs::Range& msg) {
  RangeReading r;
  r.stamp_s = toSeconds(msg.header.stamp);
  r.range_m = msg.range;
  r.min_range_m = msg.min_range;
  r.max_range_m = msg.max_range;
  return r;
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

deckland::RelativeHeight toMsg(const deckland::RangeEstimate& est, const std::string& frame) {
  deckland::RelativeHeight msg;
  msg.header.stamp = toRosTime(est.stamp_s);
  msg.header.frame_id = frame;
  msg.height_m = est.height_m;
  msg.vertical_velocity_mps = est.velocity_mps;
  msg.height_variance_m2 = est.height_var_m2;
  msg.velocity_variance_m2ps2 = est.velocity_var_m2ps2;
  msg.valid = est.valid;
  msg.stale = est.stale;
  msg.reading_height_m = est.reading_height_m;
  if (std::isfinite(est.velocity_stamp_s)) msg.velocity_stamp = toRosTime(est.velocity_stamp_s);
  return msg;
}

deckland::RangeEstimate fromMsg(const deckland::RelativeHeight& msg) {
  deckland::RangeEstimate est;
  est.stamp_s = toSeconds(msg.header.stamp);
  est.height_m = msg.height_m;
  est.velocity_mps = msg.vertical_velocity_mps;
  est.height_var_m2 = msg.height_variance_m2;
  est.velocity_var_m2ps2 = msg.velocity_variance_m2ps2;
  est.valid = msg.valid;
  est.stale = msg.stale;
  est.reading_height_m = msg.reading_height_m;
  if (!msg.velocity_stamp.isZero()) est.velocity_stamp_s = toSeconds(msg.velocity_stamp);
  return est;
}

geometry_msgs::PoseStamped toPoseMsg(const deckland::Setpoint& sp, const std::string& world_frame) {
  geometry_msgs::PoseStamped msg;
  msg.header.stamp = toRosTime(sp.stamp_s);
  msg.header.frame_id = world_frame;
  msg.pose.position = tf2::toMsg(sp.position_w);
  msg.pose.orientation =
      tf2::toMsg(Eigen::Quaterniond(Eigen::AngleAxisd(sp.yaw_rad, Eigen::Vector3d::UnitZ())));
  return msg;
}

geometry_msgs::TwistStamped toTwistMsg(const deckland::Setpoint& sp,
                                       const std::string& world_frame) {
  geometry_msgs::TwistStamped msg;
  msg.header.stamp = toRosTime(sp.stamp_s);
  msg.header.frame_id = world_frame;
  if (sp.has_velocity_ff) {
    tf2::toMsg(sp.velocity_ff_w, msg.twist.linear);
  }
  return msg;
}

visualization_msgs::Marker toMarker(const deckland::LandingStatus& status,
                                    const deckland::RangeEstimate* height, bool steering,
                                    const std::string& base_frame, double above_m) {
  visualization_msgs::Marker m;
  m.header.frame_id = base_frame;  // stamp zero: the latest transform
  m.ns = "deckland_state";
  m.id = 0;
  m.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
  m.action = visualization_msgs::Marker::ADD;
  m.frame_locked = true;
  m.pose.position.z = above_m;
  m.pose.orientation.w = 1.0;
  m.scale.z = 0.2;  // text height, m
  char h[48] = "h --";
  if (height && height->valid && !height->stale && std::isfinite(height->height_m)) {
    std::snprintf(h, sizeof h, "h %.2f m", height->height_m);
  }
  m.text = status.state + "\n" + h + "\naborts " + std::to_string(status.aborts);
  if (!steering) m.text += "\nno odometry";
  m.color.r = m.color.g = m.color.b = m.color.a = 1.0f;
  if (status.state == "ascending" || status.gave_up) m.color.b = 0.2f;  // amber
  if (status.state == "landing") m.color.r = m.color.b = 0.3f;          // green
  return m;
}

}  // namespace deckland_ros
