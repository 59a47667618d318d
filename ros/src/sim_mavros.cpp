#include "sim_mavros.h"

#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <tf2_eigen/tf2_eigen.h>

#include <cmath>
#include <cstdio>

#include "deckland_ros/conversions.h"
#include "deckland_ros/node_util.h"

namespace deckland_ros {

namespace {
constexpr uint16_t kArmDisarm = 400;       // MAV_CMD_COMPONENT_ARM_DISARM
constexpr float kForceDisarm = 21196.0f;   // PX4's magic number for a forced (in-air) disarm
constexpr uint8_t kResultAccepted = 0;     // MAV_RESULT_ACCEPTED
constexpr uint8_t kResultDenied = 2;       // MAV_RESULT_DENIED
constexpr uint8_t kResultUnsupported = 3;  // MAV_RESULT_UNSUPPORTED
constexpr uint8_t kStateStandby = 3;       // MAV_STATE_STANDBY
constexpr uint8_t kStateActive = 4;        // MAV_STATE_ACTIVE
constexpr uint8_t kStatePoweroff = 7;      // MAV_STATE_POWEROFF (after the motors stopped)
}  // namespace

SimMavros::SimMavros(ros::NodeHandle nh, double epoch_s, Options opt)
    : nh_(nh), epoch_s_(epoch_s), opt_(std::move(opt)) {
  state_pub_ = nh_.advertise<mavros_msgs::State>("mavros/state", 10, true);
  odom_pub_ = nh_.advertise<nav_msgs::Odometry>("mavros/local_position/odom", 20);
  imu_pub_ = nh_.advertise<sensor_msgs::Imu>("mavros/imu/data", 100);
  sp_sub_ = nh_.subscribe("mavros/setpoint_raw/local", 10, &SimMavros::onSetpoint, this, noDelay());
  set_mode_srv_ = nh_.advertiseService("mavros/set_mode", &SimMavros::onSetMode, this);
  arming_srv_ = nh_.advertiseService("mavros/cmd/arming", &SimMavros::onArming, this);
  command_srv_ = nh_.advertiseService("mavros/cmd/command", &SimMavros::onCommand, this);
}

deckland::sim::FlightModes& SimMavros::modes(const deckland::VehicleState& est) {
  if (!modes_) {
    const Eigen::Matrix3d R = est.q_wb.toRotationMatrix();
    modes_.emplace(opt_.modes, est.position_w, std::atan2(R(1, 0), R(0, 0)), opt_.initial_mode);
  }
  return *modes_;
}

void SimMavros::publish(const deckland::sim::SensorFrame& in) {
  now_s_ = in.t_s;
  est_ = in.state;
  modes(est_);
  for (const auto& a : in.imu) {
    sensor_msgs::Imu m;
    m.header.stamp = toRosTime(epoch_s_ + a.stamp_s);
    m.header.frame_id = opt_.base_frame;
    m.orientation = tf2::toMsg(in.state.q_wb);  // the estimate's attitude (ENU, FLU body)
    m.angular_velocity_covariance[0] = -1.0;    // no gyro in the model
    m.linear_acceleration.x = a.specific_force_b.x();
    m.linear_acceleration.y = a.specific_force_b.y();
    m.linear_acceleration.z = a.specific_force_b.z();
    imu_pub_.publish(m);
  }
  if (now_s_ - last_state_pub_s_ >= 1.0 || modes_->mode() != published_mode_ ||
      modes_->armed() != published_armed_) {
    publishState();
  }
  nav_msgs::Odometry odom = toMsg(in.state, opt_.world_frame, opt_.base_frame);
  odom.header.stamp = toRosTime(epoch_s_ + in.state.stamp_s);
  odom_pub_.publish(odom);
}

void SimMavros::publishState() {
  if (!modes_) return;
  mavros_msgs::State s;
  s.header.stamp = toRosTime(epoch_s_ + now_s_);
  s.connected = true;
  s.armed = modes_->armed();
  s.mode = modes_->mode();
  s.guided = s.mode == "OFFBOARD" || s.mode.rfind("AUTO.", 0) == 0;
  s.manual_input = false;
  s.system_status = !modes_->report().motors_stopped_by.empty() ? kStatePoweroff
                    : s.armed                                   ? kStateActive
                                                                : kStateStandby;
  state_pub_.publish(s);
  last_state_pub_s_ = now_s_;
  published_mode_ = s.mode;
  published_armed_ = s.armed;
}

deckland::Setpoint SimMavros::fly(const deckland::sim::SensorFrame& in, double true_height_m) {
  true_height_m_ = true_height_m;
  deckland::Setpoint sp = modes(in.state).fly(in.t_s, in.state, true_height_m);
  if (modes_->mode() != published_mode_ || modes_->armed() != published_armed_) publishState();
  return sp;
}

void SimMavros::onSetpoint(const mavros_msgs::PositionTarget::ConstPtr& m) {
  using PT = mavros_msgs::PositionTarget;
  last_setpoint_s_ = std::max(last_setpoint_s_, toSeconds(m->header.stamp));
  if (m->coordinate_frame != PT::FRAME_LOCAL_NED) {
    ++bad_frames_;
    ROS_WARN_THROTTLE(5.0,
                      "deck_sim: setpoint_raw in coordinate_frame %u refused (%ld so far): only "
                      "FRAME_LOCAL_NED (1) is modelled",
                      static_cast<unsigned>(m->coordinate_frame), bad_frames_);
    return;
  }
  deckland::sim::OffboardSetpoint sp;
  sp.stamp_s = toSeconds(m->header.stamp) - epoch_s_;
  const uint16_t mask = m->type_mask;
  auto given = [mask](uint16_t bit) { return (mask & bit) == 0; };
  if (given(PT::IGNORE_PX)) sp.x_m = m->position.x;
  if (given(PT::IGNORE_PY)) sp.y_m = m->position.y;
  if (given(PT::IGNORE_PZ)) sp.z_m = m->position.z;
  if (given(PT::IGNORE_VX)) sp.vx_mps = m->velocity.x;
  if (given(PT::IGNORE_VY)) sp.vy_mps = m->velocity.y;
  if (given(PT::IGNORE_VZ)) sp.vz_mps = m->velocity.z;
  if (given(PT::IGNORE_YAW)) sp.yaw_rad = m->yaw;
  // A setpoint before the first estimate: the vehicle is not up yet, nothing to compare with.
  if (modes_) modes_->offboard(sp, est_);
}

bool SimMavros::onSetMode(mavros_msgs::SetMode::Request& req, mavros_msgs::SetMode::Response& res) {
  if (!modes_) {
    res.mode_sent = false;
    return true;
  }
  const std::string mode =
      req.custom_mode.empty() ? "base_mode " + std::to_string(req.base_mode) : req.custom_mode;
  res.mode_sent = modes_->setMode(now_s_, mode, est_);
  ROS_INFO("deck_sim: set_mode %s: %s", mode.c_str(), res.mode_sent ? "accepted" : "refused");
  publishState();
  return true;
}

bool SimMavros::onArming(mavros_msgs::CommandBool::Request& req,
                         mavros_msgs::CommandBool::Response& res) {
  res.success = modes_ && modes_->arm(now_s_, req.value, false, true_height_m_, "cmd/arming");
  res.result = res.success ? kResultAccepted : kResultDenied;
  ROS_INFO("deck_sim: cmd/arming %s: %s", req.value ? "arm" : "disarm",
           res.success ? "accepted" : "refused");
  publishState();
  return true;
}

bool SimMavros::onCommand(mavros_msgs::CommandLong::Request& req,
                          mavros_msgs::CommandLong::Response& res) {
  if (req.command != kArmDisarm || !modes_) {
    res.success = false;
    res.result = kResultUnsupported;
    ROS_WARN("deck_sim: cmd/command %u not modelled", static_cast<unsigned>(req.command));
    return true;
  }
  const bool arm = req.param1 > 0.5f;
  const bool force = std::abs(req.param2 - kForceDisarm) < 0.5f;
  char via[96];
  std::snprintf(via, sizeof via, "cmd/command 400 (param1 %g, param2 %g)", req.param1, req.param2);
  res.success = modes_->arm(now_s_, arm, force, true_height_m_, via);
  res.result = res.success ? kResultAccepted : kResultDenied;
  ROS_INFO("deck_sim: %s: %s", via, res.success ? "accepted" : "refused");
  publishState();
  return true;
}

deckland::sim::AutopilotReport SimMavros::report() const {
  return modes_ ? modes_->report() : deckland::sim::AutopilotReport{};
}

}  // namespace deckland_ros
