#pragma once
/// \file
/// \brief Sensor models: the accelerometer and the vessel's GPS (the announced pad position);
/// the ultrasonic rangefinder is rangefinder.h's, the autopilot's state estimate navigation.h's.
/// Each has its own random stream derived from the run's seed.

#include <Eigen/Geometry>

#include <cstdint>
#include <random>

#include "deckland/types.h"
#include "deckland_sim/autopilot.h"
#include "deckland_sim/rangefinder.h"
#include "deckland_sim/scenario.h"
#include "deckland_sim/sea.h"

namespace deckland::sim {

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
