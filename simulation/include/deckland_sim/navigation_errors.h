#pragma once
/// \file
/// \brief The error processes of the navigation model (navigation.h), each on the random stream
/// it is given: a smooth Gauss-Markov drift (the GPS-aided position's bias, the barometer's height
/// drift) and the GPS glitches an EKF absorbs and then rejects.

#include <Eigen/Core>

#include <random>

namespace deckland::sim {

/// A smooth random drift per axis: a first-order Gauss-Markov process of 1-sigma sqrt(2) sigma
/// (the driver) low-passed once more with the same time constant tau, which leaves the drift
/// 1-sigma `sigma` (the stationary variance of the cascade is half the driver's) and
/// differentiable: its rate is (driver - drift) / tau, about sigma / tau. Starts stationary.
class SmoothDrift {
 public:
  SmoothDrift(double sigma, double tau_s) : sigma_(sigma), tau_s_(tau_s) {}
  /// Advance to time t_s (the first call starts the process there), drawing from n01 on rng
  /// (a standard normal distribution, shared with the caller's other draws).
  void advance(double t_s, std::mt19937_64& rng, std::normal_distribution<double>& n01);
  const Eigen::Vector3d& value() const { return drift_; }
  /// The time derivative of value(), per second.
  Eigen::Vector3d rate() const { return (drive_ - drift_) / tau_s_; }

 private:
  double sigma_, tau_s_;
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero(), drive_ = Eigen::Vector3d::Zero();
  double last_t_ = -1;
};

/// Settings of the GPS glitches (StateEstimateConfig's glitch_* keys).
struct GlitchConfig {
  double rate_per_min = 0;  ///< mean onsets per minute (a Poisson process); 0: none
  double step_m = 1.0;      ///< horizontal size of the fix's jump, m
  double absorb_s = 3.0;    ///< time the estimate takes to follow the jump, s
  double recover_s = 5.0;   ///< time it takes to return once the fix is rejected, s
};

/// GPS glitches as the estimate shows them: at each onset the fix jumps by step_m in a random
/// horizontal direction; the estimate follows the jump over absorb_s and, the EKF having rejected
/// the fix and relearned the true position, returns over recover_s. Both ramps are raised cosines
/// (the offset and its rate are continuous). Onsets are a Poisson process of rate_per_min whose
/// clock runs only between glitches (they never overlap).
class GpsGlitches {
 public:
  GpsGlitches(const GlitchConfig& cfg, std::mt19937_64& rng);
  /// Advance to time t_s, drawing from rng (which must be the constructor's).
  void advance(double t_s, std::mt19937_64& rng);
  /// The estimate's position offset now (horizontal), m, and its rate, m/s.
  const Eigen::Vector3d& offset() const { return offset_; }
  const Eigen::Vector3d& rate() const { return rate_; }
  /// Onsets so far.
  int count() const { return count_; }

 private:
  void drawNext(double from_s, std::mt19937_64& rng);

  GlitchConfig cfg_;
  double onset_s_ = -1;  ///< the next (or current) glitch's onset
  bool active_ = false;
  Eigen::Vector3d step_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero(), rate_ = Eigen::Vector3d::Zero();
  int count_ = 0;
};

}  // namespace deckland::sim
