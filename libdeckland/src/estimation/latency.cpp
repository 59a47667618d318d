#include "deckland/estimation/latency.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "deckland/input_error.h"

#include "config/landing_tables.h"

namespace deckland {

void LatencyConfig::validate() const { detail::checkRanges(*this); }

// --- StateSmoother
// --------------------------------------------------------------------------------

void StateSmootherConfig::validate() const { detail::checkRanges(*this); }

StateSmoother::StateSmoother(const StateSmootherConfig& config) : config_(config) {
  config_.validate();
}

VehicleState StateSmoother::smooth(const VehicleState& in) {
  if (!std::isfinite(in.stamp_s) || !in.position_w.allFinite() || !in.velocity_w.allFinite()) {
    return in;
  }
  if (missing_velocity_.update(in.position_w, in.velocity_w)) {
    started_ = false;  // nothing to propagate with: as it comes, and start again once it has one
    return in;
  }
  const double dt = in.stamp_s - last_.stamp_s;
  if (config_.position_tau_s <= 0.0 || !started_ || !(dt >= 0.0) || dt > config_.max_gap_s) {
    started_ = true;
    last_ = in;
    x_ = in.position_w;
    return in;
  }
  const Eigen::Vector3d p = x_ + 0.5 * (last_.velocity_w + in.velocity_w) * dt;
  x_ = p + dt / (config_.position_tau_s + dt) * (in.position_w - p);
  last_ = in;
  VehicleState out = in;
  out.position_w = x_;
  return out;
}

// --- StateHistory --------------------------------------------------------------------------------

bool StateHistory::add(const VehicleState& state) {
  if (!std::isfinite(state.stamp_s) || !state.position_w.allFinite() ||
      !state.velocity_w.allFinite() || !state.q_wb.coeffs().allFinite() ||
      state.q_wb.norm() < 1e-9) {
    return false;
  }
  if (!states_.empty() && state.stamp_s < states_.back().stamp_s) return false;
  states_.push_back(state);
  states_.back().q_wb.normalize();
  while (states_.size() > 2 && states_.front().stamp_s < state.stamp_s - span_s_) {
    states_.pop_front();
  }
  return true;
}

std::optional<VehicleState> StateHistory::at(double t) const {
  if (states_.empty() || !std::isfinite(t)) return std::nullopt;
  if (t <= states_.front().stamp_s) return states_.front();
  if (t >= states_.back().stamp_s) {
    // Beyond the newest state: extrapolate its position with its velocity for a short while.
    VehicleState s = states_.back();
    const double dt = std::min(t - s.stamp_s, 0.1);
    s.position_w += s.velocity_w * dt;
    s.stamp_s = t;
    return s;
  }
  // Binary search for the pair around t, then interpolate (position linear, attitude slerp).
  std::size_t lo = 0, hi = states_.size() - 1;
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (states_[mid].stamp_s <= t ? lo : hi) = mid;
  }
  const VehicleState& a = states_[lo];
  const VehicleState& b = states_[hi];
  const double span = b.stamp_s - a.stamp_s;
  const double u = span > 0 ? (t - a.stamp_s) / span : 0.0;
  VehicleState s;
  s.stamp_s = t;
  s.position_w = (1 - u) * a.position_w + u * b.position_w;
  s.velocity_w = (1 - u) * a.velocity_w + u * b.velocity_w;
  s.q_wb = a.q_wb.slerp(u, b.q_wb);
  return s;
}

// --- bringing a range estimate forward ---------------------------------------------------------

RangeEstimate bringForward(const RangeEstimate& at_capture, const VehicleState& vehicle_at_capture,
                           const VehicleState& vehicle_now, double now_s, double max_forward_s) {
  const double dt = now_s - at_capture.stamp_s;
  if (!(dt >= 0.0 && dt <= max_forward_s) || !std::isfinite(at_capture.height_m) ||
      !std::isfinite(at_capture.velocity_mps) || !vehicle_at_capture.position_w.allFinite() ||
      !vehicle_at_capture.velocity_w.allFinite() || !vehicle_now.position_w.allFinite() ||
      !vehicle_now.velocity_w.allFinite()) {
    return at_capture;
  }
  // The deck datum at the capture: the compensated filter's own, else eq. (2) with the vehicle's
  // state then.
  const bool datum =
      std::isfinite(at_capture.deck_height_w_m) && std::isfinite(at_capture.deck_velocity_w_mps);
  const double deck_z_w =
      datum ? at_capture.deck_height_w_m : vehicle_at_capture.position_w.z() - at_capture.height_m;
  const double deck_vz_w = datum ? at_capture.deck_velocity_w_mps
                                 : vehicle_at_capture.velocity_w.z() - at_capture.velocity_mps;
  RangeEstimate e = at_capture;
  e.stamp_s = now_s;
  e.deck_height_w_m = deck_z_w + deck_vz_w * dt;
  e.deck_velocity_w_mps = deck_vz_w;
  e.height_m = vehicle_now.position_w.z() - e.deck_height_w_m;
  e.velocity_mps = vehicle_now.velocity_w.z() - deck_vz_w;
  e.velocity_stamp_s = now_s;  // the vehicle's velocity now is in it
  e.height_var_m2 = at_capture.height_var_m2 + dt * dt * at_capture.velocity_var_m2ps2;
  return e;
}

// --- CompensatedRangeFilter ----------------------------------------------------------------------

namespace {
const LatencyConfig& validated(const LatencyConfig& c) {
  c.validate();
  return c;
}
}  // namespace

CompensatedRangeFilter::CompensatedRangeFilter(const RangeFilterConfig& filter,
                                               const LatencyConfig& latency)
    : config_(validated(latency)), filter_(filter), base_(filter) {}

void CompensatedRangeFilter::reset() {
  filter_.reset();
  base_.reset();
  window_.clear();
}

RangeReject CompensatedRangeFilter::apply(RangeFilter& f, const Reading& r) {
  return f.update(r.stamp_s, r.range_m, r.have_q ? &r.q_wb : nullptr, r.offset_m);
}

RangeReject CompensatedRangeFilter::update(double stamp_s, double range_m,
                                           const VehicleState* at_capture) {
  if (config_.compensation && !at_capture) {
    ++counters_.no_state;
    return RangeReject::kNoState;
  }
  const Reading r{stamp_s, range_m, at_capture != nullptr,
                  at_capture ? at_capture->q_wb : Eigen::Quaterniond::Identity(),
                  config_.compensation ? -at_capture->position_w.z() : 0.0};
  const bool in_order =
      window_.empty() || !std::isfinite(stamp_s) || stamp_s > window_.back().stamp_s;
  if (in_order) {
    const RangeReject why = apply(filter_, r);
    if (why == RangeReject::kOutOfOrder) return why;  // not finite, or before the filter's last
    window_.push_back(r);
    // Readings that left the window are final: move them into the base filter.
    while (window_.front().stamp_s < stamp_s - config_.reorder_window_s) {
      apply(base_, window_.front());
      window_.pop_front();
    }
    return why;
  }
  // Out of order: inside the window (and not a duplicate) it is inserted at its place and the
  // filter replayed from the base (whose readings are all older than the window, hence than this
  // one); older, it is refused as the filter refuses it, and counted.
  const auto pos = std::lower_bound(window_.begin(), window_.end(), stamp_s,
                                    [](const Reading& a, double t) { return a.stamp_s < t; });
  if (stamp_s < window_.back().stamp_s - config_.reorder_window_s ||
      (pos != window_.end() && pos->stamp_s == stamp_s)) {
    ++counters_.too_late;
    return apply(filter_, r);  // kOutOfOrder, counted by the filter
  }
  const auto inserted = window_.insert(pos, r);
  ++counters_.reordered;
  filter_ = base_;
  RangeReject why = RangeReject::kNone;
  for (auto it = window_.begin(); it != window_.end(); ++it) {
    const RangeReject w = apply(filter_, *it);
    if (it == inserted) why = w;
  }
  return why;
}

RangeEstimate CompensatedRangeFilter::estimate(double t, const StateHistory& history) const {
  RangeEstimate e = filter_.estimate(t);
  if (!config_.compensation || !filter_.started() || !std::isfinite(t)) return e;
  // The filter's state is minus the deck height in the world and its rate.
  const auto vehicle = history.at(t);
  if (!vehicle) {
    e.valid = false;
    return e;
  }
  // The height at the last accepted reading (the motor cut reads it) likewise, with the vehicle's
  // height at that reading (the plain filter's velocity_stamp_s); NaN (not given) without it.
  const auto at_reading = history.at(e.velocity_stamp_s);
  e.reading_height_m = at_reading ? at_reading->position_w.z() + e.reading_height_m
                                  : std::numeric_limits<double>::quiet_NaN();
  e.deck_height_w_m = -e.height_m;
  e.deck_velocity_w_mps = -e.velocity_mps;
  e.height_m = vehicle->position_w.z() - e.deck_height_w_m;  // eq. (2)
  e.velocity_mps = vehicle->velocity_w.z() - e.deck_velocity_w_mps;
  e.velocity_stamp_s = t;  // the vehicle's velocity at t is in it
  e.valid = e.valid && std::isfinite(e.height_m) && std::isfinite(e.velocity_mps);
  return e;
}

}  // namespace deckland
