#include "deckland/guidance_chain.h"

#include <algorithm>
#include <cmath>

#include "deckland/estimation/latency.h"
#include "deckland/estimation/pad_in_world.h"
#include "deckland/input_error.h"

namespace deckland {

std::string toString(PadPlacement placement) {
  switch (placement) {
    case PadPlacement::kPlaced:
      return "placed";
    case PadPlacement::kNotReliable:
      return "not found or not reliable";
    case PadPlacement::kPending:
      return "waiting for the vehicle state at its capture time";
    case PadPlacement::kNoState:
      return "no vehicle state at its capture time";
    case PadPlacement::kInvalid:
      return "not finite, or a camera mounting that is not rigid";
  }
  return "unknown";
}

void GuidanceChainConfig::validate() const {
  landing.validate();
  if (!(state_history_s > 0.0 && state_history_s <= 60.0)) {
    throw InputError("", 0, "state_history_s", "expected a duration in (0, 60] s");
  }
  if (!(vehicle_timeout_s > 0.0 && vehicle_timeout_s <= 10.0)) {
    throw InputError("", 0, "vehicle_timeout_s", "expected a duration in (0, 10] s");
  }
  if (!(pad_wait_s >= 0.0 && pad_wait_s <= 2.0)) {
    throw InputError("", 0, "pad_wait_s", "expected a duration in [0, 2] s");
  }
}

namespace {
const GuidanceChainConfig& validated(const GuidanceChainConfig& c) {
  c.validate();
  return c;
}
}  // namespace

GuidanceChain::GuidanceChain(Mission mission, GuidanceChainConfig config)
    : config_(validated(config)),
      track_(config_.landing.state_estimate, config_.state_history_s),
      touchdown_(config_.landing.touchdown),
      sequencer_(std::move(mission), config_.landing) {}

StateReject GuidanceChain::addVehicleState(const VehicleState& state) {
  const StateReject reject = track_.add(state);
  if (reject != StateReject::kNone) ++counters_.states_refused;
  while (!waiting_.empty() && waiting_.front().first.stamp_s <= track_.newest().stamp_s) {
    const auto [estimate, bMc] = waiting_.front();
    waiting_.pop_front();
    place(estimate, bMc);
  }
  return reject;
}

PadPlacement GuidanceChain::addPadEstimate(const PadEstimate& estimate,
                                           const Eigen::Isometry3d& bMc) {
  if (!estimate.found || !estimate.reliable) return PadPlacement::kNotReliable;
  if (!isRigidTransform(bMc) || !std::isfinite(estimate.stamp_s)) {
    ++counters_.pads_invalid;
    return PadPlacement::kInvalid;
  }
  if (!track_.empty() && estimate.stamp_s > track_.newest().stamp_s &&
      estimate.stamp_s <= track_.newest().stamp_s + config_.pad_wait_s) {
    // Those waiting longer than pad_wait_s (their state never came) are dropped; the others wait
    // in capture order, an image of another process that arrived out of order included.
    while (!waiting_.empty() &&
           waiting_.front().first.stamp_s < estimate.stamp_s - config_.pad_wait_s) {
      waiting_.pop_front();
      ++counters_.pads_without_state;
    }
    const auto later = std::find_if(waiting_.begin(), waiting_.end(), [&](const auto& w) {
      return w.first.stamp_s > estimate.stamp_s;
    });
    waiting_.emplace(later, estimate, bMc);
    return PadPlacement::kPending;
  }
  return place(estimate, bMc);
}

PadPlacement GuidanceChain::place(const PadEstimate& estimate, const Eigen::Isometry3d& bMc) {
  if (!track_.covers(estimate.stamp_s)) {
    ++counters_.pads_without_state;
    return PadPlacement::kNoState;
  }
  const PadObservation observation = padInWorld(estimate, bMc, *track_.at(estimate.stamp_s));
  if (!observation.valid) {
    ++counters_.pads_invalid;
    return PadPlacement::kInvalid;
  }
  estimate_ = estimate;
  observation_ = observation;
  bMc_ = bMc;
  return PadPlacement::kPlaced;
}

bool GuidanceChain::addRelativeHeight(const RangeEstimate& at_capture) {
  if (!std::isfinite(at_capture.stamp_s) || (height_ && at_capture.stamp_s < height_->stamp_s)) {
    ++counters_.heights_refused;
    return false;
  }
  height_ = at_capture;
  return true;
}

bool GuidanceChain::addImu(double capture_stamp_s, const Eigen::Vector3d& specific_force_b) {
  return touchdown_.addImu(capture_stamp_s, specific_force_b);
}

bool GuidanceChain::addThrust(double stamp_s, double thrust_ratio) {
  return touchdown_.addThrust(stamp_s, thrust_ratio);
}

void GuidanceChain::setApproximatePad(const Eigen::Vector2d& xy_w) {
  sequencer_.setApproximatePad(xy_w);
}

RangeEstimate GuidanceChain::rangeAt(double now_s) const {
  if (!height_) {
    RangeEstimate none;  // not valid, stale
    none.stamp_s = now_s;
    return none;
  }
  RangeEstimate e = *height_;
  if (!(now_s - e.stamp_s <= config_.landing.range_filter.stale_timeout_s)) {
    e.stale = true;  // too old to vouch for the height now
    e.valid = false;
    return e;
  }
  if (config_.landing.latency.compensation && track_.covers(e.stamp_s)) {
    const auto at_capture = track_.at(e.stamp_s);
    const auto at_now = track_.at(now_s);
    if (at_capture && at_now) {
      e = bringForward(e, *at_capture, *at_now, now_s, config_.landing.latency.max_forward_s);
    }
  }
  return e;
}

std::optional<MissionOutput> GuidanceChain::step(double now_s) {
  if (track_.empty() || !std::isfinite(now_s) ||
      now_s - track_.newest().stamp_s > config_.vehicle_timeout_s) {
    ++counters_.steps_without_state;
    return std::nullopt;
  }
  GuidanceInput in;
  in.stamp_s = now_s;
  in.vehicle = track_.newest();
  in.pad = observation_;
  if (estimate_.found) in.pad_camera = estimate_;
  in.bMc = bMc_;
  in.range = rangeAt(now_s);
  in.touchdown = touchdown_.evidence(now_s);
  return sequencer_.step(in);
}

bool GuidanceChain::vehicleVelocityMissing() const {
  return track_.velocityMissing() || sequencer_.landing().gustFeedForward().velocityMissing();
}

}  // namespace deckland
