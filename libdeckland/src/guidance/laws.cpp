#include "deckland/guidance/laws.h"

#include <algorithm>
#include <cmath>

namespace deckland {

namespace {
// Scale v so that |v| <= limit; returns true when it had to.
bool limitNorm(Eigen::Vector2d& v, double limit) {
  const double n = v.norm();
  if (n > limit && n > 0.0) {
    v *= limit / n;
    return true;
  }
  return false;
}
}  // namespace

HorizontalPi::HorizontalPi(const HorizontalPiParams& params) : params_(params) {
  params_.validate();
}

void HorizontalPi::reset() {
  integral_m_s_.setZero();
  saturated_ = false;
}

Eigen::Vector2d HorizontalPi::step(const Eigen::Vector2d& pad_xy_w,
                                   const Eigen::Vector2d& vehicle_xy_w, double dt_s) {
  const Eigen::Vector2d e = pad_xy_w - vehicle_xy_w;  // eq. (3)
  const double dt = std::max(0.0, dt_s);
  auto correction = [&](const Eigen::Vector2d& integral, bool& limited) {
    Eigen::Vector2d i_part = params_.ki_per_s * integral;
    limitNorm(i_part, params_.max_integral_m);
    Eigen::Vector2d c = params_.kp * e + i_part;  // eq. (4), the two correction terms
    limited = limitNorm(c, params_.max_correction_m);
    return c;
  };
  // Tentative integration, then the integral clamp.
  Eigen::Vector2d integral = integral_m_s_ + e * dt;
  if (params_.ki_per_s > 0.0) {
    const double max_int = params_.max_integral_m / params_.ki_per_s;
    limitNorm(integral, max_int);
  }
  bool limited = false;
  Eigen::Vector2d c = correction(integral, limited);
  // Conditional integration: while the output limit is active and the error pushes further into
  // it, keep the previous integral.
  if (limited && e.dot(c) > 0.0) {
    integral = integral_m_s_;
    c = correction(integral, limited);
  }
  integral_m_s_ = integral;
  Eigen::Vector2d sp = pad_xy_w + c;  // eq. (4)
  Eigen::Vector2d offset = sp - vehicle_xy_w;
  const bool offset_limited = limitNorm(offset, params_.max_setpoint_offset_m);
  saturated_ = limited || offset_limited;
  return vehicle_xy_w + offset;
}

GustFeedForward::GustFeedForward(const GustFeedForwardParams& params) : params_(params) {
  params_.validate();
}

void GustFeedForward::reset() {
  restart();
  missing_velocity_.reset();
}

void GustFeedForward::restart() {
  primed_ = false;
  v_.setZero();
  d_.setZero();
  P_.setZero();
  u_.setZero();
  az_lp1_ = az_lp2_ = 0.0;
  slow_.setZero();
  offset_w_.setZero();
}

double GustFeedForward::disturbanceStd_mps2() const { return std::sqrt(std::max(0.0, P_(1, 1))); }

void GustFeedForward::update(double stamp_s, const Eigen::Vector3d& position_w,
                             const Eigen::Vector3d& velocity_w, const Eigen::Quaterniond& q_wb) {
  constexpr double kGravity_mps2 = 9.81;
  constexpr double kAzTau_s = 0.1;  // low-pass of the vertical acceleration (thrust magnitude)
  constexpr double kModelStd_mps2 = 0.05;  // the velocity model's own error (white)
  if (!std::isfinite(stamp_s) || !position_w.allFinite() || !velocity_w.allFinite() ||
      !q_wb.coeffs().allFinite() || q_wb.norm() < 0.5) {
    restart();
    return;
  }
  // An odometry without its twist: exactly zero while the position moves (see laws.h).
  if (missing_velocity_.update(position_w, velocity_w)) {
    restart();
    return;
  }
  const Eigen::Vector3d z_b = q_wb.normalized() * Eigen::Vector3d::UnitZ();
  if (z_b.z() < 0.5) {  // tilted over 60 deg: no thrust model; start again once level
    restart();
    return;
  }
  const double dt = stamp_s - last_stamp_s_;
  if (primed_ && dt == 0.0) return;  // the same state again
  if (!primed_ || dt < 0.0 || dt > params_.max_gap_s) {
    restart();
    primed_ = true;
    last_stamp_s_ = stamp_s;
    last_velocity_w_ = velocity_w;
    v_ = velocity_w.head<2>();
    P_ << params_.velocity_noise_mps * params_.velocity_noise_mps, 0.0, 0.0,
        params_.disturbance_std_mps2 * params_.disturbance_std_mps2;
    u_ = kGravity_mps2 * z_b.head<2>() / z_b.z();
    return;
  }
  // The thrust's magnitude from the vertical acceleration (low-passed: it is a derivative).
  const double k_az = dt / (kAzTau_s + dt);
  az_lp1_ += k_az * ((velocity_w.z() - last_velocity_w_.z()) / dt - az_lp1_);
  az_lp2_ += k_az * (az_lp1_ - az_lp2_);
  last_stamp_s_ = stamp_s;
  last_velocity_w_ = velocity_w;
  // Predict over dt with the thrust acceleration of the last state.
  const double phi = std::exp(-dt / params_.disturbance_tau_s);
  Eigen::Matrix2d F;
  F << 1.0, dt, 0.0, phi;
  v_ += dt * (u_ + d_);
  d_ *= phi;
  Eigen::Matrix2d Q = Eigen::Matrix2d::Zero();
  Q(0, 0) = (kModelStd_mps2 * dt) * (kModelStd_mps2 * dt);
  Q(1, 1) = params_.disturbance_std_mps2 * params_.disturbance_std_mps2 * (1.0 - phi * phi);
  P_ = F * P_ * F.transpose() + Q;
  // Update with the measured velocity (the same gain on both axes).
  const double S = P_(0, 0) + params_.velocity_noise_mps * params_.velocity_noise_mps;
  const Eigen::Vector2d K = P_.col(0) / S;
  const Eigen::Vector2d innovation = velocity_w.head<2>() - v_;
  v_ += K(0) * innovation;
  d_ += K(1) * innovation;
  P_ -= K * P_.row(0);
  limitNorm(d_, params_.max_accel_mps2);
  u_ = (kGravity_mps2 + az_lp2_) * z_b.head<2>() / z_b.z();
  slow_ += dt / (params_.washout_tau_s + dt) * (d_ - slow_);
  offset_w_ = -params_.compliance_s2 * (d_ - slow_);
  limitNorm(offset_w_, params_.max_offset_m);
}

double descentRate(const VerticalParams& params, double height_m) {
  return -std::clamp(params.descent_gain_per_s * height_m, params.min_descent_mps,
                     params.max_descent_mps);
}

VerticalCommand verticalVelocity(const VerticalParams& params, double height_m,
                                 double rel_velocity_mps) {
  VerticalCommand cmd;
  cmd.descent_rate_mps = descentRate(params, height_m);
  const double e_vz = cmd.descent_rate_mps - rel_velocity_mps;
  const double v = cmd.descent_rate_mps + params.kp_velocity * e_vz;  // eq. (5)
  cmd.velocity_mps = std::clamp(v, -params.max_down_speed_mps, params.max_up_speed_mps);
  return cmd;
}

double verticalSetpoint(const VerticalParams& params, double previous_setpoint_z_m,
                        double vehicle_z_m, double velocity_mps, double dt_s) {
  const double p = previous_setpoint_z_m + velocity_mps * std::max(0.0, dt_s);  // eq. (6)
  return std::clamp(p, vehicle_z_m - params.max_lead_m, vehicle_z_m + params.max_lead_m);
}

InspectionPattern::InspectionPattern(const InspectionParams& params) : params_(params) {
  params_.validate();
}

void InspectionPattern::reset(double theta0_rad) {
  theta0_rad_ = theta0_rad;
  theta_rad_ = 0.0;
}

double InspectionPattern::radius_m() const {
  return params_.start_radius_m + params_.radius_step_m * theta_rad_ / (2.0 * M_PI);
}

int InspectionPattern::revolutions() const {
  return static_cast<int>(std::floor(theta_rad_ / (2.0 * M_PI)));
}

Eigen::Vector2d InspectionPattern::offset() const {
  const double a = theta0_rad_ + theta_rad_;
  return radius_m() * Eigen::Vector2d(std::cos(a), std::sin(a));
}

Eigen::Vector2d InspectionPattern::step(double dt_s) {
  const double dt = std::max(0.0, dt_s);
  // Arc length speed * dt along the spiral; near r = 0 the spiral's own growth dominates:
  // ds^2 = (r^2 + (dr/dtheta)^2) dtheta^2.
  const double drdtheta = params_.radius_step_m / (2.0 * M_PI);
  const double r = radius_m();
  theta_rad_ += params_.speed_mps * dt / std::sqrt(r * r + drdtheta * drdtheta);
  if (radius_m() > params_.max_radius_m) theta_rad_ = 0.0;
  return offset();
}

}  // namespace deckland
