#include "deckland/guidance/state_machine.h"

#include "guidance/format.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace deckland {

using detail::fmt;

namespace {
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

// pad_motion.search: predicted centres ascending and inspection on where the pad
// is predicted now; last_seen (or pad_motion off) searches where the paper does.
bool searchPredicted(const PadMotionConfig& m) {
  return m.enabled && m.search == PadSearch::kPredicted;
}

// The abort's reason for a range unusable in `phase` and not held (holdRange()'s why_not).
std::string rangeLostReason(const char* phase, const std::string& why_not) {
  return std::string("range stale or invalid in ") + phase + (why_not.empty() ? "" : " " + why_not);
}
}  // namespace

// --- the machine -------------------------------------------------------------------------------
namespace tr = transitions;

LandingStateMachine::LandingStateMachine(const LandingConfig& config)
    : config_(config),
      pi_(config.horizontal),
      gust_(config.gust_ff),
      pbvs_(config.pbvs),
      inspection_(config.inspection),
      deck_(deckEstimatorConfig(config)),
      planner_(config),
      height_(config.height_check) {
  config_.validate();
}

void LandingStateMachine::start(double stamp_s, const VehicleState& vehicle,
                                const std::optional<Eigen::Vector2d>& approx_pad_xy_w) {
  if (!std::isfinite(stamp_s) || !finite(vehicle.position_w)) {
    throw std::invalid_argument("LandingStateMachine::start: non-finite time or vehicle position");
  }
  started_ = true;
  state_ = LandingState::kInitialization;
  state_since_s_ = stamp_s;
  last_stamp_s_ = stamp_s;
  dt_s_ = 0.0;
  aborts_ = 0;
  gave_up_ = false;
  gave_up_reported_ = false;
  hand_back_ = HandBack::kNone;
  landed_ = false;
  motor_cut_ = false;
  log_.clear();
  events_.clear();
  record_.clear();
  time_in_.fill(0.0);
  if (approx_pad_xy_w && approx_pad_xy_w->allFinite()) {
    deck_.setApproximatePad(stamp_s, *approx_pad_xy_w, false);
  }
  init_xy_w_ = vehicle.position_w.head<2>();
  init_prev_target_xy_w_.reset();
  init_prev_target_t_s_ = 0.0;
  init_target_vel_w_.setZero();
  error_vehicle_xy_w_ = vehicle.position_w.head<2>();
  sp_xy_ = vehicle.position_w.head<2>();
  sp_z_ = vehicle.position_w.z();
  sp_yaw_ = yawOf(vehicle.q_wb);
  ff_w_.setZero();
  has_ff_ = false;
  tracking_fresh_ = true;
  deck_.reset(stamp_s);  // the deck, the range's use, the pad's motion (fed the approximate pad)
  planner_.reset(false, 0.0);
  height_.reset();
  height_note_s_ = std::numeric_limits<double>::quiet_NaN();
  last_blind_climb_s_ = -1e300;
  steady_since_s_ = std::numeric_limits<double>::quiet_NaN();
  misaligned_ = over_exit_ = false;
  backoff_pending_ = false;
  gust_.reset();
  ff_xy_w_.setZero();
  reason_ =
      approximatePad() ? "start above the approximate pad position" : "start where the quad is";
  note(stamp_s, reason_);
}

void LandingStateMachine::setApproximatePad(const Eigen::Vector2d& xy_w) {
  deck_.setApproximatePad(last_stamp_s_, xy_w, started_);
}

void LandingStateMachine::switchTo(LandingState to, const std::string& reason) {
  const LandingState from = state_;
  record_.push_back({false, log_.size()});
  log_.push_back({sit_.now_s, from, to, reason});
  state_ = to;
  state_since_s_ = sit_.now_s;
  sit_.time_in_state_s = 0.0;
  reason_ = reason;
  confirm_waiting_ = false;
  // Entry actions. Into a state that does not descend, the height setpoint starts no lower than
  // the vehicle: a setpoint that led a descent must not keep it going.
  if (to == LandingState::kHolding || to == LandingState::kAscending ||
      to == LandingState::kInspection) {
    sp_z_ = std::max(sp_z_, vehicle_z_m_);
  }
  planner_.reset(to == LandingState::kLanding &&
                     config_.landing.touchdown_timing == TouchdownTiming::kCalmWindow,
                 sit_.now_s);
  switch (to) {
    case LandingState::kHolding: {
      const StateMachineParams& p = config_.landing;
      hold_altitude_m_ =
          std::clamp(sit_.altitude_m, p.min_tracking_altitude_m, p.max_tracking_altitude_m);
      if (backoff_pending_) {  // not back at the minimum before the back-off was flown
        hold_altitude_m_ = std::max(
            hold_altitude_m_,
            std::min(p.min_tracking_altitude_m + p.abort_backoff_m, p.max_tracking_altitude_m));
      }
      if (from == LandingState::kInitialization || from == LandingState::kInspection ||
          from == LandingState::kAscending) {
        tracking_fresh_ = true;
      }
      break;
    }
    case LandingState::kDescending:
      backoff_pending_ = false;
      break;
    case LandingState::kCompensation:
      backoff_pending_ = false;
      if (from != LandingState::kLanding) {  // back from landing (reacquire_climb): same attempt
        attempt_since_s_ = sit_.now_s;
        sit_.attempt_s = 0.0;
        misaligned_ = over_exit_ = false;
      }
      vz_cmd_mps_ = vehicle_vz_mps_;  // v*_z starts from the vehicle's own vertical speed...
      sp_z_ = vehicle_z_m_;           // ...and the integrated setpoint from its height
      break;
    case LandingState::kInspection: {
      Eigen::Vector2d centre = approximatePad().value_or(init_xy_w_);
      if (searchPredicted(config_.pad_motion)) centre = searchCentre(sit_.now_s).value_or(centre);
      const Eigen::Vector2d d = sp_xy_ - centre;
      inspection_.reset(d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : 0.0);
      break;
    }
    default:
      break;
  }
}

void LandingStateMachine::note(double stamp_s, const std::string& text) {
  record_.push_back({true, events_.size()});
  events_.push_back({stamp_s, state_, text});
}

void LandingStateMachine::abort(LandingState to, const std::string& reason) {
  ++aborts_;
  backoff_pending_ = true;
  const StateMachineParams& p = config_.landing;
  if (aborts_ >= p.max_aborts) {
    gave_up_ = true;
    switchTo(LandingState::kHolding, "abort " + std::to_string(aborts_) + ": " + reason +
                                         "; gave up after " + std::to_string(aborts_) +
                                         " aborts, holding at the safe altitude");
    hold_altitude_m_ = p.max_tracking_altitude_m;
    return;
  }
  switchTo(to, "abort " + std::to_string(aborts_) + ": " + reason);
  if (to == LandingState::kHolding) {
    hold_altitude_m_ =
        std::min(p.min_tracking_altitude_m + p.abort_backoff_m, p.max_tracking_altitude_m);
  }
}

void LandingStateMachine::situate(const GuidanceInput& in) {
  const DeckState& d = deck_.update(in.stamp_s, in.vehicle, in.pad, in.range);
  height_.update(in.stamp_s, in.vehicle, in.pad, in.pad_camera, in.bMc, d.range_ok, d.rel_height_m);
  Situation s;
  s.now_s = in.stamp_s;
  s.pad_age_s = d.pad_age_s;
  s.pad_xy_std_m = d.pad_xy_std_m;
  s.pad_seen = d.pad_seen;
  s.pad_recent = d.pad_recent;
  // The vehicle's side of eq. (3): the position estimate.
  error_vehicle_xy_w_ = in.vehicle.position_w.head<2>();
  // eq. (3), against where the pad is now (pad_motion: the track's prediction).
  if (s.pad_recent) s.horizontal_error_m = d.pad_xy_w - error_vehicle_xy_w_;
  s.deck_roll_rad = d.roll_rad;  // NaN when the pad is not recent: unknown, never level
  s.deck_pitch_rad = d.pitch_rad;
  s.altitude_m = in.vehicle.position_w.z() - d.height_w_m;
  vehicle_z_m_ = in.vehicle.position_w.z();
  vehicle_vz_mps_ = in.vehicle.velocity_w.z();
  s.range_ok = d.range_ok;
  s.rel_height_m = d.rel_height_m;
  s.rel_height_at_reading_m = d.rel_height_at_reading_m;
  s.rel_velocity_mps = d.rel_velocity_mps;
  s.rel_velocity_stamp_s = d.rel_velocity_stamp_s;
  s.deck_velocity_w_mps = d.range_deck_velocity_w_mps;
  s.range_lost_s = d.range_lost_s;
  s.time_in_state_s = in.stamp_s - state_since_s_;
  s.hold_altitude_m = hold_altitude_m_;
  s.attempt_s = in.stamp_s - attempt_since_s_;
  const Eigen::Vector2d target = approximatePad().value_or(init_xy_w_);
  s.distance_to_target_m = (target - in.vehicle.position_w.head<2>()).norm();
  sit_ = s;
}

bool LandingStateMachine::holdRange(std::string* why_not) {
  const DeckState& d = deck_.state();
  if (!d.hold_ok) {
    *why_not = d.hold_why_not;
    return false;
  }
  sit_.rel_height_m = d.held_height_m;
  sit_.rel_velocity_mps = d.held_velocity_mps;
  sit_.rel_velocity_stamp_s = sit_.now_s;
  sit_.deck_velocity_w_mps = d.held_deck_velocity_w_mps;
  sit_.rel_height_at_reading_m = std::numeric_limits<double>::quiet_NaN();
  sit_.range_held = true;
  return true;
}

// --- one function per state --------------------------------------------------------------------

void LandingStateMachine::runInitialization(const GuidanceInput&) {
  const StateMachineParams& p = config_.landing;
  if (tr::padSeen(sit_, p)) return switchTo(LandingState::kHolding, "pad seen");
  if (tr::reachedInitialPoint(sit_, p)) {
    return switchTo(LandingState::kInspection,
                    "at the maximum tracking altitude above the approximate pad, pad not seen");
  }
  const std::optional<Eigen::Vector2d>& approx = approximatePad();
  const Eigen::Vector2d target = approx.value_or(init_xy_w_);
  const double max_step = p.transit_speed_mps * dt_s_;
  // A vessel under way moves the approximate pad: estimate its velocity from the updates of the
  // announced position (low-pass, so that one noisy fix does not throw the setpoint), carry the
  // setpoint along with it, and close the distance at transit_speed_mps relative to it. Without
  // this a vessel as fast as transit_speed_mps is never caught up with. A fix implying more than
  // kMaxVesselSpeed is a jump (a new source, a correction), not a speed; and a position that stops
  // changing for kUpdateTimeout_s stands still.
  constexpr double kGain = 0.2;             // per update: about 1 s of a vessel GPS at 5 Hz
  constexpr double kMaxVesselSpeed = 10.0;  // m/s
  constexpr double kUpdateTimeout_s = 2.0;
  if (approx) {
    if (!init_prev_target_xy_w_) {
      init_prev_target_xy_w_ = approx;
      init_prev_target_t_s_ = sit_.now_s;
    } else if ((*approx - *init_prev_target_xy_w_).squaredNorm() > 0 &&
               sit_.now_s > init_prev_target_t_s_) {
      const Eigen::Vector2d v =
          (*approx - *init_prev_target_xy_w_) / (sit_.now_s - init_prev_target_t_s_);
      if (v.norm() <= kMaxVesselSpeed) init_target_vel_w_ += kGain * (v - init_target_vel_w_);
      init_prev_target_xy_w_ = approx;
      init_prev_target_t_s_ = sit_.now_s;
    }
    if (sit_.now_s - init_prev_target_t_s_ > kUpdateTimeout_s) init_target_vel_w_.setZero();
    sp_xy_ += init_target_vel_w_ * dt_s_;
    // pad_motion: that velocity fed forward too, so that the vehicle is not left a standing
    // v / k behind the moving setpoint (and within position_tolerance_m of it).
    if (config_.pad_motion.enabled) setHorizontalFf(init_target_vel_w_);
  }
  Eigen::Vector2d d = target - sp_xy_;
  if (d.norm() > max_step) d *= max_step / d.norm();
  sp_xy_ += d;
  rampZ(deckZ() + p.max_tracking_altitude_m);
}

void LandingStateMachine::runInspection(const GuidanceInput&) {
  const StateMachineParams& p = config_.landing;
  if (tr::padSeen(sit_, p)) return switchTo(LandingState::kHolding, "pad seen");
  Eigen::Vector2d centre = approximatePad().value_or(init_xy_w_);
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  if (searchPredicted(config_.pad_motion)) {  // where the pad is now, not where it was last seen
    if (const auto c = searchCentre(sit_.now_s, &v)) centre = *c;
    setHorizontalFf(v);
  }
  sp_xy_ = centre + inspection_.step(dt_s_);
  rampZ(deckZ() + p.max_tracking_altitude_m);
}

void LandingStateMachine::runHolding(const GuidanceInput& in) {
  const StateMachineParams& p = config_.landing;
  sit_.hold_altitude_m = hold_altitude_m_;
  if (tr::padLost(sit_, p)) return switchTo(LandingState::kAscending, "pad lost");
  if (tr::holdingToDescending(sit_, p)) {
    return switchTo(LandingState::kDescending, "aligned above the minimum tracking altitude");
  }
  if (tr::holdingToCompensation(sit_, p)) {
    return switchTo(LandingState::kCompensation,
                    "aligned at the minimum tracking altitude with a usable range");
  }
  track(in);
  rampZ(deckZ() + hold_altitude_m_);
}

void LandingStateMachine::runDescending(const GuidanceInput& in) {
  const StateMachineParams& p = config_.landing;
  if (tr::padLost(sit_, p)) return switchTo(LandingState::kAscending, "pad lost");
  if (tr::misaligned(sit_, p)) {
    return switchTo(LandingState::kHolding,
                    "misaligned: horizontal error " + fmt(sit_.horizontal_error_m.norm()) + " m");
  }
  if (tr::atMinTrackingAltitude(sit_, p)) {
    switchTo(LandingState::kHolding, "reached the minimum tracking altitude");
    hold_altitude_m_ = p.min_tracking_altitude_m;
    return;
  }
  track(in);
  rampZ(deckZ() + p.min_tracking_altitude_m);
}

void LandingStateMachine::runAscending(const GuidanceInput&) {
  const StateMachineParams& p = config_.landing;
  if (tr::padSeen(sit_, p)) return switchTo(LandingState::kHolding, "pad seen again");
  if (tr::ascendTimedOut(sit_, p)) {
    hand_back_ = HandBack::kPadLost;
    return switchTo(LandingState::kInspection,
                    "pad still lost after " + fmt(p.ascend_timeout_s) + " s");
  }
  // pad_motion (search: predicted): over where the pad is predicted to be now; otherwise xy held
  // (the paper's).
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  if (searchPredicted(config_.pad_motion)) {
    if (const auto c = searchCentre(sit_.now_s, &v)) {
      sp_xy_ = *c;
      setHorizontalFf(v);
    }
  }
  rampZ(deckZ() + p.max_tracking_altitude_m);
}

void LandingStateMachine::runCompensation(const GuidanceInput& in) {
  const StateMachineParams& p = config_.landing;
  // The pad unseen: within compensation_pad_timeout_s the vehicle holds its height above the deck
  // over the pad's last or predicted position (an occlusion need not cost an attempt); beyond it,
  // or predicted too far off, the paper's abort.
  const bool blind = tr::padLost(sit_, p);
  if (blind && !(sit_.pad_recent && sit_.pad_age_s <= p.compensation_pad_timeout_s)) {
    return abort(LandingState::kAscending, p.compensation_pad_timeout_s > p.pad_timeout_s
                                               ? "pad lost in compensation for over " +
                                                     fmt(p.compensation_pad_timeout_s) + " s"
                                               : std::string("pad lost in compensation"));
  }
  // Over align_exit_m (blind: the pad's last or predicted position): the paper's abort, or with
  // misalign_timeout_s (a gust's excursion) no descent until the error is back within
  // align_enter_m, and the abort only once it has stayed over align_exit_m that long. Blind, the
  // pad is looked for upward (reacquire_climb); seen, the height above the deck is held (below).
  const double err_m = sit_.horizontal_error_m.norm();
  if (err_m > p.align_exit_m) {
    if (!over_exit_) {
      over_exit_ = true;
      misaligned_since_s_ = sit_.now_s;
    }
    misaligned_ = true;
    if (sit_.now_s - misaligned_since_s_ >= p.misalign_timeout_s) {
      const std::string lasted =
          p.misalign_timeout_s > 0.0 ? " for over " + fmt(p.misalign_timeout_s) + " s" : "";
      if (blind) {
        return abort(LandingState::kAscending,
                     "pad lost in compensation, predicted " + fmt(err_m) + " m off" + lasted);
      }
      return abort(LandingState::kHolding, "misaligned in compensation" + lasted +
                                               ": horizontal error " + fmt(err_m) + " m");
    }
  } else {
    over_exit_ = false;
    if (misaligned_ && tr::aligned(sit_, p)) misaligned_ = false;
  }
  std::string why_not;
  if (!tr::rangeUsable(sit_, p) && !holdRange(&why_not)) {
    return abort(LandingState::kHolding, rangeLostReason("compensation", why_not));
  }
  if (tr::attemptTimedOut(sit_, p)) {
    return abort(LandingState::kHolding,
                 "no landing within " + fmt(p.max_attempt_s) + " s in compensation");
  }
  // height_check: a range the camera and the odometry do not vouch for neither lands nor descends.
  bool noted = false;
  const bool height_ok = heightAgrees("no descent, no landing", &noted);
  if (noted) return;  // the state runs again after the event
  if (height_ok && tr::compensationToLanding(sit_, p)) {
    return switchTo(LandingState::kLanding, "close to the deck, deck level, aligned");
  }
  track(in);
  // Close to the deck but not allowed to land (deck tilted, not aligned): wait at landing_height_m.
  // Blind, or the range held (range_timeout_s): no lower than now; blind with reacquire_climb,
  // back up towards the minimum tracking altitude, where the camera sees the pad again. After such
  // a climb the descent resumes once the pad has been seen again for pad_timeout_s: eq. (5) with
  // the climb's upward relative velocity would otherwise command a fast descent close to the deck
  // (Kp (v_desc - v_rel)), into a hard contact.
  if (blind && p.reacquire_climb) last_blind_climb_s_ = sit_.now_s;
  const bool settled = sit_.now_s - last_blind_climb_s_ >= p.pad_timeout_s;
  compensate(in,
             height_ok && !blind && settled && !misaligned_ && !sit_.range_held &&
                 sit_.rel_height_m > p.landing_height_m,
             false, blind && p.reacquire_climb ? p.min_tracking_altitude_m : -1.0);
}

void LandingStateMachine::runLanding(const GuidanceInput& in) {
  const StateMachineParams& p = config_.landing;
  // height_check: no motor cut and no final descent on a range not vouched for; the other exits
  // (the pad lost, misaligned, the range lost, the attempt's time) still apply.
  bool noted = false;
  const bool height_ok = heightAgrees("no motor cut, no descent", &noted);
  if (noted) return;  // the state runs again after the event
  const tr::TouchdownCheck check = tr::touchdownCheck(sit_, p);
  const bool multi_sensor =
      p.touchdown_confirmation == TouchdownConfirmation::kMultiSensor ||
      (p.touchdown_confirmation == TouchdownConfirmation::kAuto && in.touchdown.wired);
  if (!height_ok) {
    confirm_waiting_ = false;
  } else if (multi_sensor) {
    if (confirmTouchdown(in, check)) return;
  } else if (check.below_cut_height) {
    if (check.all()) {
      landed_ = true;
      motor_cut_ = true;
      reason_ = "motor cut: relative height " + fmt(sit_.rel_height_m) + " m, error " +
                fmt(sit_.horizontal_error_m.norm()) + " m, relative speed " +
                fmt(sit_.rel_velocity_mps) + " m/s, pad seen " + fmt(sit_.pad_age_s) +
                " s before (1-sigma " + fmt(sit_.pad_xy_std_m) + " m)";
      note(sit_.now_s, reason_);
      return;
    }
    return abort(LandingState::kHolding, "touchdown refused: " + check.failed());
  }
  if (!tr::padRecent(sit_, p)) {
    return abort(LandingState::kAscending,
                 "pad lost in landing for over " + fmt(p.landing_pad_timeout_s) + " s");
  }
  if (sit_.horizontal_error_m.norm() > p.align_exit_m) {
    if (p.misalign_timeout_s > 0.0) {  // not an abort: compensation holds until realigned
      misaligned_ = over_exit_ = true;
      misaligned_since_s_ = sit_.now_s;
      return switchTo(LandingState::kCompensation,
                      "misaligned in landing (" + fmt(sit_.horizontal_error_m.norm()) +
                          " m): back to compensation until aligned again");
    }
    return abort(LandingState::kHolding, "misaligned in landing: horizontal error " +
                                             fmt(sit_.horizontal_error_m.norm()) + " m");
  }
  if (p.reacquire_climb && tr::padLost(sit_, p) &&
      sit_.horizontal_error_m.norm() > p.touchdown_align_m) {
    return switchTo(LandingState::kCompensation, "pad unseen and not aligned for touchdown (" +
                                                     fmt(sit_.horizontal_error_m.norm()) +
                                                     " m): climbing to see it again");
  }
  // Above the cut height (below it, or in contact, the touchdown was judged above), blind for
  // over touchdown_pad_age_s: no further descent; the climb to see the pad again.
  const bool fresh = tr::padFreshForTouchdown(sit_, p);
  if (p.reacquire_climb && !fresh) {
    return switchTo(LandingState::kCompensation,
                    "pad unseen for " + fmt(sit_.pad_age_s) + " s, over touchdown_pad_age_s (" +
                        fmt(p.touchdown_pad_age_s) + " s): climbing to see it again");
  }
  std::string why_not;
  if (!tr::rangeUsable(sit_, p) && !holdRange(&why_not)) {
    hand_back_ = HandBack::kRangeLost;
    return abort(LandingState::kHolding, rangeLostReason("landing", why_not));
  }
  if (tr::attemptTimedOut(sit_, p)) {
    return abort(LandingState::kHolding, "no landing within " + fmt(p.max_attempt_s) + " s");
  }
  track(in);
  // Above the cut height the final descent goes on while the deck is level, the vehicle aligned
  // for touchdown and the pad seen within touchdown_pad_age_s; otherwise it waits (back at
  // landing_height_m) for them. With the calm
  // window it also waits for the planned moment; an interrupted final approach plans again.
  // Aligned for touchdown means within touchdown_align_m (docs/guidance.md): lower
  // than landing_height_m with a larger error, a gust pushed the quad onto the deck's edge.
  // The range held (range_timeout_s): back up to landing_height_m, no descent until it is back.
  // A planned final approach (calm_window.level_at_touchdown) is judged on the deck's tilt at its
  // touchdown time, what it was planned for: on a steep, fast sea the deck is level for less than
  // the approach takes. The cut below still needs the deck seen level.
  const bool level = tr::deckLevel(sit_, p) || planner_.levelAtTouchdown(deck_.state(), sit_.now_s);
  const bool may = height_ok && fresh && level &&
                   sit_.horizontal_error_m.norm() <= p.touchdown_align_m && !sit_.range_held;
  if (!planner_.plan().active) return compensate(in, may);
  const CalmWindowDecision d = planner_.decide(sit_.now_s, deck_.state(), sit_.rel_height_m, may);
  for (const CalmWindowEvent& e : planner_.takeEvents()) note(e.stamp_s, e.text);
  compensate(in, d.go, d.final_approach);
}

void LandingStateMachine::runGaveUp(const GuidanceInput&) {
  rampZ(deckZ() + config_.landing.max_tracking_altitude_m);  // xy held where it gave up
}

GuidanceOutput LandingStateMachine::step(const GuidanceInput& in) {
  if (!started_) throw std::logic_error("LandingStateMachine::step before start()");
  GuidanceOutput out;
  const bool vehicle_ok = std::isfinite(in.stamp_s) && finite(in.vehicle.position_w) &&
                          finite(in.vehicle.velocity_w) && in.vehicle.q_wb.coeffs().allFinite() &&
                          in.vehicle.q_wb.norm() > 0.5 && in.stamp_s >= last_stamp_s_ &&
                          std::isfinite(in.vehicle.stamp_s) &&
                          in.stamp_s - in.vehicle.stamp_s <= config_.landing.control_period_max_s;
  if (vehicle_ok && !landed_) {
    dt_s_ = in.stamp_s - last_stamp_s_;
    if (dt_s_ > config_.landing.control_period_max_s) {
      dt_s_ = 0.0;  // a gap: do not integrate over it
      tracking_fresh_ = true;
    }
    last_stamp_s_ = in.stamp_s;
    ff_xy_w_.setZero();  // set again by the states that track or search this step
    const LandingState before = state_;
    situate(in);
    if (resume_reason_) {
      resumeSafely(*resume_reason_);
      resume_reason_.reset();
    }
    if (gave_up_) {
      runGaveUp(in);
    } else {
      for (int i = 0; i < 4; ++i) {
        const LandingState s = state_;
        // Events count as well as transitions: the state runs again after an event too (e.g. the
        // final approach's start), a repetition kept so that flights stay unchanged.
        const std::size_t n = log_.size() + events_.size();
        switch (s) {
          case LandingState::kInitialization:
            runInitialization(in);
            break;
          case LandingState::kInspection:
            runInspection(in);
            break;
          case LandingState::kHolding:
            runHolding(in);
            break;
          case LandingState::kDescending:
            runDescending(in);
            break;
          case LandingState::kAscending:
            runAscending(in);
            break;
          case LandingState::kCompensation:
            runCompensation(in);
            break;
          case LandingState::kLanding:
            runLanding(in);
            break;
        }
        if (log_.size() + events_.size() == n || landed_ || gave_up_) break;  // setpoint is set
      }
      if (gave_up_) runGaveUp(in);
    }
    time_in_[static_cast<std::size_t>(before)] += dt_s_;
    // gust_ff: observed from the first step after initialization's transit, over the pad.
    if (config_.gust_ff.enabled && state_ != LandingState::kInitialization) {
      gust_.update(in.vehicle.stamp_s, in.vehicle.position_w, in.vehicle.velocity_w,
                   in.vehicle.q_wb);
    } else {
      gust_.reset();
    }
  } else if (vehicle_ok && landed_) {
    last_stamp_s_ = in.stamp_s;
  }
  out.input_ok = vehicle_ok;
  out.setpoint.stamp_s = in.stamp_s;
  out.setpoint.position_w = Eigen::Vector3d(sp_xy_.x(), sp_xy_.y(), sp_z_);
  // gust_ff: the offset goes into the setpoint only, never into the laws' own state.
  if (!motor_cut_) out.setpoint.position_w.head<2>() += gust_.offset_w();
  out.setpoint.yaw_rad = sp_yaw_;
  // The vertical feed-forward (rampZ, compensate) plus the horizontal one of pad_motion.
  const Eigen::Vector3d ff = ff_w_ + Eigen::Vector3d(ff_xy_w_.x(), ff_xy_w_.y(), 0.0);
  out.setpoint.has_velocity_ff = (has_ff_ || !ff_xy_w_.isZero()) && !motor_cut_;
  out.setpoint.velocity_ff_w = motor_cut_ ? Eigen::Vector3d::Zero() : ff;
  out.setpoint.motor_cut = motor_cut_;
  out.state = state_;
  out.reason = reason_;
  out.since_s = std::max(0.0, last_stamp_s_ - state_since_s_);
  out.aborts = aborts_;
  out.gave_up = gave_up_;
  if (gave_up_ && !gave_up_reported_) {
    hand_back_ = HandBack::kGaveUp;
    gave_up_reported_ = true;
  }
  out.hand_back = hand_back_;
  hand_back_ = HandBack::kNone;
  out.landed = landed_;
  const HeightCheckVerdict& hv = height_.verdict();
  if (hv.judged && !hv.consistent) out.height_veto = hv.why;
  return out;
}

}  // namespace deckland
