#include "deckland/guidance/state_machine.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace deckland {

namespace {
constexpr std::array<LandingState, kLandingStateCount> kAllStates = {
    LandingState::kInitialization, LandingState::kInspection, LandingState::kHolding,
    LandingState::kDescending,     LandingState::kAscending,  LandingState::kCompensation,
    LandingState::kLanding};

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

// Pad observations paired with a usable range before the rangefinder's mounting offset to the pad
// counts as learned (the heave then comes from the range, and a lost range can be held).
constexpr int kMinOffsetPairs = 10;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

// How long the calm window waits for a window: max_wait_confident_s while the heave is predicted
// with confidence (when it is the longer), max_wait_s otherwise, s.
double calmWindowWait(const CalmWindowParams& cw, bool heave_confident) {
  return cw.max_wait_confident_s > cw.max_wait_s && heave_confident ? cw.max_wait_confident_s
                                                                    : cw.max_wait_s;
}

// The abort's reason for a range unusable in `phase` and not held (holdRange()'s why_not).
std::string rangeLostReason(const char* phase, const std::string& why_not) {
  return std::string("range stale or invalid in ") + phase + (why_not.empty() ? "" : " " + why_not);
}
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
// Roll and pitch within the landing's limits (NaN: unknown, never within).
bool withinDeckLimits(double roll_rad, double pitch_rad, const StateMachineParams& p) {
  return std::abs(roll_rad) <= p.max_deck_roll_rad && std::abs(pitch_rad) <= p.max_deck_pitch_rad;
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
  // Touchdown is checked in landing, where the last observation counts (padRecent).
  c.pad_recent = s.pad_recent;
  c.pad_age_s = s.pad_age_s;
  c.aligned = s.pad_recent && s.horizontal_error_m.norm() <= p.touchdown_align_m;
  c.deck_level = s.pad_recent && deckLevel(s, p);
  c.slow = rangeUsable(s, p) && std::abs(s.rel_velocity_mps) <= p.max_touchdown_speed_mps;
  return c;
}

}  // namespace transitions

// --- the machine -------------------------------------------------------------------------------
namespace tr = transitions;

LandingStateMachine::LandingStateMachine(const LandingConfig& config)
    : config_(config),
      pi_(config.horizontal),
      gust_(config.gust_ff),
      pbvs_(config.pbvs),
      inspection_(config.inspection),
      predictor_(config.deck_predictor),
      motion_(config.pad_motion) {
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
  landed_ = false;
  motor_cut_ = false;
  log_.clear();
  time_in_.fill(0.0);
  if (approx_pad_xy_w && approx_pad_xy_w->allFinite()) approx_pad_xy_w_ = approx_pad_xy_w;
  init_xy_w_ = vehicle.position_w.head<2>();
  init_prev_target_xy_w_.reset();
  init_prev_target_t_s_ = 0.0;
  init_target_vel_w_.setZero();
  deck_z_w_ = config_.landing.approx_deck_height_m;
  deck_seen_ = false;
  last_pad_stamp_s_ = -1e300;
  error_vehicle_xy_w_ = vehicle.position_w.head<2>();
  sp_xy_ = vehicle.position_w.head<2>();
  sp_z_ = vehicle.position_w.z();
  sp_yaw_ = yawOf(vehicle.q_wb);
  ff_w_.setZero();
  has_ff_ = false;
  tracking_fresh_ = true;
  predictor_.reset();
  plan_ = CalmWindowPlan{};
  heave_offset_m_ = 0.0;
  heave_offset_n_ = 0;
  vehicle_history_ = StateHistory(1.0);
  last_range_ok_s_ = -1e300;
  last_blind_climb_s_ = -1e300;
  steady_since_s_ = std::numeric_limits<double>::quiet_NaN();
  lift_off_s_ = -1e300;
  range_low_ = false;
  misaligned_ = over_exit_ = false;
  backoff_pending_ = false;
  motion_.reset();
  gust_.reset();
  ff_xy_w_.setZero();
  approx_stamp_s_ = stamp_s;
  if (approx_pad_xy_w_) motion_.addApproximate(stamp_s, *approx_pad_xy_w_);
  reason_ =
      approx_pad_xy_w_ ? "start above the approximate pad position" : "start where the quad is";
  log_.push_back({stamp_s, state_, state_, reason_});
}

void LandingStateMachine::setApproximatePad(const Eigen::Vector2d& xy_w) {
  if (!xy_w.allFinite()) return;
  approx_pad_xy_w_ = xy_w;
  approx_stamp_s_ = last_stamp_s_;
  if (started_) motion_.addApproximate(last_stamp_s_, xy_w);
}

std::optional<PadMotionPrediction> LandingStateMachine::trackedPad(double stamp_s) const {
  const PadMotionConfig& m = config_.pad_motion;
  if (!m.enabled || !motion_.padTracked()) return std::nullopt;
  const PadMotionPrediction p = motion_.predict(stamp_s);
  if (!p.valid || !p.position_w.allFinite() || p.position_std_m() > m.max_track_std_m) {
    return std::nullopt;
  }
  return p;
}

std::optional<Eigen::Vector2d> LandingStateMachine::searchCentre(double stamp_s,
                                                                 Eigen::Vector2d* velocity_w) const {
  if (velocity_w) velocity_w->setZero();
  if (const auto p = trackedPad(stamp_s)) {
    if (velocity_w) *velocity_w = p->velocity_w;
    return p->position_w;
  }
  if (!approx_pad_xy_w_) return std::nullopt;
  // The approximate pad moved along with its velocity (from the GPS track) since its last fix.
  const PadMotionPrediction g = motion_.predictApproximate(stamp_s);
  if (!config_.pad_motion.enabled || !g.valid || !g.velocity_w.allFinite()) return approx_pad_xy_w_;
  if (velocity_w) *velocity_w = g.velocity_w;
  return *approx_pad_xy_w_ + g.velocity_w * std::max(0.0, stamp_s - approx_stamp_s_);
}

void LandingStateMachine::setHorizontalFf(const Eigen::Vector2d& v_w) {
  Eigen::Vector2d v = v_w.allFinite() ? v_w : Eigen::Vector2d::Zero();
  const double n = v.norm();
  if (n > config_.pad_motion.max_ff_speed_mps) v *= config_.pad_motion.max_ff_speed_mps / n;
  ff_xy_w_ = v;
}

void LandingStateMachine::switchTo(LandingState to, const std::string& reason) {
  const LandingState from = state_;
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
  plan_ = CalmWindowPlan{};
  plan_.active = to == LandingState::kLanding &&
                 config_.landing.touchdown_timing == TouchdownTiming::kCalmWindow;
  plan_.since_s = sit_.now_s;
  switch (to) {
    case LandingState::kHolding: {
      const StateMachineParams& p = config_.landing;
      hold_altitude_m_ =
          std::clamp(sit_.altitude_m, p.min_tracking_altitude_m, p.max_tracking_altitude_m);
      if (backoff_pending_) {  // not back at the minimum before the back-off was flown
        hold_altitude_m_ = std::max(hold_altitude_m_, std::min(p.min_tracking_altitude_m + p.abort_backoff_m,
                                                               p.max_tracking_altitude_m));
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
      Eigen::Vector2d centre = approx_pad_xy_w_.value_or(init_xy_w_);
      if (searchPredicted(config_.pad_motion)) centre = searchCentre(sit_.now_s).value_or(centre);
      const Eigen::Vector2d d = sp_xy_ - centre;
      inspection_.reset(d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : 0.0);
      break;
    }
    default:
      break;
  }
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
  const StateMachineParams& p = config_.landing;
  Situation s;
  s.now_s = in.stamp_s;
  const PadObservation& pad = in.pad;
  s.pad_age_s = in.stamp_s - pad.stamp_s;
  s.pad_seen = pad.valid && std::isfinite(pad.stamp_s) && finite(pad.position_w) &&
               std::isfinite(pad.deck_roll_rad) && std::isfinite(pad.deck_pitch_rad) &&
               s.pad_age_s >= -1e-3 && s.pad_age_s <= p.pad_timeout_s;
  s.pad_recent = pad.valid && std::isfinite(pad.stamp_s) && finite(pad.position_w) &&
                 std::isfinite(pad.deck_roll_rad) && std::isfinite(pad.deck_pitch_rad) &&
                 s.pad_age_s >= -1e-3 && s.pad_age_s <= p.landing_pad_timeout_s;
  const bool new_pad = s.pad_seen && pad.stamp_s != last_pad_stamp_s_;
  if (new_pad) {
    motion_.addPad(pad.stamp_s, pad.position_w.head<2>(), pad.position_std_m, pad.yaw_rad);
    if (!deck_seen_) {
      deck_z_w_ = pad.position_w.z();
      deck_seen_ = true;
    } else {
      const double dt = std::max(0.0, pad.stamp_s - last_pad_stamp_s_);
      const double a = 1.0 - std::exp(-dt / p.deck_height_tau_s);
      deck_z_w_ += a * (pad.position_w.z() - deck_z_w_);
    }
    last_pad_stamp_s_ = pad.stamp_s;
  }
  // The vehicle's side of eq. (3): the position estimate.
  error_vehicle_xy_w_ = in.vehicle.position_w.head<2>();
  if (s.pad_recent) {  // (pad_seen implies pad_recent)
    s.horizontal_error_m = pad.position_w.head<2>() - error_vehicle_xy_w_;  // eq. (3)
    // pad_motion: eq. (3) against where the pad is now (the observation was captured earlier,
    // and in landing it may be seconds old while the vessel moves on).
    if (const auto now = trackedPad(in.stamp_s)) {
      s.horizontal_error_m = now->position_w - error_vehicle_xy_w_;
    }
    s.deck_roll_rad = pad.deck_roll_rad;
    s.deck_pitch_rad = pad.deck_pitch_rad;
  } else {
    s.deck_roll_rad = std::numeric_limits<double>::quiet_NaN();  // unknown: never level
    s.deck_pitch_rad = std::numeric_limits<double>::quiet_NaN();
  }
  s.altitude_m = in.vehicle.position_w.z() - deck_z_w_;
  vehicle_z_m_ = in.vehicle.position_w.z();
  vehicle_vz_mps_ = in.vehicle.velocity_w.z();
  vehicle_history_.add(in.vehicle);
  const RangeEstimate& r = in.range;
  const double range_age = in.stamp_s - r.stamp_s;
  s.range_ok = r.valid && !r.stale && std::isfinite(r.height_m) && std::isfinite(r.velocity_mps) &&
               range_age >= -1e-3 && range_age <= config_.range_filter.stale_timeout_s;
  s.rel_height_m = r.height_m;
  s.rel_height_at_reading_m = r.reading_height_m;
  s.rel_velocity_mps = r.velocity_mps;
  s.rel_velocity_stamp_s = std::isfinite(r.velocity_stamp_s) ? r.velocity_stamp_s : r.stamp_s;
  if (s.range_ok) last_range_ok_s_ = in.stamp_s;
  s.range_lost_s = std::max(0.0, in.stamp_s - last_range_ok_s_);
  if (s.range_ok) {
    const bool low = s.rel_height_m <= config_.touchdown.range_agree_m;
    if (range_low_ && !low) lift_off_s_ = in.stamp_s;
    range_low_ = low;
  }
  s.time_in_state_s = in.stamp_s - state_since_s_;
  s.hold_altitude_m = hold_altitude_m_;
  s.attempt_s = in.stamp_s - attempt_since_s_;
  const Eigen::Vector2d target = approx_pad_xy_w_.value_or(init_xy_w_);
  s.distance_to_target_m = (target - in.vehicle.position_w.head<2>()).norm();
  sit_ = s;
  feedPredictor(in, new_pad);
}

void LandingStateMachine::feedPredictor(const GuidanceInput& in, bool new_pad) {
  const StateMachineParams& p = config_.landing;
  const PadObservation& pad = in.pad;
  if (new_pad) predictor_.addTilt(pad.stamp_s, pad.deck_roll_rad, pad.deck_pitch_rad);
  // The range measures the deck only over the pad; there the deck height in the world is the
  // vehicle's height minus the relative height (eq. (2)), up to the rangefinder's mounting offset,
  // which is learned against the pad's height from vision. Elsewhere, or until the offset is
  // learned, the pad's height from vision feeds the heave.
  const bool over_pad = sit_.pad_recent && sit_.horizontal_error_m.norm() <= p.align_exit_m;
  const bool range_heave = sit_.range_ok && over_pad;
  const double z_range = in.vehicle.position_w.z() - sit_.rel_height_m;
  if (range_heave && new_pad && std::isfinite(z_range)) {
    ++heave_offset_n_;
    const double a = std::max(1.0 / heave_offset_n_, 0.05);
    heave_offset_m_ += a * (pad.position_w.z() - z_range - heave_offset_m_);
  }
  if (range_heave && heave_offset_n_ >= kMinOffsetPairs) {
    predictor_.addHeave(in.stamp_s, z_range + heave_offset_m_);
  } else if (new_pad) {
    predictor_.addHeave(pad.stamp_s, pad.position_w.z());
  }
}

bool LandingStateMachine::holdRange(const GuidanceInput& in, std::string* why_not) {
  const StateMachineParams& p = config_.landing;
  if (p.range_timeout_s <= 0.0) return false;
  if (sit_.range_lost_s > p.range_timeout_s) {
    *why_not = "for over " + fmt(p.range_timeout_s) + " s";
    return false;
  }
  if (heave_offset_n_ < kMinOffsetPairs) {
    *why_not = "(not held: the rangefinder's offset to the pad not yet learned)";
    return false;
  }
  // The deck's height in the world (as the pad's height from vision): predicted by its heave
  // model when that is confident. Otherwise the pad's last observation (recent: the state's own
  // pad timeout) carried to now by the model's change since its capture; without a model, the pad
  // seen now (within pad_timeout_s) as it was at its capture.
  const DeckPrediction d = predictor_.predict(DeckAxis::kHeave, sit_.now_s);
  const double horizon_s = sit_.now_s - predictor_.channel(DeckAxis::kHeave).lastStamp();
  const bool model = d.valid && std::isfinite(d.value) && std::isfinite(d.rate);
  const DeckPrediction at_pad = predictor_.predict(DeckAxis::kHeave, in.pad.stamp_s);
  double deck_z = 0.0, deck_vz = 0.0;
  if (model && predictor_.confident(DeckAxis::kHeave, std::max(horizon_s, 0.5))) {
    deck_z = d.value;
    deck_vz = d.rate;
  } else if (model && sit_.pad_recent && at_pad.valid && std::isfinite(at_pad.value)) {
    deck_z = in.pad.position_w.z() + (d.value - at_pad.value);
    deck_vz = d.rate;
  } else if (sit_.pad_seen) {
    deck_z = in.pad.position_w.z();
  } else {
    *why_not = "(not held: neither a heave model nor the pad seen)";
    return false;
  }
  // eq. (2) in reverse: the range would read the vehicle's height above that deck, plus the
  // rangefinder's mounting offset learned against vision (feedPredictor).
  sit_.rel_height_m = vehicle_z_m_ - (deck_z - heave_offset_m_);
  sit_.rel_velocity_mps = vehicle_vz_mps_ - deck_vz;
  sit_.rel_velocity_stamp_s = sit_.now_s;
  sit_.rel_height_at_reading_m = std::numeric_limits<double>::quiet_NaN();
  sit_.range_held = true;
  return true;
}

bool LandingStateMachine::predictedLevel(double t_s) const {
  const DeckPrediction r = predictor_.predict(DeckAxis::kRoll, t_s);
  const DeckPrediction q = predictor_.predict(DeckAxis::kPitch, t_s);
  return r.valid && q.valid && tr::withinDeckLimits(r.value, q.value, config_.landing);
}

bool LandingStateMachine::calmWindowAllowsDescent() {
  CalmWindowPlan& w = plan_;
  if (!w.active || w.fallback || w.descending) return true;
  const CalmWindowParams& cw = config_.calm_window;
  const StateMachineParams& p = config_.landing;
  const double now = sit_.now_s;
  // max_wait_confident_s: a longer wait while the search runs on a heave predicted with
  // confidence (as of the last step's search); max_wait_s otherwise.
  const double wait_s = calmWindowWait(cw, w.heave_confident);
  if (now - w.since_s > wait_s && cw.best_window_after_wait && !w.relaxed) {
    w.relaxed = true;
    log_.push_back({now, state_, state_,
                    "calm window: none within " + fmt(wait_s) + " s (" + w.note +
                        "): the best reachable taken"});
  }
  // Relaxed, a time planned is waited for (until it is missed by more than refine_s), and an
  // interrupted final approach planned again for search_s; the fall-back comes when nothing was
  // admissible over the search_s after max_wait_s or after the interruption.
  const bool relaxed_plan_pending =
      w.relaxed && ((w.planned && now <= w.first_touchdown_s + cw.refine_s) ||
                    now <= w.replan_until_s);
  const double deadline_s = wait_s + (w.relaxed ? cw.search_s : 0.0);
  if (now - w.since_s > deadline_s && !relaxed_plan_pending) {
    w.fallback = true;
    w.note = "no calm window within " + fmt(wait_s) + " s (" + w.note + ")";
    log_.push_back({now, state_, state_, "calm window: fall-back (shaped): " + w.note});
    return true;
  }
  const double h_above_cut = std::max(0.0, sit_.rel_height_m - p.cut_height_m);
  const double t_desc = h_above_cut / cw.final_speed_mps;
  const double earliest = now + t_desc;
  if (w.planned && earliest > w.first_touchdown_s + cw.refine_s) w.planned = false;  // missed
  const double lo = w.planned ? std::max(earliest, w.first_touchdown_s - cw.refine_s) : earliest;
  const double hi = w.planned ? w.first_touchdown_s + cw.refine_s : earliest + cw.search_s;
  // The heave must be predicted with confidence over the final approach (to the earliest
  // touchdown): until it is, wait (the model learns meanwhile); roll and pitch enter the cost
  // only where they are predicted with confidence.
  auto confidentAt = [&](DeckAxis axis, double t) {
    return predictor_.confident(axis, std::max(t - predictor_.channel(axis).lastStamp(), 0.5));
  };
  if (!w.relaxed) w.heave_confident = confidentAt(DeckAxis::kHeave, earliest);
  if (!w.relaxed && !w.heave_confident) {
    w.planned = false;
    w.note = "waiting for the deck predictor (heave, " + fmt(earliest - now) + " s ahead)";
    if (now - w.since_s >= cw.confidence_wait_s) {  // shorter fall-back: no confidence soon
      w.fallback = true;
      w.note = "heave not predicted with confidence " + fmt(earliest - now) + " s ahead after " +
               fmt(cw.confidence_wait_s) + " s";
      log_.push_back({now, state_, state_, "calm window: fall-back (shaped): " + w.note});
      return true;
    }
    return false;
  }
  const bool use_tilt =
      cw.tilt_without_confidence ||
      (confidentAt(DeckAxis::kRoll, earliest) && confidentAt(DeckAxis::kPitch, earliest));
  // Where roll and pitch are predicted at the earliest touchdown, a later time whose tilt is not
  // predicted (a model whose horizon is shorter than the search) is no candidate: its J without
  // the tilt term would be lower than any with it.
  const bool tilt_predicted = use_tilt && predictor_.predict(DeckAxis::kRoll, earliest).valid &&
                              predictor_.predict(DeckAxis::kPitch, earliest).valid;
  double best_t = std::numeric_limits<double>::quiet_NaN();
  double best_j = std::numeric_limits<double>::infinity();
  for (double t = lo; t <= hi + 1e-9; t += cw.search_step_s) {
    const double j = windowCost(t, use_tilt, tilt_predicted);
    if (j < best_j) {
      best_j = j;
      best_t = t;
    }
  }
  if (!std::isfinite(best_t)) {  // nothing admissible in reach: wait, search again next step
    w.planned = false;
    return false;
  }
  if (!w.planned && !w.relaxed && best_j > cw.max_cost) {  // nothing quiet enough: search again
    w.note = "no window with J <= " + fmt(cw.max_cost) + " in reach (best " + fmt(best_j) + ")";
    return false;
  }
  if (!w.planned) {
    w.planned = true;
    w.first_touchdown_s = best_t;
    w.waiting_for_pad = false;
  }
  w.touchdown_s = best_t;
  w.cost = best_j;
  if (earliest >= best_t - 0.5 * cw.search_step_s) {
    if (cw.recheck_at_start && !w.relaxed && best_j > cw.max_cost) {
      // The predictions refreshed since the plan: no longer quiet enough. Search again.
      w.planned = false;
      w.note = "the window planned rose to J " + fmt(best_j) + " > " + fmt(cw.max_cost) +
               " before its final approach";
      return false;
    }
    if (cw.start_with_pad_seen && !sit_.pad_seen) {
      // Blind (the pad unseen for over pad_timeout_s): the error is the last observation's carried
      // by the state estimate, which drifts. Wait for the pad until t* is missed (refine_s).
      if (!w.waiting_for_pad) {
        w.waiting_for_pad = true;
        log_.push_back({now, state_, state_,
                        "calm window: the pad unseen for " + fmt(sit_.pad_age_s) +
                            " s at the final approach's start: waiting for it"});
      }
      return false;
    }
    w.waiting_for_pad = false;
    w.descending = true;
    w.logged_touchdown_s = best_t;
    w.use_tilt = use_tilt;
    w.need_tilt = tilt_predicted;
    log_.push_back({now, state_, state_,
                    "calm window: final approach for a touchdown at " + fmt(best_t) + " s (J " +
                        fmt(best_j) + (use_tilt ? ", heave and tilt" : ", heave only") + ")"});
    return true;
  }
  return false;
}

double LandingStateMachine::windowCost(double t_s, bool use_tilt, bool need_tilt) const {
  const CalmWindowParams& cw = config_.calm_window;
  const StateMachineParams& p = config_.landing;
  constexpr double kNone = std::numeric_limits<double>::infinity();
  const DeckPrediction z = predictor_.predict(DeckAxis::kHeave, t_s);
  const DeckPrediction r = predictor_.predict(DeckAxis::kRoll, t_s);
  const DeckPrediction q = predictor_.predict(DeckAxis::kPitch, t_s);
  if (!z.valid) return kNone;
  if (need_tilt && !(r.valid && q.valid)) return kNone;
  double j = std::pow(z.rate / cw.speed_scale_mps, 2);
  if (use_tilt && r.valid && q.valid) {
    if (!tr::withinDeckLimits(r.value, q.value, p)) return kNone;
    j += (r.value * r.value + q.value * q.value) / std::pow(cw.tilt_scale_rad, 2);
  }
  return j;
}

bool LandingStateMachine::approachBrokenOff() {
  const CalmWindowParams& cw = config_.calm_window;
  CalmWindowPlan& w = plan_;
  if (cw.approach_recheck_until_s <= 0.0 || !w.active || !w.descending || w.fallback || w.relaxed) {
    return false;
  }
  const double left_s = w.touchdown_s - sit_.now_s;
  if (left_s < cw.approach_recheck_until_s) return false;
  // The same terms as when it was planned, from the predictions refreshed since (a nearer
  // horizon: better predicted).
  const double j = windowCost(w.touchdown_s, w.use_tilt, w.need_tilt);
  if (j <= cw.approach_max_cost) return false;
  ++w.broken_off;
  w.descending = false;
  w.planned = false;
  w.note = "the final approach broken off";
  log_.push_back({sit_.now_s, state_, state_,
                  "calm window: final approach broken off " + fmt(left_s) + " s before its touchdown (J " +
                      (std::isfinite(j) ? fmt(j) : std::string("not admissible")) + " > " +
                      fmt(cw.approach_max_cost) + ")"});
  return true;
}

void LandingStateMachine::retimeApproach() {
  const CalmWindowParams& cw = config_.calm_window;
  const StateMachineParams& p = config_.landing;
  CalmWindowPlan& w = plan_;
  if (cw.approach_retime_until_s <= 0.0 || !w.active || !w.descending || w.fallback ||
      !cw.meet_at_planned_time) {
    return;
  }
  const double now = sit_.now_s;
  if (w.touchdown_s - now < cw.approach_retime_until_s) return;
  const double h = std::max(0.0, sit_.rel_height_m - p.cut_height_m);
  const double speed = cw.final_speed_mps;
  // The times the approach can meet from here: at its fastest and at its slowest speed.
  const double lo = std::max(now + h / (cw.max_meet_speed_ratio * speed),
                             now + cw.approach_retime_until_s);
  const double hi = now + h / (0.75 * speed);
  double best_t = w.touchdown_s;
  double best_j = windowCost(w.touchdown_s, w.use_tilt, w.need_tilt);
  // On a grid through t* (search_step_s), so that the candidates do not move with each step.
  const double step = cw.search_step_s;
  for (double k = std::ceil((lo - w.touchdown_s) / step - 1e-9);
       w.touchdown_s + k * step <= hi + 1e-9; k += 1.0) {
    if (k == 0.0) continue;
    const double t = w.touchdown_s + k * step;
    const double j = windowCost(t, w.use_tilt, w.need_tilt);
    if (j < best_j) {
      best_j = j;
      best_t = t;
    }
  }
  if (best_t == w.touchdown_s) return;
  ++w.retimed;
  w.touchdown_s = best_t;
  w.cost = best_j;
  if (std::abs(best_t - w.logged_touchdown_s) >= cw.search_step_s) {
    w.logged_touchdown_s = best_t;
    log_.push_back({now, state_, state_,
                    "calm window: final approach retimed for a touchdown at " + fmt(best_t) +
                        " s (J " + fmt(best_j) + ")"});
  }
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
      sit_.pad_recent ? trackedPad(in.stamp_s) : std::nullopt;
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

// --- one function per state --------------------------------------------------------------------

void LandingStateMachine::runInitialization(const GuidanceInput&) {
  const StateMachineParams& p = config_.landing;
  if (tr::padSeen(sit_, p)) return switchTo(LandingState::kHolding, "pad seen");
  if (tr::reachedInitialPoint(sit_, p)) {
    return switchTo(LandingState::kInspection,
                    "at the maximum tracking altitude above the approximate pad, pad not seen");
  }
  const Eigen::Vector2d target = approx_pad_xy_w_.value_or(init_xy_w_);
  const double max_step = p.transit_speed_mps * dt_s_;
  // A vessel under way moves the approximate pad: estimate its velocity from the updates of the
  // announced position (low-pass, so that one noisy fix does not throw the setpoint), carry the
  // setpoint along with it, and close the distance at transit_speed_mps relative to it. Without
  // this a vessel as fast as transit_speed_mps is never caught up with. A fix implying more than
  // kMaxVesselSpeed is a jump (a new source, a correction), not a speed; and a position that stops
  // changing for kUpdateTimeout_s stands still.
  constexpr double kGain = 0.2;            // per update: about 1 s of a vessel GPS at 5 Hz
  constexpr double kMaxVesselSpeed = 10.0;  // m/s
  constexpr double kUpdateTimeout_s = 2.0;
  if (approx_pad_xy_w_) {
    if (!init_prev_target_xy_w_) {
      init_prev_target_xy_w_ = approx_pad_xy_w_;
      init_prev_target_t_s_ = sit_.now_s;
    } else if ((*approx_pad_xy_w_ - *init_prev_target_xy_w_).squaredNorm() > 0 &&
               sit_.now_s > init_prev_target_t_s_) {
      const Eigen::Vector2d v = (*approx_pad_xy_w_ - *init_prev_target_xy_w_) / (sit_.now_s - init_prev_target_t_s_);
      if (v.norm() <= kMaxVesselSpeed) init_target_vel_w_ += kGain * (v - init_target_vel_w_);
      init_prev_target_xy_w_ = approx_pad_xy_w_;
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
  Eigen::Vector2d centre = approx_pad_xy_w_.value_or(init_xy_w_);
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

void LandingStateMachine::compensate(const GuidanceInput& in, bool may_descend,
                                     bool final_approach, double floor_m, bool press) {
  const StateMachineParams& p = config_.landing;
  const VerticalParams& vp = config_.vertical;
  // Calm window (not fallen back): the predicted deck vertical velocity fed forward, so that the
  // relative velocity follows its command (eq. (5) alone closes half of the deck's velocity).
  // Without a confident prediction (calm_window.measured_deck_velocity_ff) the deck velocity
  // measured: the vehicle's vz minus the relative velocity of eq. (2), the vz taken at the time
  // that relative velocity is of (otherwise the vehicle's own change of speed since a late
  // reading is fed forward as deck motion), and only while that time is at most
  // measured_ff_max_age_s old: fed forward across an uncompensated latency the loop oscillates
  // (docs/guidance.md "Latency and the measured feed-forward"). A paper fall-back: none.
  const CalmWindowParams& cw = config_.calm_window;
  // calm_window.wait_height_m's steadiness: in landing, the pad seen and the error small.
  if (state_ == LandingState::kLanding && sit_.pad_seen &&
      sit_.horizontal_error_m.norm() <= cw.wait_height_max_error_m) {
    if (!std::isfinite(steady_since_s_)) steady_since_s_ = sit_.now_s;
  } else {
    steady_since_s_ = std::numeric_limits<double>::quiet_NaN();
  }
  const bool shaped_fallback = plan_.fallback;
  double ff = 0.0;
  if (plan_.active && cw.deck_velocity_ff) {
    const DeckPrediction d = predictor_.predict(DeckAxis::kHeave, sit_.now_s + cw.ff_lead_s);
    if (d.valid && predictor_.confident(DeckAxis::kHeave, std::max(d.horizon_s, 0.5))) {
      ff = d.rate;
    } else if (cw.measured_deck_velocity_ff && std::isfinite(sit_.rel_velocity_mps) &&
               sit_.now_s - sit_.rel_velocity_stamp_s <= cw.measured_ff_max_age_s) {
      if (const auto at = vehicle_history_.at(sit_.rel_velocity_stamp_s)) {
        ff = at->velocity_w.z() - sit_.rel_velocity_mps;
      }
    }
  }
  double v = 0.0;
  if (press) {
    // touchdown.press_speed_mps: on the deck after a spike, relative to it, until the thrust falls.
    v = std::clamp(ff - config_.touchdown.press_speed_mps, -vp.max_down_speed_mps,
                   vp.max_up_speed_mps);
  } else if (may_descend && (final_approach || shaped_fallback)) {
    const double speed = cw.final_speed_mps;
    double v_desc = -speed;
    // meet_at_planned_time: the speed that brings the relative height to the cut height at t*.
    const double left_s = plan_.touchdown_s - sit_.now_s;
    if (cw.meet_at_planned_time && plan_.descending && !plan_.fallback && left_s > 0.05) {
      const double v_meet = std::max(0.0, sit_.rel_height_m - p.cut_height_m) / left_s;
      v_desc = -std::clamp(v_meet, 0.75 * speed, cw.max_meet_speed_ratio * speed);
    }
    v = std::clamp(v_desc + cw.approach_kp_velocity * (v_desc - sit_.rel_velocity_mps) + ff,
                   -vp.max_down_speed_mps, vp.max_up_speed_mps);
  } else if (may_descend) {
    v = verticalVelocity(vp, sit_.rel_height_m, sit_.rel_velocity_mps).velocity_mps;  // eq. (5)
  } else {
    // Not allowed lower: eq. (5) with the desired relative velocity pulling back up to
    // landing_height_m, or floor_m (or holding the relative height above it).
    double floor = floor_m >= 0.0 ? floor_m : p.landing_height_m;
    const bool waiting = state_ == LandingState::kLanding && plan_.active && !plan_.descending;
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

void LandingStateMachine::runCompensation(const GuidanceInput& in) {
  const StateMachineParams& p = config_.landing;
  // The pad unseen: within compensation_pad_timeout_s the vehicle holds its height above the deck
  // over the pad's last or predicted position (an occlusion need not cost an attempt); beyond it,
  // or predicted too far off, the paper's abort.
  const bool blind = tr::padLost(sit_, p);
  if (blind && !(sit_.pad_recent && sit_.pad_age_s <= p.compensation_pad_timeout_s)) {
    return abort(LandingState::kAscending,
                 p.compensation_pad_timeout_s > p.pad_timeout_s
                     ? "pad lost in compensation for over " + fmt(p.compensation_pad_timeout_s) + " s"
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
      return abort(LandingState::kHolding,
                   "misaligned in compensation" + lasted + ": horizontal error " + fmt(err_m) + " m");
    }
  } else {
    over_exit_ = false;
    if (misaligned_ && tr::aligned(sit_, p)) misaligned_ = false;
  }
  std::string why_not;
  if (!tr::rangeUsable(sit_, p) && !holdRange(in, &why_not)) {
    return abort(LandingState::kHolding, rangeLostReason("compensation", why_not));
  }
  if (tr::attemptTimedOut(sit_, p)) {
    return abort(LandingState::kHolding,
                 "no landing within " + fmt(p.max_attempt_s) + " s in compensation");
  }
  if (tr::compensationToLanding(sit_, p)) {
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
             !blind && settled && !misaligned_ && !sit_.range_held &&
                 sit_.rel_height_m > p.landing_height_m,
             false, blind && p.reacquire_climb ? p.min_tracking_altitude_m : -1.0);
}

void LandingStateMachine::runLanding(const GuidanceInput& in) {
  const StateMachineParams& p = config_.landing;
  const tr::TouchdownCheck check = tr::touchdownCheck(sit_, p);
  const bool multi_sensor =
      p.touchdown_confirmation == TouchdownConfirmation::kMultiSensor ||
      (p.touchdown_confirmation == TouchdownConfirmation::kAuto && in.touchdown.wired);
  if (multi_sensor) {
    if (confirmTouchdown(in, check)) return;
  } else if (check.below_cut_height) {
    if (check.all()) {
      landed_ = true;
      motor_cut_ = true;
      reason_ = "motor cut: relative height " + fmt(sit_.rel_height_m) + " m, error " +
                fmt(sit_.horizontal_error_m.norm()) + " m, relative speed " +
                fmt(sit_.rel_velocity_mps) + " m/s, pad seen " + fmt(sit_.pad_age_s) + " s before";
      log_.push_back({sit_.now_s, state_, state_, reason_});
      return;
    }
    return abort(LandingState::kHolding, "touchdown refused: " + check.failed());
  }
  if (!tr::padRecent(sit_, p)) {
    return abort(LandingState::kAscending, "pad lost in landing for over " +
                                               fmt(p.landing_pad_timeout_s) + " s");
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
    return switchTo(LandingState::kCompensation,
                    "pad unseen and not aligned for touchdown (" +
                        fmt(sit_.horizontal_error_m.norm()) + " m): climbing to see it again");
  }
  std::string why_not;
  if (!tr::rangeUsable(sit_, p) && !holdRange(in, &why_not)) {
    return abort(LandingState::kHolding, rangeLostReason("landing", why_not));
  }
  if (tr::attemptTimedOut(sit_, p)) {
    return abort(LandingState::kHolding, "no landing within " + fmt(p.max_attempt_s) + " s");
  }
  track(in);
  // Above the cut height the final descent goes on while the deck is level and the vehicle
  // aligned for touchdown; otherwise it waits (back at landing_height_m) for both. With the calm
  // window it also waits for the planned moment; an interrupted final approach plans again.
  // Aligned for touchdown means within touchdown_align_m (docs/guidance.md): lower
  // than landing_height_m with a larger error, a gust pushed the quad onto the deck's edge.
  // The range held (range_timeout_s): back up to landing_height_m, no descent until it is back.
  // A planned final approach (calm_window.level_at_touchdown) is judged on the deck's tilt at its
  // touchdown time, what it was planned for: on a steep, fast sea the deck is level for less than
  // the approach takes. The cut below still needs the deck seen level.
  const bool level =
      tr::deckLevel(sit_, p) ||
      (plan_.active && plan_.descending && !plan_.fallback &&
       config_.calm_window.level_at_touchdown &&
       predictedLevel(std::max(plan_.touchdown_s, sit_.now_s)));
  const bool may =
      level && sit_.horizontal_error_m.norm() <= p.touchdown_align_m && !sit_.range_held;
  if (!plan_.active) return compensate(in, may);
  if (!may && plan_.descending) {
    plan_.descending = false;
    plan_.planned = false;
    if (plan_.relaxed && plan_.replans < config_.calm_window.relaxed_replans) {
      ++plan_.replans;
      plan_.replan_until_s = sit_.now_s + config_.calm_window.search_s;
    }
  }
  if (!approachBrokenOff()) retimeApproach();
  const bool go = may && calmWindowAllowsDescent();
  compensate(in, go, plan_.descending && !plan_.fallback);
}

bool LandingStateMachine::confirmTouchdown(const GuidanceInput& in,
                                           const transitions::TouchdownCheck& check) {
  const StateMachineParams& p = config_.landing;
  const TouchdownDetectorConfig& c = config_.touchdown;
  // A spike from before the range's last lift-off is the contact that ended (the quad sat on the
  // deck, was refused the cut and climbed back): it says nothing about this contact, and with
  // the thrust low as the climb is stopped it would veto a good descent.
  TouchdownEvidence ev = in.touchdown;
  if (ev.spike && std::isfinite(ev.last_spike_s) && ev.last_spike_s <= lift_off_s_) ev.spike = false;
  const TouchdownVerdict verdict = touchdownVerdict(ev, tr::rangeUsable(sit_, p), sit_.rel_height_m, c);
  if (verdict == TouchdownVerdict::kDisagreement) {
    confirm_waiting_ = false;
    abort(LandingState::kHolding, "touchdown vetoed: " + ev.describe() +
                                      " but the range says " + fmt(sit_.rel_height_m) + " m");
    return true;
  }
  const bool contact = verdict == TouchdownVerdict::kContact;
  // touchdown.press_speed_mps: a spike with the range on the deck in the final descent, the thrust
  // not yet low (a soft touchdown): press down so that the thrust falls, and wait for it as below
  // the cut height. Not while waiting for a calm window: a bump there is no touchdown planned.
  const bool descending = !plan_.active || plan_.descending || plan_.fallback;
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
              " s before, contact confirmed: " + ev.describe();
    log_.push_back({sit_.now_s, state_, state_, reason_});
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
    if (gave_up_) {
      runGaveUp(in);
    } else {
      for (int i = 0; i < 4; ++i) {
        const LandingState s = state_;
        const std::size_t n = log_.size();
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
        if (log_.size() == n || landed_ || gave_up_) break;  // no transition: setpoint is set
      }
      if (gave_up_) runGaveUp(in);
    }
    time_in_[static_cast<std::size_t>(before)] += dt_s_;
    // gust_ff: observed from the first step after initialization's transit, over the pad.
    if (config_.gust_ff.enabled && state_ != LandingState::kInitialization) {
      gust_.update(in.vehicle.stamp_s, in.vehicle.position_w, in.vehicle.velocity_w, in.vehicle.q_wb);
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
  out.landed = landed_;
  return out;
}

}  // namespace deckland
