#pragma once
/// \file
/// \brief Horizontal motion of the pad in the world: position and velocity, predicted ahead.
///
/// Beyond the paper. The pad of a vessel under way moves; the paper's
/// PI law (eq. (3)-(4)) then trails it. This estimator gives guidance the pad's world x, y and
/// velocity at any time, with their covariance, for the feed-forward, the intercept point and the
/// search centre (docs/guidance.md, "Pad motion: feed-forward, intercept, search").
///
/// Model: a constant-velocity Kalman filter per source, state [x, y, vx, vy] (world, m and m/s),
/// driven by white acceleration noise of spectral density accel_noise_mps2^2 (m^2/s^3):
///
///     x(k+1) = F x(k) + w,   F = [I  dt I; 0  I],
///     Q = q [dt^3/3 I  dt^2/2 I; dt^2/2 I  dt I],  q = accel_noise_mps2^2
///
/// - The pad track is fed with the PadObservations at their capture stamps; R = sigma^2 I with
///   sigma = max(position_std_m, min_pad_std_m). An innovation whose squared Mahalanobis distance
///   exceeds gate_chi2 is refused as an outlier; after max_outliers refused in a row the track
///   restarts at the new observation (the track, not the observations, was wrong). A gap longer
///   than reset_gap_s since the last accepted observation restarts the track too.
/// - The approximate pad (the vessel's GPS: metre-level, slowly varying error) is tracked by a
///   second filter with R = gps_noise_m^2 I. Its position is too coarse to aim with, but its
///   velocity seeds the pad track's velocity when the track (re)starts, so that a vessel under way
///   is followed from the first observation.
///
/// - Turns: the pad's yaw (the vessel's heading) at each observation gives the turn rate omega, the
///   least-squares slope of the unwrapped yaw over the last turn_window_s. Beyond the last
///   observation the prediction follows a coordinated turn when |omega| >= min_turn_rate_dps (the
///   velocity turns at omega; a constant-velocity extrapolation of a vessel at v turning at omega
///   is off by v omega t^2 / 2 after t, 0.3 m after the 2.5 s a final descent may go without a tag
///   at 2 m/s and 3 deg/s):
///
///       v(t0 + dt) = R(omega dt) v(t0),
///       p(t0 + dt) = p(t0) + (1/omega) [sin(omega dt), cos(omega dt) - 1; 1 - cos(omega dt),
///       sin(omega dt)] v(t0)
///
///   The covariance stays the constant-velocity one. Under the threshold (a drifting deck, whose
///   yaw only wanders) the prediction is the constant-velocity one, unchanged.
///
/// NaN or infinite values, negative standard deviations and stamps older than the filter's last
/// update are refused (the call returns false and nothing changes).
///
/// \code
///   deckland::PadMotionEstimator motion(deckland::PadMotionConfig{});
///   motion.addApproximate(t_gps, gps_xy);          // each vessel GPS fix
///   motion.addPad(obs.stamp_s, obs.position_w.head<2>(), obs.position_std_m);  // each observation
///   const deckland::PadMotionPrediction p = motion.predict(t_now + 0.4);
///   if (p.valid) aim_at(p.position_w, p.velocity_w);
/// \endcode

#include <Eigen/Core>

#include <deque>
#include <string>
#include <utility>

namespace deckland {

/// Where guidance centres the search for a lost pad (ascending, inspection) with pad_motion
/// enabled (`pad_motion.search`).
enum class PadSearch {
  /// Where the pad is predicted to be now: the pad track's prediction while it is certain enough
  /// (max_track_std_m), then the approximate pad moved along with its velocity (and that velocity
  /// fed forward).
  kPredicted,
  /// The paper's: ascending holds the horizontal setpoint where the pad was lost, inspection
  /// circles around the approximate pad's last fix; no horizontal feed-forward while searching.
  /// The feed-forward and intercept of tracking stay on.
  kLastSeen,
};
/// "predicted" or "last_seen" (the YAML spelling).
std::string toString(PadSearch search);

/// Settings (`pad_motion:` in config/landing.yaml).
struct PadMotionConfig {
  bool enabled = true;            ///< guidance uses the estimate (feed-forward, intercept, search)
  double accel_noise_mps2 = 0.5;  ///< white-acceleration noise of the pad's motion, m/s^2, (0, 20]
  double min_pad_std_m = 0.02;    ///< floor of an observation's 1-sigma, m, (0, 5]
  double gps_noise_m = 1.0;       ///< 1-sigma of the approximate pad (vessel GPS), m, (0, 50]
  double gps_accel_noise_mps2 = 0.2;   ///< its filter's white-acceleration noise, m/s^2, (0, 20]
  double initial_speed_std_mps = 3.0;  ///< prior 1-sigma of the velocity with no GPS, m/s, (0, 50]
  double gate_chi2 = 16.0;   ///< outlier gate on the squared Mahalanobis distance, (0, 1e4]
  int max_outliers = 5;      ///< outliers in a row before the track restarts, [1, 1000]
  double reset_gap_s = 5.0;  ///< a longer gap between observations restarts the track, s, (0, 600]
  double max_track_std_m =
      1.5;  ///< the track's prediction is used while its 1-sigma is under this, m, (0, 100]
  double max_ff_speed_mps = 5.0;  ///< |velocity fed forward| limit, m/s, (0, 20]
  double turn_window_s = 3.0;     ///< yaw observations over this give the turn rate, s, [0.5, 30]
  double min_turn_rate_dps =
      0.5;  ///< under this |turn rate| the prediction is constant-velocity, deg/s, [0, 30]
  PadSearch search =
      PadSearch::kPredicted;  ///< search centre for a lost pad, predicted or last_seen
  void validate() const;
};

/// The estimate at one time.
struct PadMotionPrediction {
  bool valid = false;  ///< the track (or source) has been started
  double stamp_s = 0.0;
  Eigen::Vector2d position_w = Eigen::Vector2d::Zero();  ///< m
  Eigen::Vector2d velocity_w = Eigen::Vector2d::Zero();  ///< m/s
  Eigen::Matrix2d position_cov_m2 = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d velocity_cov_m2ps2 = Eigen::Matrix2d::Zero();
  /// 1-sigma of the position (square root of the covariance's largest eigenvalue), m.
  double position_std_m() const;
};

/// One constant-velocity Kalman filter of a 2-D position (the model of PadMotionEstimator).
class ConstantVelocityFilter {
 public:
  using Vector4 = Eigen::Matrix<double, 4, 1>;
  using Matrix4 = Eigen::Matrix<double, 4, 4>;

  explicit ConstantVelocityFilter(double accel_noise_mps2 = 0.5);
  /// Start at a position (covariance position_std^2) and velocity (velocity_std^2).
  void start(double stamp_s, const Eigen::Vector2d& xy_w, double position_std_m,
             const Eigen::Vector2d& v_w, double velocity_std_mps);
  /// Squared Mahalanobis distance of a measurement against the prediction at its stamp.
  double mahalanobis2(double stamp_s, const Eigen::Vector2d& xy_w, double std_m) const;
  /// The innovation of a measurement at its stamp (measurement minus predicted position), and the
  /// predicted position's covariance there (m^2).
  Eigen::Vector2d innovation(double stamp_s, const Eigen::Vector2d& xy_w,
                             Eigen::Matrix2d* position_cov_m2) const;
  /// Predict to stamp_s (>= the last update) and correct with the measurement.
  void update(double stamp_s, const Eigen::Vector2d& xy_w, double std_m);
  /// The state at any time (extrapolated with its covariance; before the last update: the last).
  PadMotionPrediction predict(double stamp_s) const;
  void reset() { started_ = false; }
  bool started() const { return started_; }
  double lastStamp() const { return t_s_; }

 private:
  void propagate(double dt_s, Vector4& x, Matrix4& P) const;
  double q_ = 0.25;
  bool started_ = false;
  double t_s_ = 0.0;
  Vector4 x_ = Vector4::Zero();
  Matrix4 P_ = Matrix4::Identity();
};

/// The pad track plus the approximate-pad (GPS) track. See the file comment.
class PadMotionEstimator {
 public:
  /// Throws InputError when the config does not validate.
  explicit PadMotionEstimator(const PadMotionConfig& config);

  /// One pad observation (capture stamp, world xy, its 1-sigma). False when refused (NaN,
  /// negative std, out of order, or an outlier).
  bool addPad(double stamp_s, const Eigen::Vector2d& xy_w, double position_std_m);
  /// The same with the pad's yaw (its x axis in the world, rad), for the turn rate.
  bool addPad(double stamp_s, const Eigen::Vector2d& xy_w, double position_std_m, double yaw_rad);
  /// The turn rate from the yaw observations (rad/s), and whether it is used (enough samples over
  /// at least a third of turn_window_s, |omega| >= min_turn_rate_dps).
  double turnRate() const { return turn_rate_radps_; }
  bool turning() const { return turning_; }
  /// One fix of the approximate pad. False when refused (NaN, out of order).
  bool addApproximate(double stamp_s, const Eigen::Vector2d& xy_w);

  /// The pad track at stamp_s (valid once a pad observation was accepted).
  PadMotionPrediction predict(double stamp_s) const;
  /// The approximate-pad track at stamp_s (valid once a fix was accepted).
  PadMotionPrediction predictApproximate(double stamp_s) const;

  void reset();
  bool padTracked() const { return pad_.started(); }
  double lastPadStamp() const { return pad_.lastStamp(); }
  int outliersInARow() const { return outliers_; }
  int restarts() const { return restarts_; }  ///< track restarts after a gap or outliers
  const PadMotionConfig& config() const { return config_; }

 private:
  void startPad(double stamp_s, const Eigen::Vector2d& xy_w, double std_m);
  PadMotionConfig config_;
  void addYaw(double stamp_s, double yaw_rad);
  ConstantVelocityFilter pad_;
  ConstantVelocityFilter gps_;
  std::deque<std::pair<double, double>> yaw_;  ///< (stamp s, unwrapped yaw rad) in turn_window_s
  double turn_rate_radps_ = 0.0;
  bool turning_ = false;
  int outliers_ = 0;
  int restarts_ = 0;
};

}  // namespace deckland
