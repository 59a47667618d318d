#include "deckland_ros/conversions.h"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <cstdio>

namespace deckland_ros {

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
