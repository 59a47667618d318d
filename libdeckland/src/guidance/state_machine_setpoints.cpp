// LandingStateMachine: how the states set the setpoint. The horizontal law (track: PI or PBVS,
// eq. (3)-(4), with the pad's motion fed forward), eq. (5)-(6) relative to the deck (compensate),
// the altitude ramp of the tracking states (rampZ).
#include "deckland/guidance/state_machine.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace deckland {

namespace tr = transitions;

void LandingStateMachine::setHorizontalFf(const Eigen::Vector2d& v_w) {
  Eigen::Vector2d v = v_w.allFinite() ? v_w : Eigen::Vector2d::Zero();
  const double n = v.norm();
  if (n > config_.pad_motion.max_ff_speed_mps) v *= config_.pad_motion.max_ff_speed_mps / n;
  ff_xy_w_ = v;
}

void LandingStateMachine::rampZ(double target_z_w) {
  const double max_step = config_.landing.vertical_speed_mps * dt_s_;
  const double step = std::clamp(target_z_w - sp_z_, -max_step, max_step);
  sp_z_ += step;
  has_ff_ = true;
  ff_w_ = Eigen::Vector3d(0.0, 0.0, dt_s_ > 0.0 ? step / dt_s_ : 0.0);
}

void LandingStateMachine::track(const GuidanceInput& in) {
  if (tracking_fresh_) {
    pi_.reset();
    tracking_fresh_ = false;
  }
  // The vehicle's side of eq. (3), as in situate().
  const Eigen::Vector2d vehicle_xy = error_vehicle_xy_w_;
  // pad_motion: the pad's velocity fed forward, eq. (3)-(4) on where the pad is now, and for the
  // PI law the setpoint led by the look-ahead (0 by default: with the feed-forward a lead puts the
  // vehicle ahead of the pad until the integral takes it back, and past max_integral_m never;
  // docs/guidance.md). Also while the pad is recent but not seen (landing's last decimetres),
  // from the prediction.
  const std::optional<PadMotionPrediction> moving =
      sit_.pad_recent ? deck_.trackedPad(in.stamp_s) : std::nullopt;
  if (moving) setHorizontalFf(moving->velocity_w);
  if (config_.landing.horizontal_law == HorizontalLaw::kPi) {
    if (moving) {
      sp_xy_ = pi_.step(moving->position_w, vehicle_xy, dt_s_);
    } else if (sit_.pad_seen) {
      sp_xy_ = pi_.step(in.pad.position_w.head<2>(), vehicle_xy, dt_s_);
    }
    return;
  }
  // PBVS is a P law: a lead in its setpoint would stay as an offset, so only the feed-forward
  // (and, while no fresh camera estimate arrives, the setpoint carried along with the pad).
  if (moving) sp_xy_ += ff_xy_w_ * dt_s_;
  // PBVS: needs the camera-frame estimate, fresh and reliable; otherwise the setpoint is held.
  if (!in.pad_camera) return;
  const PadEstimate& e = *in.pad_camera;
  const double age = in.stamp_s - e.stamp_s;
  if (!e.found || !e.reliable || !e.cMp.matrix().allFinite() || !in.bMc.matrix().allFinite() ||
      age < -1e-3 || age > config_.landing.pad_timeout_s) {
    return;
  }
  sp_xy_ = pbvs_.step(e.cMp, in.bMc, in.vehicle.q_wb, vehicle_xy);
}

void LandingStateMachine::compensate(const GuidanceInput& in, bool may_descend, bool final_approach,
                                     double floor_m, bool press) {
  const StateMachineParams& p = config_.landing;
  const VerticalParams& vp = config_.vertical;
  // Calm window (not fallen back): the predicted deck vertical velocity fed forward, so that the
  // relative velocity follows its command (eq. (5) alone closes half of the deck's velocity).
  // Without a confident prediction (calm_window.measured_deck_velocity_ff) the deck velocity
  // measured: the range's deck datum (DeckState::range_deck_velocity_w_mps, or the hold's), and
  // only while the time its relative velocity is of is at most measured_ff_max_age_s old: fed
  // forward across an uncompensated latency the loop oscillates (docs/guidance.md "Latency
  // compensation"). A paper fall-back: none.
  const CalmWindowParams& cw = config_.calm_window;
  // calm_window.wait_height_m's steadiness: in landing, the pad seen and the error small.
  if (state_ == LandingState::kLanding && sit_.pad_seen &&
      sit_.horizontal_error_m.norm() <= cw.wait_height_max_error_m) {
    if (!std::isfinite(steady_since_s_)) steady_since_s_ = sit_.now_s;
  } else {
    steady_since_s_ = std::numeric_limits<double>::quiet_NaN();
  }
  const CalmWindowPlan& plan = planner_.plan();
  const DeckState& deck = deck_.state();
  const bool shaped_fallback = plan.fallback;
  double ff = 0.0;
  if (plan.active && cw.deck_velocity_ff) {
    const DeckPrediction d = deck.predict(DeckAxis::kHeave, sit_.now_s + cw.ff_lead_s);
    if (d.valid && deck.confident(DeckAxis::kHeave, std::max(d.horizon_s, 0.5))) {
      ff = d.rate;
    } else if (cw.measured_deck_velocity_ff && std::isfinite(sit_.deck_velocity_w_mps) &&
               sit_.now_s - sit_.rel_velocity_stamp_s <= cw.measured_ff_max_age_s) {
      ff = sit_.deck_velocity_w_mps;
    }
  }
  double v = 0.0;
  if (press) {
    // touchdown.press_speed_mps: on the deck after a spike, relative to it, until the thrust falls.
    v = std::clamp(ff - config_.touchdown.press_speed_mps, -vp.max_down_speed_mps,
                   vp.max_up_speed_mps);
  } else if (may_descend && (final_approach || shaped_fallback)) {
    // final_speed_mps, or (meet_at_planned_time) the speed that meets the deck at t*.
    const double v_desc = -planner_.approachSpeed(sit_.now_s, sit_.rel_height_m);
    v = std::clamp(v_desc + cw.approach_kp_velocity * (v_desc - sit_.rel_velocity_mps) + ff,
                   -vp.max_down_speed_mps, vp.max_up_speed_mps);
  } else if (may_descend) {
    v = verticalVelocity(vp, sit_.rel_height_m, sit_.rel_velocity_mps).velocity_mps;  // eq. (5)
  } else {
    // Not allowed lower: eq. (5) with the desired relative velocity pulling back up to
    // landing_height_m, or floor_m (or holding the relative height above it).
    double floor = floor_m >= 0.0 ? floor_m : p.landing_height_m;
    const bool waiting = state_ == LandingState::kLanding && plan.active && !plan.descending;
    // calm_window.wait_height_m: with the pad seen steadily (for wait_height_settle_s, the error
    // within wait_height_max_error_m), the wait is lower (the tilt measured better, the final
    // approach shorter), and above that height the vehicle is brought back down to it (no faster
    // than the final approach, on a measured range only). Otherwise the floor is
    // landing_height_m, where the view is wider: in gusts and with a wandering state estimate the
    // small view low over the pad loses it.
    double ceiling = std::numeric_limits<double>::infinity();
    const bool steady = std::isfinite(steady_since_s_) &&
                        sit_.now_s - steady_since_s_ >= cw.wait_height_settle_s - 1e-9;
    if (waiting && cw.wait_height_m > 0.0 && floor_m < 0.0 && steady) {
      floor = cw.wait_height_m;
      ceiling = cw.wait_height_m;
    }
    double v_des = vp.descent_gain_per_s * std::max(0.0, floor - sit_.rel_height_m);
    if (waiting && !sit_.range_held && sit_.rel_height_m > ceiling) {
      v_des = -std::min(vp.descent_gain_per_s * (sit_.rel_height_m - ceiling), cw.final_speed_mps);
    }
    // The wait's own gain (calm_window.wait_kp_velocity): the deck's velocity is fed forward, and
    // a gain of 1 around the filter's and the autopilot's lags leaves the waiting vehicle
    // oscillating over the deck.
    const double kp = waiting ? cw.wait_kp_velocity : vp.kp_velocity;
    v = std::clamp(v_des + kp * (v_des - sit_.rel_velocity_mps) + ff, -vp.max_down_speed_mps,
                   vp.max_up_speed_mps);
  }
  // The change of v*_z is limited (max_accel_mps2): a smooth entry, no jerk on the autopilot.
  const double dv = vp.max_accel_mps2 * dt_s_;
  v = std::clamp(v, vz_cmd_mps_ - dv, vz_cmd_mps_ + dv);
  vz_cmd_mps_ = v;
  // Stopped (not allowed lower) with a command that no longer goes down: the setpoint that led
  // the descent (up to max_lead_m below the vehicle) would keep the autopilot going down onto the
  // deck; eq. (6) integrates on from the vehicle's height instead.
  if (!may_descend && v >= 0.0) sp_z_ = std::max(sp_z_, in.vehicle.position_w.z());
  sp_z_ = verticalSetpoint(vp, sp_z_, in.vehicle.position_w.z(), v, dt_s_);  // eq. (6)
  has_ff_ = true;
  ff_w_ = Eigen::Vector3d(0.0, 0.0, v);
}

}  // namespace deckland
