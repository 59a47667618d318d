#include "deckland_sim/rangefinder.h"

#include <algorithm>
#include <cmath>

namespace deckland::sim {

namespace {
/// Echoes of one ping further apart than this are taken as a beam across an edge, m.
constexpr double kEdgeSpread_m = 0.2;
/// The temperature a sonar's driver converts the echo's time at (343 m/s), degrees Celsius.
constexpr double kDriverTemperature_c = 20.0;
/// The range's rate is taken from readings at most this far apart, s.
constexpr double kMaxRateGap_s = 0.2;
}  // namespace

double speedOfSoundMps(double temperature_c) {
  return 331.3 * std::sqrt(1.0 + temperature_c / 273.15);
}

Rangefinder::Rangefinder(const RangefinderConfig& cfg, std::uint64_t seed)
    : cfg_(cfg), rng_(seed), air_temperature_c_(cfg.air_temperature_c) {
  if (cfg_.air_temperature_std_c > 0) {
    // Its own stream, so that the readings' draws stay those of a run without it.
    std::mt19937_64 air(seed ^ 0xA5A5A5A5DEADBEEFULL);
    std::normal_distribution<double> n01(0.0, 1.0);
    air_temperature_c_ =
        std::clamp(cfg_.air_temperature_c + cfg_.air_temperature_std_c * n01(air), -40.0, 60.0);
  }
  // The echo returns after 2 d / c(T); the driver converts it at c(20 C).
  scale_ = speedOfSoundMps(kDriverTemperature_c) / speedOfSoundMps(air_temperature_c_);
}

double Rangefinder::noEchoValue() const { return cfg_.no_echo == "zero" ? 0.0 : cfg_.max_m; }

Rangefinder::Echoes Rangefinder::echoes(const Eigen::Isometry3d& wMb, const RayCast& cast,
                                        bool incidence) const {
  const Eigen::Vector3d origin = wMb * cfg_.position_b;
  const Eigen::Matrix3d R = wMb.linear();
  const double cos_max = std::cos(cfg_.max_incidence_deg * M_PI / 180);
  // The axis and two rings (half and full half-angle) of 8 rays each.
  const double half = 0.5 * cfg_.cone_deg * M_PI / 180;
  Echoes e;
  int hits = 0, rays = 0;
  auto ray = [&](double polar, double azimuth) {
    ++rays;
    const Eigen::Vector3d d_b(std::sin(polar) * std::cos(azimuth),
                              std::sin(polar) * std::sin(azimuth), -std::cos(polar));
    const Eigen::Vector3d d_w = R * d_b;
    const RayHit h = cast(origin, origin + d_w * cfg_.max_m);
    if (h.distance_m < 0) return;
    // Specular: a surface turned too far from the ray sends its echo elsewhere.
    if (incidence && cfg_.max_incidence_deg < 90 && std::abs(h.normal_w.dot(d_w)) < cos_max) return;
    ++hits;
    if (e.nearest_m < 0 || h.distance_m < e.nearest_m) e.nearest_m = h.distance_m;
    e.farthest_m = std::max(e.farthest_m, h.distance_m);
  };
  ray(0, 0);
  if (half > 0) {
    for (int ring = 1; ring <= 2; ++ring)
      for (int k = 0; k < 8; ++k) ray(half * ring / 2.0, (k + 0.5 * ring) * M_PI / 4);
  }
  e.straddles = hits > 0 && (hits < rays || e.farthest_m - e.nearest_m > kEdgeSpread_m);
  return e;
}

double Rangefinder::trueRange(const Eigen::Isometry3d& wMb, const RayCast& cast) const {
  return echoes(wMb, cast, false).nearest_m;
}

std::optional<RangeReading> Rangefinder::ping(double t_s, const Eigen::Isometry3d& wMb,
                                              const RayCast& cast) {
  if (cfg_.ping_period_s > 0 && t_s < last_ping_s_ + cfg_.ping_period_s - 1e-9) return std::nullopt;
  last_ping_s_ = t_s;
  return measure(t_s, wMb, cast);
}

RangeReading Rangefinder::measure(double t_s, const Eigen::Isometry3d& wMb, const RayCast& cast) {
  RangeReading r;
  r.stamp_s = t_s;
  r.min_m = cfg_.min_m;
  r.max_m = cfg_.max_m;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  // Draw every variate every time, so that the streams do not depend on the geometry (and one
  // more with multipath on).
  const double u_drop = u01(rng_), u_spike = u01(rng_), u_val = u01(rng_), noise = n01(rng_);
  const double u_multipath = cfg_.multipath_prob > 0 ? u01(rng_) : 1.0;
  const Echoes e = echoes(wMb, cast, true);
  double d = e.nearest_m;
  if (d >= 0 && e.straddles && u_multipath < cfg_.multipath_prob) d = e.farthest_m;
  if (d >= 0 && cfg_.time_of_flight) {
    // The ping met the surface d / c before its echo returned (the reading's stamp): the range
    // then, from its rate over the last readings.
    const double dt = t_s - last_true_s_;
    const double rate = last_true_m_ >= 0 && dt > 0 && dt <= kMaxRateGap_s
                            ? (e.nearest_m - last_true_m_) / dt
                            : 0.0;
    last_true_m_ = e.nearest_m;
    last_true_s_ = t_s;
    d -= rate * d / speedOfSoundMps(air_temperature_c_);
  }
  if (d < 0 || u_drop < cfg_.dropout_prob) {
    r.range_m = noEchoValue();
  } else if (u_spike < cfg_.spike_prob) {
    r.range_m = cfg_.min_m + u_val * (cfg_.max_m - cfg_.min_m);
  } else {
    r.range_m = std::clamp(d * scale_ + cfg_.noise_m * noise, cfg_.min_m, cfg_.max_m);
  }
  return r;
}

}  // namespace deckland::sim
