#pragma once
/// \file
/// \brief The autopilot's navigation estimate, as a model of an EKF's output: ground truth seen
/// through the EKF's error processes. The pilot receives it (SensorFrame::state) and the autopilot
/// model controls on it (World::step); the physics stays on truth, so a biased estimate moves the
/// real vehicle off its setpoint and an attitude error tilts it.
///
/// The estimate at t is of the truth at t - delay_s, plus, on the position: a smooth wandering
/// bias (the GPS-aided position), GPS glitches (navigation_errors.h) and a barometer-like height
/// drift; on the velocity: the rate of those errors (the estimate is consistent) and white noise;
/// on the attitude: a per-run roll, pitch and yaw bias and white noise. The errors advance and
/// the white noise is drawn at the estimate's rate (StateEstimateConfig::rate_hz) and are held in
/// between, while the truth under them is taken at every physics step. The body rates stay the
/// truth's now: the rate controller flies on the gyro, not on the EKF.

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <random>
#include <utility>

#include "deckland/types.h"
#include "deckland_sim/autopilot.h"
#include "deckland_sim/navigation_errors.h"
#include "deckland_sim/scenario.h"

namespace deckland::sim {

class NavigationModel {
 public:
  /// Random streams: the bias and the white noise draw from `seed` itself (as the state estimate
  /// always did, so old scenarios keep their draws), the glitches, the barometer and the attitude
  /// bias from streams of their own derived from it.
  NavigationModel(const StateEstimateConfig& cfg, std::uint64_t seed);

  /// Every physics step, before the autopilot's: the truth now (kept for the delay). With
  /// `output` (a tick of the estimate's rate) the errors advance and new white noise is drawn.
  void step(double t_s, const QuadTruth& truth, bool output);

  /// The estimate now, what the autopilot controls on.
  const QuadState& estimate() const { return estimate_; }
  /// The estimate as the pilot receives it, stamped now (the delay is not in the stamp).
  VehicleState vehicleState() const;

  /// The estimate's position error now without the white noise (estimate minus the truth it is
  /// of), m: bias() + glitch() + baroDrift().
  Eigen::Vector3d positionError() const { return bias_ + glitches_.offset() + baroDrift(); }
  /// The wandering GPS-aided bias, m.
  const Eigen::Vector3d& bias() const { return bias_; }
  /// The current GPS glitch's offset, m (zero between glitches).
  const Eigen::Vector3d& glitch() const { return glitches_.offset(); }
  int glitchCount() const { return glitches_.count(); }
  /// The barometer's height drift (z only), m.
  Eigen::Vector3d baroDrift() const { return Eigen::Vector3d(0, 0, baro_.value().z()); }
  /// The per-run attitude bias: a rotation about the world's x, y, z (roll, pitch, yaw), rad.
  const Eigen::Vector3d& attitudeBias() const { return attitude_bias_rad_; }

 private:
  void advanceErrors(double t_s);
  QuadState delayedTruth(double t_s) const;

  StateEstimateConfig cfg_;
  std::mt19937_64 rng_, glitch_rng_, baro_rng_;
  SmoothDrift smooth_bias_, baro_;
  GpsGlitches glitches_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d bias_rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d attitude_bias_rad_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_bias_w_ = Eigen::Quaterniond::Identity();
  // Held between outputs: the white noise drawn at the last one.
  Eigen::Vector3d position_noise_ = Eigen::Vector3d::Zero(),
                  velocity_noise_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_noise_b_ = Eigen::Quaterniond::Identity();
  double last_t_ = -1;
  std::deque<std::pair<double, QuadTruth>> history_;  ///< truth over the last delay_s
  QuadState estimate_;
  double now_s_ = 0;
};

}  // namespace deckland::sim
