// The landing states' names and the transition predicates of state_machine.h.
#include <cmath>

#include "deckland/guidance/state_machine.h"
#include "guidance/format.h"

namespace deckland {

using detail::fmt;

namespace {
constexpr std::array<LandingState, kLandingStateCount> kAllStates = {
    LandingState::kInitialization, LandingState::kInspection, LandingState::kHolding,
    LandingState::kDescending,     LandingState::kAscending,  LandingState::kCompensation,
    LandingState::kLanding};
}  // namespace

const char* toString(LandingState state) {
  switch (state) {
    case LandingState::kInitialization:
      return "initialization";
    case LandingState::kInspection:
      return "inspection";
    case LandingState::kHolding:
      return "holding";
    case LandingState::kDescending:
      return "descending";
    case LandingState::kAscending:
      return "ascending";
    case LandingState::kCompensation:
      return "compensation";
    case LandingState::kLanding:
      return "landing";
  }
  return "unknown";
}

std::optional<LandingState> landingStateFromString(const std::string& name) {
  for (LandingState s : kAllStates) {
    if (name == toString(s)) return s;
  }
  return std::nullopt;
}

const std::array<LandingState, kLandingStateCount>& allLandingStates() { return kAllStates; }

// --- transition predicates -----------------------------------------------------------------------
namespace transitions {

bool padSeen(const Situation& s, const StateMachineParams&) { return s.pad_seen; }
bool padLost(const Situation& s, const StateMachineParams& p) { return !padSeen(s, p); }
bool padRecent(const Situation& s, const StateMachineParams&) { return s.pad_recent; }
bool padFreshForTouchdown(const Situation& s, const StateMachineParams& p) {
  return s.pad_recent && s.pad_age_s <= p.touchdown_pad_age_s;
}
bool aligned(const Situation& s, const StateMachineParams& p) {
  return s.pad_seen && s.horizontal_error_m.norm() <= p.align_enter_m;
}
bool misaligned(const Situation& s, const StateMachineParams& p) {
  return s.pad_seen && s.horizontal_error_m.norm() > p.align_exit_m;
}
bool aboveMinTrackingAltitude(const Situation& s, const StateMachineParams& p) {
  return s.altitude_m > p.min_tracking_altitude_m + p.altitude_tolerance_m;
}
bool atMinTrackingAltitude(const Situation& s, const StateMachineParams& p) {
  return !aboveMinTrackingAltitude(s, p);
}
bool atMaxTrackingAltitude(const Situation& s, const StateMachineParams& p) {
  return std::abs(s.altitude_m - p.max_tracking_altitude_m) <= p.altitude_tolerance_m;
}
bool rangeUsable(const Situation& s, const StateMachineParams&) { return s.range_ok; }
bool reachedInitialPoint(const Situation& s, const StateMachineParams& p) {
  return s.distance_to_target_m <= p.position_tolerance_m && atMaxTrackingAltitude(s, p);
}
bool ascendTimedOut(const Situation& s, const StateMachineParams& p) {
  return padLost(s, p) && s.time_in_state_s >= p.ascend_timeout_s;
}
bool deckLevel(const Situation& s, const StateMachineParams& p) {
  return withinDeckLimits(s.deck_roll_rad, s.deck_pitch_rad, p);
}
bool closeToDeck(const Situation& s, const StateMachineParams& p) {
  return rangeUsable(s, p) && s.rel_height_m <= p.landing_height_m;
}
bool attemptTimedOut(const Situation& s, const StateMachineParams& p) {
  return s.attempt_s > p.max_attempt_s;
}
bool atHoldAltitude(const Situation& s, const StateMachineParams& p) {
  return std::abs(s.altitude_m - s.hold_altitude_m) <= p.altitude_tolerance_m;
}
bool holdingToDescending(const Situation& s, const StateMachineParams& p) {
  return aligned(s, p) && aboveMinTrackingAltitude(s, p) && atHoldAltitude(s, p);
}
bool holdingToCompensation(const Situation& s, const StateMachineParams& p) {
  return aligned(s, p) && atMinTrackingAltitude(s, p) && rangeUsable(s, p) &&
         s.hold_altitude_m <= p.min_tracking_altitude_m + p.altitude_tolerance_m;
}
bool compensationToLanding(const Situation& s, const StateMachineParams& p) {
  return closeToDeck(s, p) && deckLevel(s, p) && aligned(s, p);
}

std::string TouchdownCheck::failed() const {
  std::string out;
  auto add = [&](bool ok, const std::string& what) {
    if (ok) return;
    if (!out.empty()) out += ", ";
    out += what;
  };
  add(below_cut_height, "not below the cut height");
  if (pad_recent) {
    add(aligned, "not aligned");
    add(deck_level, "deck not level");
  } else {
    const bool aged = std::isfinite(pad_age_s) && pad_age_s >= 0.0;
    add(false, aged ? "pad unseen for " + fmt(pad_age_s) + " s" : std::string("pad unseen"));
  }
  add(slow, "too fast");
  return out;
}

TouchdownCheck touchdownCheck(const Situation& s, const StateMachineParams& p) {
  TouchdownCheck c;
  // The height at the last reading too (docs/guidance.md): a prediction over a late
  // reading with a lagging velocity (150 ms latency, a sharp deceleration) read 9 cm while the
  // readings said 18 cm, and the motors were cut 5 cm above the deck.
  c.below_cut_height = rangeUsable(s, p) && s.rel_height_m < p.cut_height_m &&
                       !(s.rel_height_at_reading_m >= p.cut_height_m);
  // Touchdown is checked in landing, where the last observation counts (padRecent): the final
  // descent needed a fresher one (padFreshForTouchdown), and on the deck the cut is the safe end.
  c.pad_recent = s.pad_recent;
  c.pad_age_s = s.pad_age_s;
  c.aligned = s.pad_recent && s.horizontal_error_m.norm() <= p.touchdown_align_m;
  c.deck_level = s.pad_recent && deckLevel(s, p);
  c.slow = rangeUsable(s, p) && std::abs(s.rel_velocity_mps) <= p.max_touchdown_speed_mps;
  return c;
}

}  // namespace transitions

}  // namespace deckland
