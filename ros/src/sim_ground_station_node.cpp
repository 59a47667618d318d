// sim_ground_station: the pilot at the ground station, for deck_sim's ~autopilot mavros. It waits
// until the offboard setpoints have streamed for ~stream_s, then arms (mavros/cmd/arming) and
// switches to OFFBOARD (mavros/set_mode), retrying every ~retry_s until the vehicle reports both
// on mavros/state. Optionally one scripted takeover: when deckland/state first reports
// ~takeover_state, it switches to ~takeover_mode for ~takeover_s, then back to OFFBOARD. It never
// takes the vehicle back from a mode it did not choose (the landing node's give-up action).
//   sub  mavros/setpoint_raw/local (mavros_msgs/PositionTarget), mavros/state (mavros_msgs/State),
//        deckland/state (deckland/LandingStatus)
//   srv  mavros/cmd/arming (CommandBool), mavros/set_mode (SetMode), as a client
// Runs on sim time (sim.launch).
#include <mavros_msgs/CommandBool.h>
#include <mavros_msgs/PositionTarget.h>
#include <mavros_msgs/SetMode.h>
#include <mavros_msgs/State.h>
#include <ros/ros.h>

#include <iostream>
#include <string>

#include "deckland/LandingStatus.h"
#include "deckland_ros/node_util.h"

namespace deckland_ros {

class SimGroundStation {
 public:
  struct Options {
    double stream_s = 1.0;       ///< setpoints streaming this long before arming, s (sim time)
    double retry_s = 1.0;        ///< between two refused requests, s
    std::string takeover_state;  ///< "" : no takeover
    std::string takeover_mode = "POSCTL";
    double takeover_s = 2.0;
  };

  SimGroundStation(ros::NodeHandle nh, Options opt) : nh_(nh), opt_(std::move(opt)) {
    sp_sub_ = nh_.subscribe("mavros/setpoint_raw/local", 10, &SimGroundStation::onSetpoint, this);
    state_sub_ = nh_.subscribe("mavros/state", 10, &SimGroundStation::onState, this);
    landing_sub_ = nh_.subscribe("deckland/state", 10, &SimGroundStation::onLanding, this);
    arming_ = nh_.serviceClient<mavros_msgs::CommandBool>("mavros/cmd/arming");
    set_mode_ = nh_.serviceClient<mavros_msgs::SetMode>("mavros/set_mode");
    timer_ = nh_.createTimer(ros::Duration(0.1), &SimGroundStation::onTimer, this);
  }

 private:
  enum class Stage { kWaitStream, kEngage, kFlying, kTakeover, kBack, kDone };

  void onSetpoint(const mavros_msgs::PositionTarget::ConstPtr&) {
    const ros::Time now = ros::Time::now();
    if (last_sp_.isZero() || (now - last_sp_).toSec() > 0.5) streak_start_ = now;
    last_sp_ = now;
  }
  void onState(const mavros_msgs::State::ConstPtr& m) { state_ = *m; }
  void onLanding(const deckland::LandingStatus::ConstPtr& m) {
    if (stage_ == Stage::kFlying && !opt_.takeover_state.empty() &&
        m->state == opt_.takeover_state) {
      ROS_INFO("sim_ground_station: the landing reports %s: taking over in %s for %.1f s",
               m->state.c_str(), opt_.takeover_mode.c_str(), opt_.takeover_s);
      if (setMode(opt_.takeover_mode)) {
        stage_ = Stage::kTakeover;
        takeover_start_ = ros::Time::now();
      }
    }
  }

  bool setMode(const std::string& mode) {
    mavros_msgs::SetMode srv;
    srv.request.custom_mode = mode;
    const bool ok = set_mode_.call(srv) && srv.response.mode_sent;
    ROS_INFO("sim_ground_station: set_mode %s: %s", mode.c_str(), ok ? "sent" : "refused");
    return ok;
  }
  bool due() {
    const ros::Time now = ros::Time::now();
    if (!last_try_.isZero() && (now - last_try_).toSec() < opt_.retry_s) return false;
    last_try_ = now;
    return true;
  }

  void onTimer(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    switch (stage_) {
      case Stage::kWaitStream:
        if (!last_sp_.isZero() && (now - last_sp_).toSec() < 0.5 &&
            (now - streak_start_).toSec() >= opt_.stream_s) {
          ROS_INFO("sim_ground_station: offboard setpoints for %.1f s: arming, then OFFBOARD",
                   (now - streak_start_).toSec());
          stage_ = Stage::kEngage;
        }
        break;
      case Stage::kEngage:
        if (state_.armed && state_.mode == "OFFBOARD") {
          stage_ = Stage::kFlying;
          break;
        }
        if (!due()) break;
        if (!state_.armed) {
          mavros_msgs::CommandBool srv;
          srv.request.value = true;
          const bool ok = arming_.call(srv) && srv.response.success;
          ROS_INFO("sim_ground_station: cmd/arming: %s", ok ? "armed" : "refused");
          if (!ok) break;
        }
        if (state_.mode != "OFFBOARD") setMode("OFFBOARD");
        break;
      case Stage::kTakeover:
        if ((now - takeover_start_).toSec() >= opt_.takeover_s) {
          ROS_INFO("sim_ground_station: takeover over: back to OFFBOARD");
          stage_ = Stage::kBack;
          last_try_ = ros::Time();
        }
        break;
      case Stage::kBack:
        if (state_.mode == "OFFBOARD") {
          stage_ = Stage::kDone;
        } else if (due()) {
          setMode("OFFBOARD");
        }
        break;
      case Stage::kFlying:
      case Stage::kDone:
        break;
    }
  }

  ros::NodeHandle nh_;
  Options opt_;
  ros::Subscriber sp_sub_, state_sub_, landing_sub_;
  ros::ServiceClient arming_, set_mode_;
  ros::Timer timer_;
  Stage stage_ = Stage::kWaitStream;
  mavros_msgs::State state_;
  ros::Time last_sp_, streak_start_, last_try_, takeover_start_;
};

}  // namespace deckland_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_ground_station");
  ros::NodeHandle nh, pnh("~");
  try {
    using namespace deckland_ros;
    SimGroundStation::Options opt;
    opt.stream_s = optionalDouble(pnh, "stream_s", 1.0, 0.0, 60.0);
    opt.retry_s = optionalDouble(pnh, "retry_s", 1.0, 0.05, 60.0);
    opt.takeover_state = optionalString(pnh, "takeover_state", "");
    opt.takeover_mode = optionalString(pnh, "takeover_mode", "POSCTL");
    opt.takeover_s = optionalDouble(pnh, "takeover_s", 2.0, 0.0, 600.0);
    SimGroundStation station(nh, opt);
    ros::spin();
  } catch (const std::exception& e) {
    std::cerr << "sim_ground_station: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
