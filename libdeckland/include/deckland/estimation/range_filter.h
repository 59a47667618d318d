#pragma once
/// \file
/// \brief The paper's constant-velocity Kalman filter on the downward ultrasonic range (eq. (2)),
/// hardened for the HC-SR04: invalid readings, spikes, dropouts, staleness and real steps.
///
/// State x = [h, dh/dt]: the rangefinder's height above the deck (m) and its rate (m/s), i.e. the
/// relative height and relative vertical velocity of the quad w.r.t. the deck.
///
///     x_k = [1 dt; 0 1] x_{k-1} + w_{k-1},   z_k = [1 0] x_k + v_k          // eq. (2)
///
/// with dt taken from the measurements' time stamps, v ~ N(0, R), R = measurement_std_m^2, and
/// w the discrete white-noise-acceleration process noise of spectral density q = accel_std_mps2^2:
/// Q = q [dt^4/4, dt^3/2; dt^3/2, dt^2].
///
/// Each reading goes through, in order:
///  1. time: a stamp that is not finite or not after the last reading is refused (kOutOfOrder);
///  2. validity: NaN/Inf (kNotFinite), `<= min_range_m` (kBelowMin: the HC-SR04 reads 0 with no
///     echo), `>= max_range_m` (kAboveMax: it reads its maximum with no echo), a body tilt over
///     `max_tilt_rad` when the attitude is given (kTilted);
///  3. optional tilt correction (tilt_correction: h = range * cos(tilt), see tiltCorrectedRange());
///  4. re-initialisation when the last accepted reading is older than `reinit_gap_s` (or the
///     filter never started): the state restarts at the reading with zero velocity and the initial
///     variances;
///  5. the innovation gate: with S = P_hh + R, a reading whose Mahalanobis distance |nu|/sqrt(S)
///     exceeds `gate_sigma` is refused (kGate) and the filter keeps its prediction;
///  6. re-initialisation on a real step: after `reinit_after_rejections` consecutive gate refusals
///     whose readings agree with one another (max - min <= `reinit_spread_m`), the filter restarts
///     at the latest of them. So a genuine jump of the relative height (flying over the deck edge,
///     the deck rising onto a wave crest faster than the model allows) is accepted after about
///     reinit_after_rejections / rate seconds (5 readings at 30 Hz: 0.17 s), while isolated spikes,
///     which do not agree with one another, never are.
///
/// Between readings estimate(t) predicts to t (the variance grows), flags `stale` when the last
/// accepted reading is older than `stale_timeout_s`, and reports `valid` only when not stale and at
/// least `min_updates_for_valid` readings were accepted since the last (re)initialisation.
///
/// Example, at the sensor rate:
/// \code
///   deckland::RangeFilter filter(deckland::RangeFilterConfig{});
///   filter.update(stamp_s, range_m);                 // one call per reading, good or bad
///   deckland::RangeEstimate e = filter.estimate(now_s);
///   if (e.valid) use(e.height_m, e.velocity_mps);
/// \endcode

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <string>

#include "deckland/types.h"

namespace deckland {

/// Parameters of the range filter. Units in the names; defaults fit an HC-SR04 at 30 Hz.
struct RangeFilterConfig {
  double measurement_std_m = 0.02;        ///< sqrt(R): 1-sigma noise of one reading, m, (0, 1]
  double accel_std_mps2 = 1.5;            ///< sqrt(q): white relative acceleration, m/s^2, (0, 50]
  double initial_velocity_std_mps = 1.0;  ///< velocity sigma at (re)initialisation, m/s, (0, 20]
  double min_range_m = 0.02;              ///< readings <= this are refused, m, [0, max_range_m)
  double max_range_m = 4.0;               ///< readings >= this are refused, m, (min_range_m, 20]
  double gate_sigma = 4.0;                ///< innovation gate, Mahalanobis distance, [1, 100]
  double stale_timeout_s = 0.3;           ///< no accepted reading for longer: stale, s, (0, 10]
  double reinit_gap_s = 1.0;  ///< gap after which a reading restarts the filter, s, (0, 60]
  int reinit_after_rejections =
      5;                          ///< consecutive consistent gate refusals before restart, [2, 100]
  double reinit_spread_m = 0.25;  ///< max spread of those refused readings, m, (0, 5]
  int min_updates_for_valid = 3;  ///< accepted readings after a restart before valid, [1, 100]
  bool tilt_correction = true;    ///< with the attitude given, use range * cos(tilt)
  double max_tilt_rad = 0.6;      ///< readings at a larger body tilt are refused, rad, (0, 1.4]

  /// Throws InputError naming the first field out of its range.
  void validate() const;
};

/// Why a reading was refused (or what it caused).
enum class RangeReject {
  kNone,        ///< accepted
  kOutOfOrder,  ///< stamp not finite or not after the previous reading's
  kNotFinite,   ///< NaN or Inf range
  kBelowMin,    ///< at or below min_range_m
  kAboveMax,    ///< at or above max_range_m
  kTilted,      ///< body tilt over max_tilt_rad
  kGate,        ///< innovation outside the gate (spike)
  kNoState,     ///< latency compensation: no vehicle state at the capture time (latency.h)
};
std::string toString(RangeReject reason);

/// Counters since construction (never reset by re-initialisation).
struct RangeFilterCounters {
  std::uint64_t readings = 0;
  std::uint64_t accepted = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t not_finite = 0;
  std::uint64_t below_min = 0;
  std::uint64_t above_max = 0;
  std::uint64_t tilted = 0;
  std::uint64_t gated = 0;
  std::uint64_t reinit_start = 0;  ///< first start or restart after a gap of reinit_gap_s
  std::uint64_t reinit_step = 0;   ///< restart after reinit_after_rejections consistent refusals
};

/// The vertical component of a range measured along the body z axis: range * cos(tilt), with
/// cos(tilt) = the world z component of the body z axis. Assumes a locally flat deck.
double tiltCorrectedRange(double range_m, const Eigen::Quaterniond& q_wb);

/// Two-state Kalman filter of eq. (2). Not thread-safe; one instance per rangefinder.
class RangeFilter {
 public:
  /// Throws InputError when the config does not validate.
  explicit RangeFilter(const RangeFilterConfig& config);

  /// Feed one reading taken at stamp_s (s), raw range along the sensor axis (m). Returns
  /// kNone when it was used (also when it restarted the filter), else why it was refused.
  RangeReject update(double stamp_s, double range_m);
  /// The same, with the body attitude at the reading: refused over max_tilt_rad, and corrected to
  /// the vertical when config.tilt_correction.
  RangeReject update(double stamp_s, double range_m, const Eigen::Quaterniond& q_wb);
  /// The same, the filter then tracking the vertical range plus `offset_m` instead of the range:
  /// with offset_m = -(the vehicle's height in the world at stamp_s) the state is minus the deck
  /// height in the world and its rate (latency.h). The reading's checks (finite, min/max range,
  /// tilt) apply to the raw range; the gate and the restarts to the offset value. `q_wb` may be
  /// null (no tilt check, no tilt correction).
  RangeReject update(double stamp_s, double range_m, const Eigen::Quaterniond* q_wb,
                     double offset_m);

  /// The estimate predicted to now_s (not before the last reading; the state is not changed).
  RangeEstimate estimate(double now_s) const;

  /// Forget everything (counters kept).
  void reset();

  bool started() const { return started_; }
  const RangeFilterCounters& counters() const { return counters_; }
  const RangeFilterConfig& config() const { return config_; }
  /// State at the last reading: [height m, velocity m/s] and its covariance.
  const Eigen::Vector2d& state() const { return x_; }
  const Eigen::Matrix2d& covariance() const { return P_; }
  double lastStamp() const { return last_stamp_s_; }
  /// Stamp of the last accepted reading (the time state() refers to), s.
  double lastAcceptedStamp() const { return last_accept_s_; }

 private:
  void restart(double stamp_s, double height_m);
  void predictTo(double stamp_s, Eigen::Vector2d& x, Eigen::Matrix2d& P) const;
  RangeReject process(double stamp_s, double range_m, double cos_tilt, bool have_tilt,
                      double offset_m);

  RangeFilterConfig config_;
  RangeFilterCounters counters_;
  bool started_ = false;
  bool have_reading_ = false;
  double last_stamp_s_ = 0.0;   ///< last reading of any kind (for dt ordering)
  double state_stamp_s_ = 0.0;  ///< time x_ and P_ refer to
  double last_accept_s_ = 0.0;  ///< last accepted reading
  int updates_since_start_ = 0;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Identity();
  std::deque<double> gated_;  ///< consecutive refused-by-gate readings (heights, m)
};

}  // namespace deckland
