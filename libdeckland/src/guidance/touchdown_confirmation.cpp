// LandingStateMachine: the motor cut confirmed by contact evidence
// (landing.touchdown_confirmation: multi_sensor; TouchdownDetector), and the height check's
// veto of the landing (height_check.h).
#include "deckland/guidance/state_machine.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "guidance/format.h"

namespace deckland {

using detail::fmt;

namespace tr = transitions;

bool LandingStateMachine::confirmTouchdown(const GuidanceInput& in,
                                           const transitions::TouchdownCheck& check) {
  const StateMachineParams& p = config_.landing;
  const TouchdownDetectorConfig& c = config_.touchdown;
  // A spike from before the range's last lift-off is the contact that ended (the quad sat on the
  // deck, was refused the cut and climbed back): it says nothing about this contact, and with
  // the thrust low as the climb is stopped it would veto a good descent.
  TouchdownEvidence ev = in.touchdown;
  if (ev.spike && std::isfinite(ev.last_spike_s) && ev.last_spike_s <= deck_.state().lift_off_s) {
    ev.spike = false;
  }
  const TouchdownVerdict verdict =
      touchdownVerdict(ev, tr::rangeUsable(sit_, p), sit_.rel_height_m, c);
  if (verdict == TouchdownVerdict::kDisagreement) {
    confirm_waiting_ = false;
    abort(LandingState::kHolding, "touchdown vetoed: " + ev.describe() + " but the range says " +
                                      fmt(sit_.rel_height_m) + " m");
    return true;
  }
  const bool contact = verdict == TouchdownVerdict::kContact;
  // touchdown.press_speed_mps: a spike with the range on the deck in the final descent, the thrust
  // not yet low (a soft touchdown): press down so that the thrust falls, and wait for it as below
  // the cut height. Not while waiting for a calm window: a bump there is no touchdown planned.
  const CalmWindowPlan& plan = planner_.plan();
  const bool descending = !plan.active || plan.descending || plan.fallback;
  const bool press = c.press_speed_mps > 0.0 && !contact && descending && ev.spike &&
                     ev.available() && tr::rangeUsable(sit_, p) &&
                     sit_.rel_height_m <= c.press_max_height_m;
  if (!check.below_cut_height && !contact && !press) {
    confirm_waiting_ = false;  // above the cut height, no contact: the descent goes on (runLanding)
    return false;
  }
  // Below the cut height by the range, or in contact with the range agreeing (with the feet on the
  // deck the sonar reads about its own height above them, which may be the cut height): the
  // landing conditions must hold, as for the paper's cut.
  tr::TouchdownCheck conditions = check;
  if (contact || press) conditions.below_cut_height = true;
  if (!conditions.all() && press && !check.below_cut_height) {
    confirm_waiting_ = false;  // no press without the landing conditions: the landing goes on
    return false;
  }
  if (!conditions.all()) {
    confirm_waiting_ = false;
    abort(LandingState::kHolding, "touchdown refused: " + conditions.failed());
    return true;
  }
  if (contact) {
    confirm_waiting_ = false;
    landed_ = true;
    motor_cut_ = true;
    reason_ = "motor cut: relative height " + fmt(sit_.rel_height_m) + " m, error " +
              fmt(sit_.horizontal_error_m.norm()) + " m, relative speed " +
              fmt(sit_.rel_velocity_mps) + " m/s, pad seen " + fmt(sit_.pad_age_s) +
              " s before (1-sigma " + fmt(sit_.pad_xy_std_m) +
              " m), contact confirmed: " + ev.describe();
    note(sit_.now_s, reason_);
    return true;
  }
  if (!confirm_waiting_) {
    confirm_waiting_ = true;
    confirm_since_s_ = sit_.now_s;
  }
  if (sit_.now_s - confirm_since_s_ > c.confirm_timeout_s) {
    confirm_waiting_ = false;
    abort(LandingState::kHolding, "touchdown vetoed: the range says " + fmt(sit_.rel_height_m) +
                                      " m but no contact within " + fmt(c.confirm_timeout_s) +
                                      " s: " + ev.describe());
    return true;
  }
  // Waiting for the contact: the final descent goes on gently (eq. (5)-(6) at its slowest rate
  // this close to the deck), tracking the pad; after a spike it presses (press_speed_mps).
  track(in);
  compensate(in, true, false, -1.0, press);  // press: below the cut height as above it
  return true;
}

bool LandingStateMachine::heightAgrees(const char* what, bool* noted) {
  const HeightCheckVerdict& v = height_.verdict();
  if (!v.judged || v.consistent) return true;
  if (noted && height_.vetoStarted() && !(height_note_s_ == sit_.now_s)) {
    height_note_s_ = sit_.now_s;
    note(sit_.now_s, std::string("height check: ") + what + ": " + v.why);
    *noted = true;
  }
  return false;
}

}  // namespace deckland
