#include "deckland/estimation/range_filter.h"

#include <algorithm>
#include <cmath>

#include "config/config_checks.h"
#include "config/landing_tables.h"
#include "deckland/input_error.h"

namespace deckland {

void RangeFilterConfig::validate() const { detail::checkRanges(*this); }

std::string toString(RangeReject reason) {
  switch (reason) {
    case RangeReject::kNone:
      return "accepted";
    case RangeReject::kOutOfOrder:
      return "out_of_order";
    case RangeReject::kNotFinite:
      return "not_finite";
    case RangeReject::kBelowMin:
      return "below_min";
    case RangeReject::kAboveMax:
      return "above_max";
    case RangeReject::kTilted:
      return "tilted";
    case RangeReject::kGate:
      return "gate";
    case RangeReject::kNoState:
      return "no_state";
  }
  return "unknown";
}

double tiltCorrectedRange(double range_m, const Eigen::Quaterniond& q_wb) {
  const double cos_tilt = q_wb.normalized().toRotationMatrix()(2, 2);  // z_w . z_b
  return range_m * cos_tilt;
}

RangeFilter::RangeFilter(const RangeFilterConfig& config) : config_(config) { config_.validate(); }

void RangeFilter::reset() {
  started_ = false;
  have_reading_ = false;
  updates_since_start_ = 0;
  gated_.clear();
  x_.setZero();
  P_.setIdentity();
}

void RangeFilter::restart(double stamp_s, double height_m) {
  started_ = true;
  x_ << height_m, 0.0;
  const double r = config_.measurement_std_m * config_.measurement_std_m;
  const double v = config_.initial_velocity_std_mps * config_.initial_velocity_std_mps;
  P_ << r, 0.0, 0.0, v;
  state_stamp_s_ = stamp_s;
  last_accept_s_ = stamp_s;
  updates_since_start_ = 1;
  gated_.clear();
}

void RangeFilter::predictTo(double stamp_s, Eigen::Vector2d& x, Eigen::Matrix2d& P) const {
  const double dt = std::max(0.0, stamp_s - state_stamp_s_);
  if (dt == 0.0) return;
  Eigen::Matrix2d F;
  F << 1.0, dt, 0.0, 1.0;  // eq. (2): constant velocity over dt
  const double q = config_.accel_std_mps2 * config_.accel_std_mps2;
  const double dt2 = dt * dt;
  Eigen::Matrix2d Q;
  Q << q * dt2 * dt2 / 4.0, q * dt2 * dt / 2.0, q * dt2 * dt / 2.0, q * dt2;
  x = F * x;
  P = F * P * F.transpose() + Q;
}

RangeReject RangeFilter::update(double stamp_s, double range_m) {
  return process(stamp_s, range_m, 1.0, false, 0.0);
}

RangeReject RangeFilter::update(double stamp_s, double range_m, const Eigen::Quaterniond& q_wb) {
  const Eigen::Quaterniond q = q_wb.normalized();
  const double cos_tilt = q.toRotationMatrix()(2, 2);
  return process(stamp_s, range_m, std::isfinite(cos_tilt) ? cos_tilt : -1.0, true, 0.0);
}

RangeReject RangeFilter::update(double stamp_s, double range_m, const Eigen::Quaterniond* q_wb,
                                double offset_m) {
  if (!q_wb) return process(stamp_s, range_m, 1.0, false, offset_m);
  const double cos_tilt = q_wb->normalized().toRotationMatrix()(2, 2);
  return process(stamp_s, range_m, std::isfinite(cos_tilt) ? cos_tilt : -1.0, true, offset_m);
}

RangeReject RangeFilter::process(double stamp_s, double range_m, double cos_tilt, bool have_tilt,
                                 double offset_m) {
  ++counters_.readings;
  if (!std::isfinite(stamp_s) || (have_reading_ && stamp_s <= last_stamp_s_)) {
    ++counters_.out_of_order;
    return RangeReject::kOutOfOrder;
  }
  have_reading_ = true;
  last_stamp_s_ = stamp_s;
  if (!std::isfinite(range_m)) {
    ++counters_.not_finite;
    return RangeReject::kNotFinite;
  }
  if (range_m <= config_.min_range_m) {
    ++counters_.below_min;
    return RangeReject::kBelowMin;
  }
  if (range_m >= config_.max_range_m) {
    ++counters_.above_max;
    return RangeReject::kAboveMax;
  }
  if (have_tilt && cos_tilt < std::cos(config_.max_tilt_rad)) {
    ++counters_.tilted;
    return RangeReject::kTilted;
  }
  if (!std::isfinite(offset_m)) {
    ++counters_.not_finite;
    return RangeReject::kNotFinite;
  }
  const double z =
      ((have_tilt && config_.tilt_correction) ? range_m * cos_tilt : range_m) + offset_m;

  if (!started_ || stamp_s - last_accept_s_ > config_.reinit_gap_s) {
    restart(stamp_s, z);
    ++counters_.reinit_start;
    ++counters_.accepted;
    return RangeReject::kNone;
  }

  Eigen::Vector2d x = x_;
  Eigen::Matrix2d P = P_;
  predictTo(stamp_s, x, P);
  const double R = config_.measurement_std_m * config_.measurement_std_m;
  const double nu = z - x(0);  // innovation, H = [1 0]
  const double S = P(0, 0) + R;
  if (nu * nu > config_.gate_sigma * config_.gate_sigma * S) {
    gated_.push_back(z);
    while (static_cast<int>(gated_.size()) > config_.reinit_after_rejections) gated_.pop_front();
    if (static_cast<int>(gated_.size()) == config_.reinit_after_rejections) {
      const auto [lo, hi] = std::minmax_element(gated_.begin(), gated_.end());
      if (*hi - *lo <= config_.reinit_spread_m) {
        restart(stamp_s, z);
        ++counters_.reinit_step;
        ++counters_.accepted;
        return RangeReject::kNone;
      }
    }
    ++counters_.gated;
    return RangeReject::kGate;
  }
  gated_.clear();
  const Eigen::Vector2d K = P.col(0) / S;
  x += K * nu;
  // Joseph form keeps P symmetric positive definite.
  Eigen::Matrix2d IKH = Eigen::Matrix2d::Identity();
  IKH.col(0) -= K;
  P = IKH * P * IKH.transpose() + K * R * K.transpose();
  x_ = x;
  P_ = P;
  state_stamp_s_ = stamp_s;
  last_accept_s_ = stamp_s;
  ++updates_since_start_;
  ++counters_.accepted;
  return RangeReject::kNone;
}

RangeEstimate RangeFilter::estimate(double now_s) const {
  RangeEstimate e;
  e.stamp_s = now_s;
  if (!started_ || !std::isfinite(now_s)) {
    e.valid = false;
    e.stale = true;
    return e;
  }
  Eigen::Vector2d x = x_;
  Eigen::Matrix2d P = P_;
  predictTo(now_s, x, P);
  e.height_m = x(0);
  e.velocity_mps = x(1);
  e.height_var_m2 = P(0, 0);
  e.velocity_var_m2ps2 = P(1, 1);
  e.reading_height_m = x_(0);           // at state_stamp_s_, the last accepted reading
  e.velocity_stamp_s = state_stamp_s_;  // x(1) == x_(1): the velocity as of that reading
  e.stale = now_s - last_accept_s_ > config_.stale_timeout_s;
  e.valid = !e.stale && updates_since_start_ >= config_.min_updates_for_valid &&
            std::isfinite(e.height_m) && std::isfinite(e.velocity_mps);
  return e;
}

}  // namespace deckland
