#pragma once
/// \file
/// \brief The landing node's side of MAVROS: the setpoint as mavros_msgs/PositionTarget, the
/// flight mode from /mavros/state (OffboardGate), the hand-back to the autopilot when the landing
/// gives up, and the motor cut as the autopilot's disarm or land mode.
///
///   pub  setpoint_raw (mavros_msgs/PositionTarget: position, velocity feed-forward and yaw,
///        FRAME_LOCAL_NED, values in ENU: MAVROS converts; for /mavros/setpoint_raw/local)
///   sub  mavros_state (mavros_msgs/State)
///   srv  set_mode (mavros_msgs/SetMode), cmd/arming (mavros_msgs/CommandBool), cmd/command
///        (mavros_msgs/CommandLong), each called from a thread of its own so that a slow reply
///        never stalls the control loop

#include <mavros_msgs/PositionTarget.h>
#include <mavros_msgs/State.h>
#include <ros/ros.h>

#include <cstdint>
#include <future>
#include <mutex>
#include <string>
#include <vector>

#include "deckland/types.h"
#include "deckland_ros/offboard_gate.h"

namespace deckland_ros {

/// The setpoint as MAVROS's setpoint_raw/local takes it: position, velocity feed-forward (zero
/// when none) and yaw; accelerations and the yaw rate ignored (type_mask).
mavros_msgs::PositionTarget toPositionTarget(const deckland::Setpoint& sp, const ros::Time& stamp);

/// What the node asks of the autopilot when the landing hands the vehicle back (it gave up, the
/// pad stayed lost, the range was lost in the final approach): PX4's hold (AUTO.LOITER), land
/// (AUTO.LAND) or return (AUTO.RTL).
enum class GiveUpAction { kHold, kLand, kRtl };
/// How the motor cut reaches the motors: not at all (the `motor_cut` topic only), PX4's forced
/// disarm (MAV_CMD_COMPONENT_ARM_DISARM), or PX4's land mode (its land detector disarms).
enum class MotorCutAction { kNone, kDisarm, kLandMode };

class MavrosLink {
 public:
  /// Reads ~give_up_action (hold|land|rtl, default hold), ~motor_cut_action (none|disarm|land_mode,
  /// default none), ~request_offboard (bool, default false), ~state_timeout_s (default 3).
  /// Throws ParameterError naming a bad one.
  MavrosLink(ros::NodeHandle nh, ros::NodeHandle pnh);
  ~MavrosLink();

  /// The flight mode at now_s (OffboardGate::update); with ~request_offboard, asks for OFFBOARD
  /// and arming while waiting, once setpoints have streamed for a second (never after the pilot
  /// took over: a pause is the pilot's).
  Authority update(double now_s);
  const OffboardGate& gate() const { return gate_; }

  void publish(const deckland::Setpoint& sp, const ros::Time& stamp);

  /// The landing cannot go on by itself (it gave up, the pad stayed lost, the range was lost in
  /// the final approach: deckland::HandBack): the vehicle back to the autopilot, ~give_up_action.
  void handBack(const std::string& why);
  /// The landing conditions hold: the cut through the autopilot (once).
  void cutMotors();

  std::uint64_t serviceFailures() const;
  std::string lastRequest() const;
  GiveUpAction giveUpAction() const { return give_up_; }
  MotorCutAction motorCutAction() const { return cut_; }

 private:
  void onState(const mavros_msgs::State::ConstPtr& msg);
  void setMode(const std::string& mode, const std::string& why);
  void call(const std::string& what, std::function<bool()> request);

  ros::NodeHandle nh_;
  OffboardGate gate_;
  GiveUpAction give_up_ = GiveUpAction::kHold;
  MotorCutAction cut_ = MotorCutAction::kNone;
  bool request_offboard_ = false;
  bool cut_sent_ = false;
  double streaming_since_s_ = -1.0, last_request_s_ = -1e9;
  ros::Publisher raw_pub_;
  ros::Subscriber state_sub_;
  ros::ServiceClient set_mode_, arming_, command_;
  mutable std::mutex mutex_;
  std::uint64_t service_failures_ = 0;
  std::string last_request_;
  std::vector<std::future<void>> calls_;
};

}  // namespace deckland_ros
