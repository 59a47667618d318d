#pragma once
/// \file
/// \brief Sensor models: the ultrasonic rangefinder, the accelerometer and the vessel's GPS (the
/// announced pad position); the autopilot's state estimate is navigation.h's. Each has its own
/// random stream derived from the run's seed.

#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <random>

#include "deckland/types.h"
#include "deckland_sim/autopilot.h"
#include "deckland_sim/scenario.h"
#include "deckland_sim/sea.h"

namespace deckland::sim {

/// One rangefinder reading as the driver reports it (sensor_msgs/Range-like).
struct RangeReading {
  double stamp_s = 0;  ///< capture time
  double range_m = 0;  ///< 0 or max_m when there was no echo (RangefinderConfig::no_echo)
  double min_m = 0, max_m = 0;
};

/// HC-SR04-like sonar: rays in a cone, the nearest echo wins; Gaussian noise, spikes, dropouts.
class Rangefinder {
 public:
  /// Distance along a ray from a point to a point (m), negative when nothing is hit.
  using RayCast = std::function<double(const Eigen::Vector3d& from_w, const Eigen::Vector3d& to_w)>;

  Rangefinder(const RangefinderConfig& cfg, std::uint64_t seed);

  /// A reading at time t.
  /// \param wMb body pose; the sensor sits at cfg.position_b and looks along base_link's -z.
  RangeReading measure(double t_s, const Eigen::Isometry3d& wMb, const RayCast& cast);

  /// The noiseless distance of the nearest echo in the cone, or a negative value (no echo).
  double trueRange(const Eigen::Isometry3d& wMb, const RayCast& cast) const;

  double noEchoValue() const;

 private:
  RangefinderConfig cfg_;
  std::mt19937_64 rng_;
};

/// One accelerometer sample: specific force in base_link (a - g, so +9.81 up at hover), m/s^2.
struct ImuSample {
  double stamp_s = 0;
  Eigen::Vector3d specific_force_b = Eigen::Vector3d::Zero();
};

/// One report of the autopilot's collective thrust relative to hover (1 = hover).
struct ThrustSample {
  double stamp_s = 0;
  double thrust_ratio = 0;
};

/// The accelerometer: the mean acceleration over each sample period from the body's velocity
/// change (an IMU integrates; a contact that stops the quad within a physics step shows as a
/// spike), rotated into base_link, minus gravity, plus a per-run constant bias and white noise.
class Accelerometer {
 public:
  Accelerometer(const ImuConfig& cfg, std::uint64_t seed);
  ImuSample measure(double t_s, const QuadTruth& truth);

 private:
  ImuConfig cfg_;
  std::mt19937_64 rng_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_v_w_ = Eigen::Vector3d::Zero();
  double last_t_ = -1;
};

/// The pad position announced by the vessel (its GPS), in the map frame.
struct AnnouncedPad {
  double stamp_s = 0;
  Eigen::Vector2d position_w = Eigen::Vector2d::Zero();  ///< m
};

/// Vessel GPS: the true pad centre plus a constant offset and a Gauss-Markov error (tau 60 s).
class VesselGps {
 public:
  VesselGps(const VesselConfig& cfg, std::uint64_t seed);
  AnnouncedPad measure(double t_s, const DeckState& deck);

 private:
  VesselConfig cfg_;
  std::mt19937_64 rng_;
  Eigen::Vector2d err_ = Eigen::Vector2d::Zero();
  double last_t_ = -1;
};

/// Seeds of the run's independent random streams (one per component), from the scenario seed.
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace deckland::sim
