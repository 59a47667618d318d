#pragma once
/// \file
/// \brief When the landing node may command the vehicle, from the autopilot's flight mode.
///
/// PX4 follows offboard setpoints only in OFFBOARD mode, armed, and accepts the switch to OFFBOARD
/// only while setpoints already stream. So the node streams a hold setpoint (the vehicle's current
/// pose) from the start, runs the mission only while the autopilot is in OFFBOARD and armed, and
/// when the pilot takes over (any other mode) stops the mission and streams the hold setpoint
/// again, so that the pilot can hand back. On the next OFFBOARD entry the landing resumes from a
/// safe state (deckland::GuidanceChain::resumeAfterInterruption). ROS-free: the node feeds it
/// /mavros/state.

#include <string>

namespace deckland_ros {

/// The autopilot's mode as MAVROS reports it (mavros_msgs/State).
struct AutopilotStatus {
  double stamp_s = 0.0;  ///< when it was received, s
  bool connected = false;
  bool armed = false;
  std::string mode;  ///< PX4's mode name as MAVROS spells it: "OFFBOARD", "AUTO.LOITER", ...
};

/// What the node does at a control step.
enum class Authority {
  kWaiting,     ///< not yet in OFFBOARD and armed: hold setpoints only, the mission not started
  kCommanding,  ///< in OFFBOARD and armed: the mission runs
  kPaused,      ///< left OFFBOARD (or disarmed, or the link lost) after commanding: hold only
};
const char* toString(Authority authority);

class OffboardGate {
 public:
  /// `status_timeout_s`: a status older than this counts as a lost link (MAVROS sends the state
  /// at least once a second), s.
  explicit OffboardGate(double status_timeout_s = 3.0) : status_timeout_s_(status_timeout_s) {}

  void setStatus(const AutopilotStatus& status) {
    status_ = status;
    have_status_ = true;
  }

  /// The authority at now_s. `resumed()` then tells whether this step is the first one
  /// commanding again after a pause.
  Authority update(double now_s);
  bool resumed() const { return resumed_; }
  Authority authority() const { return authority_; }
  /// Why the node is not commanding (empty while it is).
  std::string why() const;
  const AutopilotStatus& status() const { return status_; }
  bool haveStatus() const { return have_status_; }

 private:
  double status_timeout_s_;
  AutopilotStatus status_;
  bool have_status_ = false;
  bool stale_ = true;
  Authority authority_ = Authority::kWaiting;
  bool resumed_ = false;
};

}  // namespace deckland_ros
