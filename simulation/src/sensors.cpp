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

Rangefinder::Rangefinder(const RangefinderConfig& cfg, std::uint64_t seed)
    : cfg_(cfg), rng_(seed) {}

double Rangefinder::noEchoValue() const { return cfg_.no_echo == "zero" ? 0.0 : cfg_.max_m; }

double Rangefinder::trueRange(const Eigen::Isometry3d& wMb, const RayCast& cast) const {
  const Eigen::Vector3d origin = wMb * cfg_.position_b;
  const Eigen::Matrix3d R = wMb.linear();
  // The axis and two rings (half and full half-angle) of 8 rays each.
  const double half = 0.5 * cfg_.cone_deg * M_PI / 180;
  double best = -1;
  auto ray = [&](double polar, double azimuth) {
    const Eigen::Vector3d d_b(std::sin(polar) * std::cos(azimuth),
                              std::sin(polar) * std::sin(azimuth), -std::cos(polar));
    const Eigen::Vector3d to = origin + (R * d_b) * cfg_.max_m;
    const double d = cast(origin, to);
    if (d >= 0 && (best < 0 || d < best)) best = d;
  };
  ray(0, 0);
  if (half > 0) {
    for (int ring = 1; ring <= 2; ++ring)
      for (int k = 0; k < 8; ++k) ray(half * ring / 2.0, (k + 0.5 * ring) * M_PI / 4);
  }
  return best;
}

RangeReading Rangefinder::measure(double t_s, const Eigen::Isometry3d& wMb, const RayCast& cast) {
  RangeReading r;
  r.stamp_s = t_s;
  r.min_m = cfg_.min_m;
  r.max_m = cfg_.max_m;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  // Draw every variate every time, so that the streams do not depend on the geometry.
  const double u_drop = u01(rng_), u_spike = u01(rng_), u_val = u01(rng_), noise = n01(rng_);
  const double d = trueRange(wMb, cast);
  if (d < 0 || u_drop < cfg_.dropout_prob) {
    r.range_m = noEchoValue();
  } else if (u_spike < cfg_.spike_prob) {
    r.range_m = cfg_.min_m + u_val * (cfg_.max_m - cfg_.min_m);
  } else {
    r.range_m = std::clamp(d + cfg_.noise_m * noise, cfg_.min_m, cfg_.max_m);
  }
  return r;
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
