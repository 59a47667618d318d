#pragma once
/// \file
/// \brief deck_sim's `~autopilot: mavros`: the simulated vehicle behind MAVROS's interface, as
/// PX4 + MAVROS show it to the on-board nodes.
///   pub  mavros/state (mavros_msgs/State: on every change and at least once a second of sim
///        time), mavros/local_position/odom (nav_msgs/Odometry: map, twist in base_link),
///        mavros/imu/data (sensor_msgs/Imu: specific force and the estimate's orientation)
///   sub  mavros/setpoint_raw/local (mavros_msgs/PositionTarget, FRAME_LOCAL_NED: ENU values in
///        the world frame as MAVROS hands them over; position, velocity and yaw where the type
///        mask does not ignore them; accelerations are not modelled)
///   srv  mavros/set_mode (SetMode), mavros/cmd/arming (CommandBool), mavros/cmd/command
///        (CommandLong: 400 MAV_CMD_COMPONENT_ARM_DISARM, param1 1 arm / 0 disarm, param2 21196
///        forces the disarm in the air)
/// The modes and arming are deckland::sim::FlightModes (simulation/).

#include <mavros_msgs/CommandBool.h>
#include <mavros_msgs/CommandLong.h>
#include <mavros_msgs/PositionTarget.h>
#include <mavros_msgs/SetMode.h>
#include <mavros_msgs/State.h>
#include <ros/ros.h>

#include <memory>
#include <optional>
#include <string>

#include "deckland_sim/flight_modes.h"
#include "deckland_sim/pilot.h"

namespace deckland_ros {

class SimMavros {
 public:
  struct Options {
    std::string world_frame = "map", base_frame = "base_link";
    std::string initial_mode = "POSCTL";
    deckland::sim::FlightModeParams modes;
  };
  /// \param epoch_s ROS time of simulation time 0
  SimMavros(ros::NodeHandle nh, double epoch_s, Options opt);

  /// The step's IMU samples and state estimate, as MAVROS publishes them (the odometry last), and
  /// the state when it changed or a second has passed.
  void publish(const deckland::sim::SensorFrame& in);
  /// ROS time of the last setpoint_raw received (0 before any), s.
  double lastSetpointStamp() const { return last_setpoint_s_; }
  /// What the position controller flies this step. \param true_height_m the gear above the deck
  /// (ground truth, for the land detector and the report).
  deckland::Setpoint fly(const deckland::sim::SensorFrame& in, double true_height_m);
  /// The name the lockstep waits on: the resolved setpoint_raw topic.
  std::string setpointTopic() const { return sp_sub_.getTopic(); }
  deckland::sim::AutopilotReport report() const;

 private:
  void onSetpoint(const mavros_msgs::PositionTarget::ConstPtr& m);
  bool onSetMode(mavros_msgs::SetMode::Request& req, mavros_msgs::SetMode::Response& res);
  bool onArming(mavros_msgs::CommandBool::Request& req, mavros_msgs::CommandBool::Response& res);
  bool onCommand(mavros_msgs::CommandLong::Request& req, mavros_msgs::CommandLong::Response& res);
  void publishState();
  deckland::sim::FlightModes& modes(const deckland::VehicleState& est);

  ros::NodeHandle nh_;
  double epoch_s_;
  Options opt_;
  ros::Publisher state_pub_, odom_pub_, imu_pub_;
  ros::Subscriber sp_sub_;
  ros::ServiceServer set_mode_srv_, arming_srv_, command_srv_;
  std::optional<deckland::sim::FlightModes> modes_;  ///< made at the first estimate (home)
  deckland::VehicleState est_;                       ///< the latest estimate
  double now_s_ = 0;                                 ///< simulation time of the step, s
  double true_height_m_ = 0;
  double last_setpoint_s_ = 0;
  double last_state_pub_s_ = -1e9;
  std::string published_mode_;
  bool published_armed_ = false;
  long bad_frames_ = 0;  ///< setpoints in a frame other than FRAME_LOCAL_NED (refused)
};

}  // namespace deckland_ros
