#include "deckland_sim/navigation.h"

#include <cmath>

#include "deckland_sim/sensors.h"

namespace deckland::sim {

namespace {
constexpr double kDeg = M_PI / 180;
// Streams of the navigation model's own processes, derived from its seed.
constexpr std::uint64_t kGlitchStream = 1, kBaroStream = 2, kAttitudeStream = 3;

GlitchConfig glitchConfig(const StateEstimateConfig& c) {
  GlitchConfig g;
  g.rate_per_min = c.glitch_rate_per_min;
  g.step_m = c.glitch_m;
  g.absorb_s = c.glitch_absorb_s;
  g.recover_s = c.glitch_recover_s;
  return g;
}
}  // namespace

NavigationModel::NavigationModel(const StateEstimateConfig& cfg, std::uint64_t seed)
    : cfg_(cfg),
      rng_(seed),
      glitch_rng_(streamSeed(seed, kGlitchStream)),
      baro_rng_(streamSeed(seed, kBaroStream)),
      smooth_bias_(cfg.bias_m, cfg.bias_tau_s),
      baro_(cfg.baro_drift_m, cfg.baro_tau_s),
      glitches_(glitchConfig(cfg), glitch_rng_) {
  std::mt19937_64 attitude_rng(streamSeed(seed, kAttitudeStream));
  std::normal_distribution<double> n01(0.0, 1.0);
  const double roll = cfg_.attitude_bias_deg * kDeg * n01(attitude_rng);
  const double pitch = cfg_.attitude_bias_deg * kDeg * n01(attitude_rng);
  const double yaw = cfg_.yaw_bias_deg * kDeg * n01(attitude_rng);
  attitude_bias_rad_ = Eigen::Vector3d(roll, pitch, yaw);
  q_bias_w_ = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

void NavigationModel::advanceErrors(double t_s) {
  // The bias and the white noise: the draws, and their order, of the state estimate of old.
  std::normal_distribution<double> n01(0.0, 1.0);
  auto vec = [&](double s) { return Eigen::Vector3d(s * n01(rng_), s * n01(rng_), s * n01(rng_)); };
  if (cfg_.bias_m > 0 && cfg_.bias_model == "first_order") {
    // The plain Gauss-Markov process: its white increments have no rate, the velocity estimate
    // stays unbiased (inconsistent; kept to reproduce older campaigns).
    const double dt = last_t_ < 0 ? 0.0 : t_s - last_t_;
    const double a = std::exp(-dt / cfg_.bias_tau_s);
    if (last_t_ < 0)
      bias_ = vec(cfg_.bias_m);
    else
      bias_ = a * bias_ + vec(cfg_.bias_m * std::sqrt(1 - a * a));
    bias_rate_.setZero();
  } else if (cfg_.bias_m > 0) {
    smooth_bias_.advance(t_s, rng_, n01);
    bias_ = smooth_bias_.value();
    bias_rate_ = smooth_bias_.rate();
  }
  last_t_ = t_s;
  position_noise_ = vec(cfg_.position_noise_m);
  velocity_noise_ = vec(cfg_.velocity_noise_mps);
  const Eigen::Vector3d rot = vec(cfg_.attitude_noise_deg * kDeg);
  q_noise_b_ = Eigen::Quaterniond(
      Eigen::AngleAxisd(rot.norm(), rot.norm() > 0 ? rot.normalized() : Eigen::Vector3d::UnitZ()));
  glitches_.advance(t_s, glitch_rng_);
  if (cfg_.baro_drift_m > 0) {
    std::normal_distribution<double> nb(0.0, 1.0);
    baro_.advance(t_s, baro_rng_, nb);
  }
}

QuadState NavigationModel::delayedTruth(double t_s) const {
  const double target = t_s - cfg_.delay_s;
  const auto& a = history_.front();
  if (history_.size() < 2 || target <= a.first) return a.second;
  const auto& b = history_[1];
  const double w = (target - a.first) / (b.first - a.first);
  QuadState x = b.second;
  x.position_w = a.second.position_w + w * (b.second.position_w - a.second.position_w);
  x.velocity_w = a.second.velocity_w + w * (b.second.velocity_w - a.second.velocity_w);
  x.q_wb = a.second.q_wb.slerp(w, b.second.q_wb);
  return x;
}

void NavigationModel::step(double t_s, const QuadTruth& truth, bool output) {
  now_s_ = t_s;
  if (cfg_.delay_s > 0) {
    history_.emplace_back(t_s, truth);
    // Keep the newest sample at or before t - delay_s, and everything after it.
    while (history_.size() > 2 && history_[1].first <= t_s - cfg_.delay_s) history_.pop_front();
  }
  if (output) advanceErrors(t_s);
  const QuadState d = cfg_.delay_s > 0 ? delayedTruth(t_s) : truth;
  estimate_.position_w = d.position_w + positionError() + position_noise_;
  const Eigen::Vector3d error_rate =
      bias_rate_ + glitches_.rate() + Eigen::Vector3d(0, 0, baro_.rate().z());
  estimate_.velocity_w = d.velocity_w + error_rate + velocity_noise_;
  Eigen::Quaterniond q = d.q_wb;
  if (!attitude_bias_rad_.isZero()) q = q_bias_w_ * q;
  estimate_.q_wb = (q * q_noise_b_).normalized();
  estimate_.omega_b = truth.omega_b;
}

VehicleState NavigationModel::vehicleState() const {
  VehicleState s;
  s.stamp_s = now_s_;
  s.position_w = estimate_.position_w;
  s.velocity_w = estimate_.velocity_w;
  s.q_wb = estimate_.q_wb;
  return s;
}

}  // namespace deckland::sim
