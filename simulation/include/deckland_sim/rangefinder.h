#pragma once
/// \file
/// \brief The downward ultrasonic rangefinder (HC-SR04-like): rays in a cone, the nearest echo
/// wins; Gaussian noise, spikes and dropouts; and, each switched by its own key of the scenario's
/// `rangefinder:` section, what a real sonar adds: no echo off a surface tilted too far from the
/// beam (specular reflection), a ping cycle that limits the rate, a reading taken while the sound
/// travels, long readings where the beam straddles an edge (multipath), and a scale error from
/// the air's temperature (the speed of sound).

#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <optional>
#include <random>

#include "deckland_sim/scenario.h"

namespace deckland::sim {

/// One rangefinder reading as the driver reports it (sensor_msgs/Range-like).
struct RangeReading {
  double stamp_s = 0;  ///< capture time
  double range_m = 0;  ///< 0 or max_m when there was no echo (RangefinderConfig::no_echo)
  double min_m = 0, max_m = 0;
};

/// What a ray meets first.
struct RayHit {
  double distance_m = -1.0;  ///< along the ray, m; negative when nothing is hit
  Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();  ///< the surface's normal there (world)
};

/// The speed of sound in dry air at `temperature_c` degrees Celsius, m/s.
double speedOfSoundMps(double temperature_c);

class Rangefinder {
 public:
  /// The first hit of a ray from a point to a point.
  using RayCast = std::function<RayHit(const Eigen::Vector3d& from_w, const Eigen::Vector3d& to_w)>;

  /// Draws the run's air temperature (air_temperature_std_c) from its own stream of `seed`.
  Rangefinder(const RangefinderConfig& cfg, std::uint64_t seed);

  /// A reading at time t, or none when the ping cycle (ping_period_s) is not over yet.
  /// \param wMb body pose; the sensor sits at cfg.position_b and looks along base_link's -z.
  std::optional<RangeReading> ping(double t_s, const Eigen::Isometry3d& wMb, const RayCast& cast);
  /// A reading at time t whatever the ping cycle.
  RangeReading measure(double t_s, const Eigen::Isometry3d& wMb, const RayCast& cast);

  /// The noiseless distance of the nearest surface in the cone, or a negative value (nothing);
  /// the geometry alone (no incidence limit, no multipath).
  double trueRange(const Eigen::Isometry3d& wMb, const RayCast& cast) const;

  double noEchoValue() const;
  /// The run's air temperature, degrees Celsius, and the factor it scales the readings by.
  double airTemperatureC() const { return air_temperature_c_; }
  double scale() const { return scale_; }

 private:
  struct Echoes {
    double nearest_m = -1.0;   ///< nearest echo within the incidence limit; negative: none
    double farthest_m = -1.0;  ///< farthest echo within the incidence limit
    bool straddles = false;    ///< some rays hit and some did not, or hit far apart (an edge)
  };
  Echoes echoes(const Eigen::Isometry3d& wMb, const RayCast& cast, bool incidence) const;

  RangefinderConfig cfg_;
  std::mt19937_64 rng_;
  double air_temperature_c_ = 20.0;
  double scale_ = 1.0;
  double last_ping_s_ = -1e300;
  double last_true_m_ = -1.0;  ///< the last reading's echo distance (the range's rate), m
  double last_true_s_ = 0.0;
};

}  // namespace deckland::sim
