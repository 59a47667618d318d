#include "deckland/estimation/pad_motion.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

#include "config/config_checks.h"
#include "config/landing_tables.h"
#include "deckland/input_error.h"

namespace deckland {

namespace {
// Stamps within this of the last update count as the same time (no propagation), s.
constexpr double kStampEps = 1e-9;
}  // namespace

std::string toString(PadSearch search) {
  switch (search) {
    case PadSearch::kPredicted:
      return "predicted";
    case PadSearch::kLastSeen:
      return "last_seen";
  }
  return "unknown";
}

void PadMotionConfig::validate() const { detail::checkRanges(*this); }

double PadMotionPrediction::position_std_m() const {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(position_cov_m2, Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

// --- ConstantVelocityFilter ----------------------------------------------------------------------

ConstantVelocityFilter::ConstantVelocityFilter(double accel_noise_mps2)
    : q_(accel_noise_mps2 * accel_noise_mps2) {}

void ConstantVelocityFilter::start(double stamp_s, const Eigen::Vector2d& xy_w,
                                   double position_std_m, const Eigen::Vector2d& v_w,
                                   double velocity_std_mps) {
  started_ = true;
  t_s_ = stamp_s;
  x_ << xy_w, v_w;
  P_.setZero();
  P_.topLeftCorner<2, 2>() = position_std_m * position_std_m * Eigen::Matrix2d::Identity();
  P_.bottomRightCorner<2, 2>() = velocity_std_mps * velocity_std_mps * Eigen::Matrix2d::Identity();
}

void ConstantVelocityFilter::propagate(double dt, Vector4& x, Matrix4& P) const {
  if (!(dt > 0.0)) return;
  Matrix4 F = Matrix4::Identity();
  F.topRightCorner<2, 2>() = dt * Eigen::Matrix2d::Identity();
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  Matrix4 Q;
  Q << q_ * dt * dt * dt / 3.0 * I, q_ * dt * dt / 2.0 * I, q_ * dt * dt / 2.0 * I, q_ * dt * I;
  x = F * x;
  P = F * P * F.transpose() + Q;
}

Eigen::Vector2d ConstantVelocityFilter::innovation(double stamp_s, const Eigen::Vector2d& xy_w,
                                                   Eigen::Matrix2d* position_cov_m2) const {
  Vector4 x = x_;
  Matrix4 P = P_;
  propagate(stamp_s - t_s_, x, P);
  if (position_cov_m2) *position_cov_m2 = P.topLeftCorner<2, 2>();
  return xy_w - x.head<2>();
}

double ConstantVelocityFilter::mahalanobis2(double stamp_s, const Eigen::Vector2d& xy_w,
                                            double std_m) const {
  Eigen::Matrix2d P_xy;
  const Eigen::Vector2d nu = innovation(stamp_s, xy_w, &P_xy);
  const Eigen::Matrix2d S = P_xy + std_m * std_m * Eigen::Matrix2d::Identity();
  return nu.dot(S.inverse() * nu);
}

void ConstantVelocityFilter::update(double stamp_s, const Eigen::Vector2d& xy_w, double std_m) {
  propagate(stamp_s - t_s_, x_, P_);
  t_s_ = std::max(t_s_, stamp_s);
  const Eigen::Vector2d nu = xy_w - x_.head<2>();
  const Eigen::Matrix2d S = P_.topLeftCorner<2, 2>() + std_m * std_m * Eigen::Matrix2d::Identity();
  const Eigen::Matrix<double, 4, 2> K = P_.leftCols<2>() * S.inverse();
  x_ += K * nu;
  // Joseph form keeps P symmetric positive semi-definite.
  Eigen::Matrix<double, 2, 4> H = Eigen::Matrix<double, 2, 4>::Zero();
  H.leftCols<2>().setIdentity();
  const Matrix4 IKH = Matrix4::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + std_m * std_m * K * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

PadMotionPrediction ConstantVelocityFilter::predict(double stamp_s) const {
  PadMotionPrediction p;
  if (!started_ || !std::isfinite(stamp_s)) return p;
  Vector4 x = x_;
  Matrix4 P = P_;
  propagate(stamp_s - t_s_, x, P);
  p.valid = true;
  p.stamp_s = stamp_s;
  p.position_w = x.head<2>();
  p.velocity_w = x.tail<2>();
  p.position_cov_m2 = P.topLeftCorner<2, 2>();
  p.velocity_cov_m2ps2 = P.bottomRightCorner<2, 2>();
  return p;
}

// --- PadMotionEstimator --------------------------------------------------------------------------

PadMotionEstimator::PadMotionEstimator(const PadMotionConfig& config)
    : config_(config), pad_(config.accel_noise_mps2), gps_(config.gps_accel_noise_mps2) {
  config_.validate();
}

void PadMotionEstimator::reset() {
  pad_.reset();
  gps_.reset();
  yaw_.clear();
  turn_rate_radps_ = 0.0;
  turning_ = false;
  outliers_ = 0;
  restarts_ = 0;
}

void PadMotionEstimator::startPad(double stamp_s, const Eigen::Vector2d& xy_w, double std_m) {
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  double v_std = config_.initial_speed_std_mps;
  const PadMotionPrediction g = gps_.predict(stamp_s);
  if (g.valid) {  // the vessel's velocity from its GPS, with its own uncertainty
    v = g.velocity_w;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(g.velocity_cov_m2ps2,
                                                            Eigen::EigenvaluesOnly);
    v_std = std::min(v_std, std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff())));
    v_std = std::max(v_std, 0.05);
  }
  pad_.start(stamp_s, xy_w, std_m, v, v_std);
  outliers_ = 0;
}

bool PadMotionEstimator::addPad(double stamp_s, const Eigen::Vector2d& xy_w,
                                double position_std_m) {
  if (!std::isfinite(stamp_s) || !xy_w.allFinite() || !std::isfinite(position_std_m) ||
      position_std_m < 0.0) {
    return false;
  }
  const double own_std_m = std::max(position_std_m, config_.min_pad_std_m);
  const double std_m = own_std_m;
  if (!pad_.started()) {
    startPad(stamp_s, xy_w, std_m);
    return true;
  }
  if (stamp_s < pad_.lastStamp() - kStampEps) return false;  // out of order
  if (stamp_s - pad_.lastStamp() > config_.reset_gap_s) {
    ++restarts_;
    startPad(stamp_s, xy_w, std_m);
    return true;
  }
  if (pad_.mahalanobis2(stamp_s, xy_w, std_m) > config_.gate_chi2) {
    if (++outliers_ >= config_.max_outliers) {
      ++restarts_;
      startPad(stamp_s, xy_w, std_m);
      return true;
    }
    return false;
  }
  outliers_ = 0;
  pad_.update(stamp_s, xy_w, std_m);
  return true;
}

bool PadMotionEstimator::addApproximate(double stamp_s, const Eigen::Vector2d& xy_w) {
  if (!std::isfinite(stamp_s) || !xy_w.allFinite()) return false;
  if (!gps_.started() || stamp_s - gps_.lastStamp() > config_.reset_gap_s) {
    gps_.start(stamp_s, xy_w, config_.gps_noise_m, Eigen::Vector2d::Zero(),
               config_.initial_speed_std_mps);
    return true;
  }
  if (stamp_s < gps_.lastStamp() - kStampEps) return false;
  gps_.update(stamp_s, xy_w, config_.gps_noise_m);
  return true;
}

bool PadMotionEstimator::addPad(double stamp_s, const Eigen::Vector2d& xy_w, double position_std_m,
                                double yaw_rad) {
  if (!std::isfinite(yaw_rad)) return false;
  if (!addPad(stamp_s, xy_w, position_std_m)) return false;
  addYaw(stamp_s, yaw_rad);
  return true;
}

void PadMotionEstimator::addYaw(double stamp_s, double yaw_rad) {
  if (!yaw_.empty() && stamp_s - yaw_.back().first > config_.reset_gap_s) yaw_.clear();
  double unwrapped = yaw_rad;
  if (!yaw_.empty()) {  // the nearest of yaw + 2 pi k to the previous sample
    const double prev = yaw_.back().second;
    unwrapped = prev + std::remainder(yaw_rad - prev, 2.0 * M_PI);
  }
  if (!yaw_.empty() && stamp_s <= yaw_.back().first) return;
  yaw_.emplace_back(stamp_s, unwrapped);
  while (!yaw_.empty() && yaw_.front().first < stamp_s - config_.turn_window_s) yaw_.pop_front();
  // Least-squares slope of yaw against time.
  turning_ = false;
  turn_rate_radps_ = 0.0;
  const double span = yaw_.back().first - yaw_.front().first;
  if (yaw_.size() < 10 || span < config_.turn_window_s / 3.0) return;
  double mt = 0.0, my = 0.0;
  for (const auto& s : yaw_) {
    mt += s.first;
    my += s.second;
  }
  mt /= static_cast<double>(yaw_.size());
  my /= static_cast<double>(yaw_.size());
  double stt = 0.0, sty = 0.0;
  for (const auto& s : yaw_) {
    stt += (s.first - mt) * (s.first - mt);
    sty += (s.first - mt) * (s.second - my);
  }
  if (!(stt > 0.0)) return;
  turn_rate_radps_ = sty / stt;
  turning_ = std::abs(turn_rate_radps_) >= config_.min_turn_rate_dps * M_PI / 180.0;
}

PadMotionPrediction PadMotionEstimator::predict(double stamp_s) const {
  PadMotionPrediction p = pad_.predict(stamp_s);
  const double dt = stamp_s - pad_.lastStamp();
  if (!p.valid || !turning_ || dt <= 0.0) return p;
  // A coordinated turn from the last update (see the file comment); covariance as predicted.
  const PadMotionPrediction last = pad_.predict(pad_.lastStamp());
  const double w = turn_rate_radps_, th = w * dt;
  const double s = std::sin(th), c = std::cos(th);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  Eigen::Matrix2d M;
  M << s, c - 1.0, 1.0 - c, s;
  p.velocity_w = R * last.velocity_w;
  p.position_w = last.position_w + (M / w) * last.velocity_w;
  return p;
}

PadMotionPrediction PadMotionEstimator::predictApproximate(double stamp_s) const {
  return gps_.predict(stamp_s);
}

}  // namespace deckland
