#include "deckland_sim/sensors.h"

#include <algorithm>
#include <cmath>

namespace deckland::sim {

std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream) {
  // splitmix64 of (seed, stream): well-separated streams from consecutive seeds.
  std::uint64_t z =
      seed * 0x9E3779B97F4A7C15ULL + stream * 0xD1B54A32D192ED03ULL + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Accelerometer::Accelerometer(const ImuConfig& cfg, std::uint64_t seed) : cfg_(cfg), rng_(seed) {
  std::normal_distribution<double> n(0.0, 1.0);
  bias_ = cfg_.bias_mps2 * Eigen::Vector3d(n(rng_), n(rng_), n(rng_));
}

ImuSample Accelerometer::measure(double t_s, const QuadTruth& truth) {
  Eigen::Vector3d a_w = Eigen::Vector3d::Zero();
  if (last_t_ >= 0 && t_s > last_t_) a_w = (truth.velocity_w - last_v_w_) / (t_s - last_t_);
  last_t_ = t_s;
  last_v_w_ = truth.velocity_w;
  std::normal_distribution<double> n(0.0, cfg_.noise_mps2);
  ImuSample s;
  s.stamp_s = t_s;
  s.specific_force_b = truth.q_wb.conjugate() * (a_w + Eigen::Vector3d(0, 0, 9.81)) + bias_ +
                       Eigen::Vector3d(n(rng_), n(rng_), n(rng_));
  return s;
}

VesselGps::VesselGps(const VesselConfig& cfg, std::uint64_t seed) : cfg_(cfg), rng_(seed) {}

AnnouncedPad VesselGps::measure(double t_s, const DeckState& deck) {
  std::normal_distribution<double> n01(0.0, 1.0);
  const double tau = 60.0;
  const double dt = last_t_ < 0 ? 0.0 : t_s - last_t_;
  const double a = std::exp(-dt / tau), s = cfg_.gps_noise_m;
  if (last_t_ < 0)
    err_ = Eigen::Vector2d(s * n01(rng_), s * n01(rng_));
  else
    err_ = a * err_ + std::sqrt(1 - a * a) * s * Eigen::Vector2d(n01(rng_), n01(rng_));
  last_t_ = t_s;
  AnnouncedPad p;
  p.stamp_s = t_s;
  p.position_w = deck.wMd.translation().head<2>() + cfg_.pad_offset_m + err_;
  return p;
}

}  // namespace deckland::sim
