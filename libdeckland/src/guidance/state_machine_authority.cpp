// The landing and the autopilot's authority: the resumption after the autopilot stopped following
// the setpoints (a pilot's takeover), and the names of the hand-back requests.
#include <algorithm>

#include "deckland/guidance/state_machine.h"

namespace deckland {

const char* toString(HandBack hand_back) {
  switch (hand_back) {
    case HandBack::kNone:
      return "none";
    case HandBack::kGaveUp:
      return "gave up";
    case HandBack::kPadLost:
      return "pad lost past the ascent's timeout";
    case HandBack::kRangeLost:
      return "range lost in the final approach";
  }
  return "unknown";
}

void LandingStateMachine::resumeAfterInterruption(const std::string& reason) {
  resume_reason_ = reason;
}

void LandingStateMachine::resumeSafely(const std::string& reason) {
  sp_z_ = vehicle_z_m_;  // wherever the pilot left the vehicle
  sp_xy_ = error_vehicle_xy_w_;
  const StateMachineParams& p = config_.landing;
  switch (state_) {
    case LandingState::kDescending:
    case LandingState::kCompensation:
    case LandingState::kLanding:
      return switchTo(LandingState::kHolding, reason + ": holding at the current height");
    case LandingState::kHolding:
      hold_altitude_m_ =
          std::clamp(sit_.altitude_m, p.min_tracking_altitude_m, p.max_tracking_altitude_m);
      return note(sit_.now_s, reason + ": holding at the current height");
    default:
      return note(sit_.now_s, reason);
  }
}

}  // namespace deckland
