#include "deckland/estimation/deck_estimator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace deckland {

namespace {
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}
}  // namespace

DeckEstimator::DeckEstimator(const DeckEstimatorConfig& config)
    : config_(config),
      predictor_(config.predictor),
      motion_(config.pad_motion),
      vehicle_history_(config.history_s) {
  state_.predictor = &predictor_;
  state_.height_w_m = deck_z_w_ = config_.approx_deck_height_m;
}

void DeckEstimator::reset(double stamp_s) {
  deck_z_w_ = config_.approx_deck_height_m;
  deck_seen_ = false;
  last_pad_stamp_s_ = -1e300;
  predictor_.reset();
  heave_offset_m_ = 0.0;
  heave_offset_n_ = 0;
  vehicle_history_ = StateHistory(config_.history_s);
  last_range_ok_s_ = -1e300;
  lift_off_s_ = -1e300;
  range_low_ = false;
  motion_.reset();
  approx_stamp_s_ = stamp_s;
  if (approx_pad_xy_w_) motion_.addApproximate(stamp_s, *approx_pad_xy_w_);
  state_ = DeckState{};
  state_.stamp_s = stamp_s;
  state_.height_w_m = deck_z_w_;
  state_.predictor = &predictor_;
}

void DeckEstimator::setApproximatePad(double stamp_s, const Eigen::Vector2d& xy_w, bool track) {
  if (!xy_w.allFinite()) return;
  approx_pad_xy_w_ = xy_w;
  approx_stamp_s_ = stamp_s;
  if (track) motion_.addApproximate(stamp_s, xy_w);
}

std::optional<PadMotionPrediction> DeckEstimator::trackedPad(double stamp_s) const {
  const PadMotionConfig& m = config_.pad_motion;
  if (!m.enabled || !motion_.padTracked()) return std::nullopt;
  const PadMotionPrediction p = motion_.predict(stamp_s);
  if (!p.valid || !p.position_w.allFinite() || p.position_std_m() > m.max_track_std_m) {
    return std::nullopt;
  }
  return p;
}

std::optional<Eigen::Vector2d> DeckEstimator::searchCentre(double stamp_s,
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

const DeckState& DeckEstimator::update(double stamp_s, const VehicleState& vehicle,
                                       const PadObservation& pad, const RangeEstimate& r) {
  const DeckEstimatorConfig& c = config_;
  DeckState s;
  s.stamp_s = stamp_s;
  s.predictor = &predictor_;
  s.pad_age_s = stamp_s - pad.stamp_s;
  const bool usable = pad.valid && std::isfinite(pad.stamp_s) && pad.position_w.allFinite() &&
                      std::isfinite(pad.deck_roll_rad) && std::isfinite(pad.deck_pitch_rad) &&
                      s.pad_age_s >= -1e-3;
  s.pad_seen = usable && s.pad_age_s <= c.pad_timeout_s;
  s.pad_recent = usable && s.pad_age_s <= c.landing_pad_timeout_s;
  s.new_pad = s.pad_seen && pad.stamp_s != last_pad_stamp_s_;
  if (s.new_pad) {
    motion_.addPad(pad.stamp_s, pad.position_w.head<2>(), pad.position_std_m, pad.yaw_rad);
    if (!deck_seen_) {
      deck_z_w_ = pad.position_w.z();
      deck_seen_ = true;
    } else {
      const double dt = std::max(0.0, pad.stamp_s - last_pad_stamp_s_);
      const double a = 1.0 - std::exp(-dt / c.deck_height_tau_s);
      deck_z_w_ += a * (pad.position_w.z() - deck_z_w_);
    }
    last_pad_stamp_s_ = pad.stamp_s;
  }
  if (s.pad_recent) {  // (pad_seen implies pad_recent)
    s.pad_xy_w = pad.position_w.head<2>();
    s.pad_xy_std_m = pad.position_std_m;
    // pad_motion: where the pad is now (the observation was captured earlier, and in landing it
    // may be seconds old while the vessel moves on).
    if (const auto now = trackedPad(stamp_s)) {
      s.pad_xy_w = now->position_w;
      s.pad_xy_std_m = now->position_std_m();
    }
    s.roll_rad = pad.deck_roll_rad;
    s.pitch_rad = pad.deck_pitch_rad;
  }
  s.height_w_m = deck_z_w_;
  s.height_seen = deck_seen_;
  const double range_age = stamp_s - r.stamp_s;
  s.range_ok = r.valid && !r.stale && std::isfinite(r.height_m) && std::isfinite(r.velocity_mps) &&
               range_age >= -1e-3 && range_age <= c.range_stale_timeout_s;
  s.rel_height_m = r.height_m;
  s.rel_height_at_reading_m = r.reading_height_m;
  s.rel_velocity_mps = r.velocity_mps;
  s.rel_velocity_stamp_s = std::isfinite(r.velocity_stamp_s) ? r.velocity_stamp_s : r.stamp_s;
  vehicle_history_.add(vehicle);
  s.range_deck_height_w_m = r.deck_height_w_m;
  s.range_deck_velocity_w_mps = r.deck_velocity_w_mps;
  if (!std::isfinite(s.range_deck_height_w_m) || !std::isfinite(s.range_deck_velocity_w_mps)) {
    // The paper's filter tracks the relative height: its deck datum is eq. (2) with the vehicle's
    // state at the estimate's time (the height) and at the time its velocity is of (the rate:
    // otherwise the vehicle's own change of speed since a late reading reads as deck motion).
    const auto at_height = vehicle_history_.at(r.stamp_s);
    const auto at_velocity = vehicle_history_.at(s.rel_velocity_stamp_s);
    s.range_deck_height_w_m = at_height ? at_height->position_w.z() - r.height_m
                                        : std::numeric_limits<double>::quiet_NaN();
    s.range_deck_velocity_w_mps = at_velocity ? at_velocity->velocity_w.z() - r.velocity_mps
                                              : std::numeric_limits<double>::quiet_NaN();
  }
  if (s.range_ok) last_range_ok_s_ = stamp_s;
  s.range_lost_s = std::max(0.0, stamp_s - last_range_ok_s_);
  if (s.range_ok) {
    const bool low = s.rel_height_m <= c.lift_off_height_m;
    if (range_low_ && !low) lift_off_s_ = stamp_s;
    range_low_ = low;
  }
  s.lift_off_s = lift_off_s_;
  state_ = s;
  feedPredictor(vehicle, pad);
  state_.range_offset_m = heave_offset_m_;
  state_.range_offset_learned = heave_offset_n_ >= kMinOffsetPairs;
  const DeckPrediction d = predictor_.predict(DeckAxis::kHeave, stamp_s);
  if (d.valid && std::isfinite(d.rate)) state_.velocity_w_mps = d.rate;
  if (!state_.range_ok) hold(vehicle, pad);
  return state_;
}

void DeckEstimator::feedPredictor(const VehicleState& vehicle, const PadObservation& pad) {
  const DeckState& s = state_;
  if (s.new_pad) predictor_.addTilt(pad.stamp_s, pad.deck_roll_rad, pad.deck_pitch_rad);
  // The range measures the deck only over the pad; there its deck datum is the deck's height in
  // the world, up to the rangefinder's mounting offset, which is learned against the pad's height
  // from vision. Elsewhere, or until the offset is learned, the pad's height from vision feeds the
  // heave.
  const Eigen::Vector2d error = s.pad_recent
                                    ? Eigen::Vector2d(s.pad_xy_w - vehicle.position_w.head<2>())
                                    : Eigen::Vector2d::Zero();
  const bool over_pad = s.pad_recent && error.norm() <= config_.over_pad_m;
  const double z_range = s.range_deck_height_w_m;
  const bool range_heave = s.range_ok && over_pad && std::isfinite(z_range);
  if (range_heave && s.new_pad) {
    ++heave_offset_n_;
    const double a = std::max(1.0 / heave_offset_n_, 0.05);
    heave_offset_m_ += a * (pad.position_w.z() - z_range - heave_offset_m_);
  }
  if (range_heave && heave_offset_n_ >= kMinOffsetPairs) {
    predictor_.addHeave(s.stamp_s, z_range + heave_offset_m_);
  } else if (s.new_pad) {
    predictor_.addHeave(pad.stamp_s, pad.position_w.z());
  }
}

void DeckEstimator::hold(const VehicleState& vehicle, const PadObservation& pad) {
  DeckState& s = state_;
  const DeckEstimatorConfig& c = config_;
  if (c.range_timeout_s <= 0.0) return;
  if (s.range_lost_s > c.range_timeout_s) {
    s.hold_why_not = "for over " + fmt(c.range_timeout_s) + " s";
    return;
  }
  if (heave_offset_n_ < kMinOffsetPairs) {
    s.hold_why_not = "(not held: the rangefinder's offset to the pad not yet learned)";
    return;
  }
  // The deck's height in the world (as the pad's height from vision): predicted by its heave
  // model when that is confident. Otherwise the pad's last observation (recent: the state's own
  // pad timeout) carried to now by the model's change since its capture; without a model, the pad
  // seen now (within pad_timeout_s) as it was at its capture.
  const DeckPrediction d = predictor_.predict(DeckAxis::kHeave, s.stamp_s);
  const double horizon_s = s.stamp_s - predictor_.channel(DeckAxis::kHeave).lastStamp();
  const bool model = d.valid && std::isfinite(d.value) && std::isfinite(d.rate);
  const DeckPrediction at_pad = predictor_.predict(DeckAxis::kHeave, pad.stamp_s);
  double deck_z = 0.0, deck_vz = 0.0;
  if (model && predictor_.confident(DeckAxis::kHeave, std::max(horizon_s, 0.5))) {
    deck_z = d.value;
    deck_vz = d.rate;
  } else if (model && s.pad_recent && at_pad.valid && std::isfinite(at_pad.value)) {
    deck_z = pad.position_w.z() + (d.value - at_pad.value);
    deck_vz = d.rate;
  } else if (s.pad_seen) {
    deck_z = pad.position_w.z();
  } else {
    s.hold_why_not = "(not held: neither a heave model nor the pad seen)";
    return;
  }
  // eq. (2): the range would read the vehicle's height above that deck, plus the rangefinder's
  // mounting offset learned against vision (feedPredictor).
  s.held_height_m = vehicle.position_w.z() - (deck_z - heave_offset_m_);
  s.held_velocity_mps = vehicle.velocity_w.z() - deck_vz;
  s.held_deck_velocity_w_mps = deck_vz;
  s.hold_ok = true;
}

}  // namespace deckland
