#include "deckland_ros/conversions.h"

#include <tf2_eigen/tf2_eigen.h>

#include <cmath>

namespace deckland_ros {

double toSeconds(const ros::Time& t) { return t.toSec(); }

ros::Time toRosTime(double seconds) { return ros::Time(std::max(0.0, seconds)); }

RangeReading fromMsg(const sensor_msgs::Range& msg) {
  RangeReading r;
  r.stamp_s = toSeconds(msg.header.stamp);
  r.range_m = msg.range;
  r.min_range_m = msg.min_range;
  r.max_range_m = msg.max_range;
  return r;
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

geometry_msgs::TwistStamped toTwistMsg(const deckland::Setpoint& sp, const std::string& world_frame) {
  geometry_msgs::TwistStamped msg;
  msg.header.stamp = toRosTime(sp.stamp_s);
  msg.header.frame_id = world_frame;
  if (sp.has_velocity_ff) {
    tf2::toMsg(sp.velocity_ff_w, msg.twist.linear);
  }
  return msg;
}

}  // namespace deckland_ros
