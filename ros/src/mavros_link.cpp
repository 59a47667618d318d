#include "deckland_ros/mavros_link.h"

#include <mavros_msgs/CommandBool.h>
#include <mavros_msgs/CommandLong.h>
#include <mavros_msgs/SetMode.h>

#include <algorithm>
#include <chrono>
#include <functional>

#include "deckland_ros/conversions.h"
#include "deckland_ros/node_util.h"

namespace deckland_ros {

namespace {
constexpr std::uint16_t kMavCmdComponentArmDisarm = 400;  // MAVLink MAV_CMD_COMPONENT_ARM_DISARM
constexpr float kPx4ForceDisarm = 21196.0f;               // param2: disarm even in the air

const char* modeOf(GiveUpAction a) {
  switch (a) {
    case GiveUpAction::kHold:
      return "AUTO.LOITER";
    case GiveUpAction::kLand:
      return "AUTO.LAND";
    case GiveUpAction::kRtl:
      return "AUTO.RTL";
  }
  return "AUTO.LOITER";
}
}  // namespace

mavros_msgs::PositionTarget toPositionTarget(const deckland::Setpoint& sp, const ros::Time& stamp) {
  mavros_msgs::PositionTarget m;
  m.header.stamp = stamp;
  // FRAME_LOCAL_NED: MAVROS takes ENU values in its local frame and converts them to NED.
  m.coordinate_frame = mavros_msgs::PositionTarget::FRAME_LOCAL_NED;
  m.type_mask = mavros_msgs::PositionTarget::IGNORE_AFX | mavros_msgs::PositionTarget::IGNORE_AFY |
                mavros_msgs::PositionTarget::IGNORE_AFZ |
                mavros_msgs::PositionTarget::IGNORE_YAW_RATE;
  m.position.x = sp.position_w.x();
  m.position.y = sp.position_w.y();
  m.position.z = sp.position_w.z();
  const Eigen::Vector3d v = sp.has_velocity_ff ? sp.velocity_ff_w : Eigen::Vector3d::Zero();
  m.velocity.x = v.x();
  m.velocity.y = v.y();
  m.velocity.z = v.z();
  m.yaw = static_cast<float>(sp.yaw_rad);
  return m;
}

MavrosLink::MavrosLink(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), gate_(optionalDouble(pnh, "state_timeout_s", 3.0, 0.1, 60.0)) {
  const std::string give_up = optionalString(pnh, "give_up_action", "hold");
  if (give_up == "hold") {
    give_up_ = GiveUpAction::kHold;
  } else if (give_up == "land") {
    give_up_ = GiveUpAction::kLand;
  } else if (give_up == "rtl") {
    give_up_ = GiveUpAction::kRtl;
  } else {
    throw ParameterError("parameter " + pnh.resolveName("give_up_action") + " = '" + give_up +
                         "': expected hold, land or rtl");
  }
  const std::string cut = optionalString(pnh, "motor_cut_action", "none");
  if (cut == "none") {
    cut_ = MotorCutAction::kNone;
  } else if (cut == "disarm") {
    cut_ = MotorCutAction::kDisarm;
  } else if (cut == "land_mode") {
    cut_ = MotorCutAction::kLandMode;
  } else {
    throw ParameterError("parameter " + pnh.resolveName("motor_cut_action") + " = '" + cut +
                         "': expected none, disarm or land_mode");
  }
  request_offboard_ = optionalBool(pnh, "request_offboard", false);
  raw_pub_ = nh_.advertise<mavros_msgs::PositionTarget>("setpoint_raw", 10);
  state_sub_ = nh_.subscribe("mavros_state", 10, &MavrosLink::onState, this);
  set_mode_ = nh_.serviceClient<mavros_msgs::SetMode>("set_mode");
  arming_ = nh_.serviceClient<mavros_msgs::CommandBool>("cmd/arming");
  command_ = nh_.serviceClient<mavros_msgs::CommandLong>("cmd/command");
  if (cut_ == MotorCutAction::kNone) {
    ROS_INFO(
        "landing: motor_cut_action none: the motor cut is published on %s only; nothing stops "
        "the motors unless a node acts on it (disarm or land_mode do it through MAVROS)",
        nh_.resolveName("motor_cut").c_str());
  }
}

MavrosLink::~MavrosLink() {
  for (auto& c : calls_) c.wait_for(std::chrono::seconds(2));
}

void MavrosLink::onState(const mavros_msgs::State::ConstPtr& msg) {
  AutopilotStatus s;
  s.stamp_s = toSeconds(ros::Time::now());
  s.connected = msg->connected;
  s.armed = msg->armed;
  s.mode = msg->mode;
  gate_.setStatus(s);
}

Authority MavrosLink::update(double now_s) {
  const Authority before = gate_.authority();
  const Authority a = gate_.update(now_s);
  if (a != before) {
    ROS_INFO("landing: %s%s%s", toString(a), a == Authority::kCommanding ? "" : ": ",
             gate_.why().c_str());
  }
  if (streaming_since_s_ < 0.0) streaming_since_s_ = now_s;
  if (request_offboard_ && a == Authority::kWaiting && gate_.haveStatus() &&
      now_s - streaming_since_s_ >= 1.0 && now_s - last_request_s_ >= 2.0) {
    last_request_s_ = now_s;
    if (gate_.status().mode != "OFFBOARD") setMode("OFFBOARD", "request_offboard");
    if (!gate_.status().armed) {
      call("arm", [this] {
        mavros_msgs::CommandBool srv;
        srv.request.value = true;
        return arming_.call(srv) && srv.response.success;
      });
    }
  }
  return a;
}

void MavrosLink::publish(const deckland::Setpoint& sp, const ros::Time& stamp) {
  raw_pub_.publish(toPositionTarget(sp, stamp));
}

void MavrosLink::handBack(const std::string& why) {
  ROS_WARN("landing: %s: handing the vehicle back to the autopilot, %s", why.c_str(),
           modeOf(give_up_));
  setMode(modeOf(give_up_), "hand-back");
}

void MavrosLink::cutMotors() {
  if (cut_sent_) return;
  cut_sent_ = true;
  switch (cut_) {
    case MotorCutAction::kNone:
      ROS_INFO("landing: motor cut: topic only (motor_cut_action none)");
      return;
    case MotorCutAction::kLandMode:
      setMode("AUTO.LAND", "motor cut");
      return;
    case MotorCutAction::kDisarm:
      ROS_INFO("landing: motor cut: forced disarm through cmd/command");
      call("disarm", [this] {
        mavros_msgs::CommandLong srv;
        srv.request.command = kMavCmdComponentArmDisarm;
        srv.request.param1 = 0.0f;  // disarm
        srv.request.param2 = kPx4ForceDisarm;
        return command_.call(srv) && srv.response.success;
      });
      return;
  }
}

void MavrosLink::setMode(const std::string& mode, const std::string& why) {
  call("set_mode " + mode + " (" + why + ")", [this, mode] {
    mavros_msgs::SetMode srv;
    srv.request.custom_mode = mode;
    return set_mode_.call(srv) && srv.response.mode_sent;
  });
}

void MavrosLink::call(const std::string& what, std::function<bool()> request) {
  // Finished calls are dropped; a running one keeps its thread until it returns.
  calls_.erase(std::remove_if(calls_.begin(), calls_.end(),
                              [](std::future<void>& f) {
                                return f.wait_for(std::chrono::seconds(0)) ==
                                       std::future_status::ready;
                              }),
               calls_.end());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_request_ = what;
  }
  calls_.push_back(std::async(std::launch::async, [this, what, request] {
    const bool ok = request();
    if (!ok) {
      std::lock_guard<std::mutex> lock(mutex_);
      ++service_failures_;
      ROS_WARN("landing: %s: the autopilot did not accept it (or MAVROS did not answer)",
               what.c_str());
    }
  }));
}

std::uint64_t MavrosLink::serviceFailures() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return service_failures_;
}

std::string MavrosLink::lastRequest() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_request_;
}

}  // namespace deckland_ros
