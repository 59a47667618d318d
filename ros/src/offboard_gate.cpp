#include "deckland_ros/offboard_gate.h"

namespace deckland_ros {

const char* toString(Authority authority) {
  switch (authority) {
    case Authority::kWaiting:
      return "waiting";
    case Authority::kCommanding:
      return "commanding";
    case Authority::kPaused:
      return "paused";
  }
  return "unknown";
}

Authority OffboardGate::update(double now_s) {
  stale_ = !have_status_ || !(now_s - status_.stamp_s <= status_timeout_s_);
  const bool follows = !stale_ && status_.connected && status_.armed && status_.mode == "OFFBOARD";
  const Authority before = authority_;
  if (follows) {
    authority_ = Authority::kCommanding;
  } else if (authority_ == Authority::kCommanding) {
    authority_ = Authority::kPaused;
  }
  resumed_ = before == Authority::kPaused && authority_ == Authority::kCommanding;
  return authority_;
}

std::string OffboardGate::why() const {
  if (authority_ == Authority::kCommanding) return "";
  if (!have_status_) return "no autopilot state yet (mavros_state)";
  if (stale_) return "the autopilot state is older than its timeout (MAVROS link lost?)";
  if (!status_.connected) return "MAVROS is not connected to the autopilot";
  if (status_.mode != "OFFBOARD") return "the autopilot is in " + status_.mode + ", not OFFBOARD";
  if (!status_.armed) return "the autopilot is not armed";
  return "";
}

}  // namespace deckland_ros
