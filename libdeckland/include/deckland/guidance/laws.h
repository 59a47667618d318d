#pragma once
/// \file
/// \brief The guidance laws of the paper (Sec. II-D), each a small testable object:
/// horizontal PI tracking (eq. (3)-(4)), vertical compensation (eq. (5)-(6)), the inspection's
/// growing circles, and the PBVS look-and-move alternative to the PI law (Fig. 3).
///
/// All positions are in the world frame (ENU, m); all laws produce position setpoints for the
/// autopilot, as the paper's guidance does.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>

#include "deckland/guidance/params.h"
#include "deckland/estimation/missing_velocity.h"

namespace deckland {

/// Horizontal platform tracking, eq. (3)-(4):
///
///     e   = p_plat,xy - p_d,xy                                   // eq. (3)
///     p*  = p_plat,xy + Kp e + Ki int(e) dt                      // eq. (4)
///
/// The first term is the integrator's starting condition (the measured pad position), the others
/// the proportional and integral corrections. For a position-controlled vehicle with time constant
/// tau, p_dot = (p* - p)/tau = ((1 + Kp) e + Ki int e)/tau: a PI loop on e whose integral removes
/// the steady lag behind a pad moving at constant velocity.
///
/// Limits: the correction |Kp e + Ki int e| <= max_correction_m (output limit), the integral part
/// |Ki int e| <= max_integral_m (clamp), and the whole setpoint within max_setpoint_offset_m of the
/// vehicle. Anti-windup: conditional integration, the integral does not grow while an output limit
/// is active and e points further into it, and it is clamped.
class HorizontalPi {
 public:
  explicit HorizontalPi(const HorizontalPiParams& params);

  /// One step. pad_xy_w: measured pad centre; vehicle_xy_w: vehicle now; dt_s >= 0.
  Eigen::Vector2d step(const Eigen::Vector2d& pad_xy_w, const Eigen::Vector2d& vehicle_xy_w,
                       double dt_s);
  void reset();

  const Eigen::Vector2d& integral() const { return integral_m_s_; }  ///< int(e) dt, m s
  bool saturated() const { return saturated_; }  ///< an output limit was active at the last step
  const HorizontalPiParams& params() const { return params_; }

 private:
  HorizontalPiParams params_;
  Eigen::Vector2d integral_m_s_ = Eigen::Vector2d::Zero();
  bool saturated_ = false;
};

/// Gust feed-forward (beyond the paper): a disturbance observer on the autopilot's state estimate.
/// A multirotor's thrust points along its body z, so the horizontal acceleration the tilt does not
/// explain is the external force per unit mass (wind, drag, a rope). Per horizontal axis a Kalman
/// filter on [v, d] (velocity, disturbance acceleration) takes the thrust's acceleration as its
/// input and the velocity estimate as its measurement:
///
///     u_xy    = (g + a_z) z_b,xy / z_b,z                      thrust acceleration, z_b = R_wb e_z
///     v(k+1)  = v(k) + dt (u(k) + d(k))
///     d(k+1)  = phi d(k) + w,  phi = exp(-dt / disturbance_tau_s),
///               Var(w) = disturbance_std^2 (1 - phi^2)        (a Gauss-Markov disturbance)
///     v_meas  = v + n,  Var(n) = velocity_noise_mps^2
///
/// (a_z: the vertical acceleration, low-passed from the velocity estimate). The velocity's noise is
/// not differentiated: d is inferred from the innovations of the velocity predicted with the
/// thrust. Its estimate is high-passed (washout_tau_s: the autopilot's own velocity integrator
/// takes a steady disturbance, and feeding that forward as well would push twice) and turned into
/// the position-setpoint offset a cascaded position controller needs to produce the opposite
/// acceleration at once:
///
///     offset_xy = -compliance_s2 * highpass(d_xy),  |offset| <= max_offset_m
///
/// Without it the gust shows first as a position error, which eq. (3)-(4) and the autopilot correct
/// only after it has built up. Uses nothing but the vehicle state (no ground truth).
class GustFeedForward {
 public:
  explicit GustFeedForward(const GustFeedForwardParams& params);

  /// One vehicle state: its stamp (s), position and velocity (world, m, m/s) and attitude. A state
  /// with the same stamp as the last one is not a sample; a non-finite one, a stamp going backwards
  /// or a gap over max_gap_s restarts the observer (offset zero until two states a step apart), and
  /// so does a tilt over 60 degrees (no thrust model).
  ///
  /// The position only tells a missing velocity (MissingVelocityCheck): an odometry without its
  /// twist reads exactly zero in all three axes while the vehicle moves. Once such a run of zero
  /// velocities has moved over MissingVelocityCheck::kMove_m horizontally, the observer is held
  /// restarted (no offset) and velocityMissing() is true, until a velocity that is not exactly
  /// zero arrives.
  /// Without that check the thrust's tilt, never matched by a measured acceleration, would read as
  /// a disturbance against the vehicle's own manoeuvres, and the offset would push the setpoint
  /// along them.
  void update(double stamp_s, const Eigen::Vector3d& position_w, const Eigen::Vector3d& velocity_w,
              const Eigen::Quaterniond& q_wb);
  void reset();

  /// True while the velocity reads exactly zero although the position has moved (see update()).
  bool velocityMissing() const { return missing_velocity_.missing(); }

  /// The setpoint offset to add, world xy, m (zero until primed).
  const Eigen::Vector2d& offset_w() const { return offset_w_; }
  /// The estimated disturbance acceleration, world xy, m/s^2 (clamped to max_accel_mps2).
  const Eigen::Vector2d& disturbance_mps2() const { return d_; }
  /// Its 1-sigma (the filter's), m/s^2.
  double disturbanceStd_mps2() const;
  const GustFeedForwardParams& params() const { return params_; }

 private:
  void restart();  ///< the filter's state, not the missing-velocity check

  GustFeedForwardParams params_;
  bool primed_ = false;  ///< a previous state is held
  double last_stamp_s_ = 0.0;
  Eigen::Vector3d last_velocity_w_ = Eigen::Vector3d::Zero();
  Eigen::Vector2d v_ = Eigen::Vector2d::Zero();  ///< the filter's velocity, m/s
  Eigen::Vector2d d_ = Eigen::Vector2d::Zero();  ///< the filter's disturbance, m/s^2
  Eigen::Matrix2d P_ = Eigen::Matrix2d::Zero();  ///< covariance of [v, d], the same for x and y
  Eigen::Vector2d u_ = Eigen::Vector2d::Zero();  ///< thrust acceleration of the last state, m/s^2
  double az_lp1_ = 0.0, az_lp2_ = 0.0;           ///< vertical acceleration, two low-pass stages
  Eigen::Vector2d slow_ = Eigen::Vector2d::Zero();  ///< the washout's low-pass of d
  Eigen::Vector2d offset_w_ = Eigen::Vector2d::Zero();
  MissingVelocityCheck missing_velocity_;
};

/// Eq. (5) for one step.
struct VerticalCommand {
  double descent_rate_mps = 0.0;  ///< v_desc(h), negative: down, m/s
  double velocity_mps = 0.0;      ///< v*_z after the speed limits, m/s
};

/// The linear descent-rate law: v_desc(h) = -clamp(descent_gain * h, min_descent, max_descent).
double descentRate(const VerticalParams& params, double height_m);

/// Vertical platform compensation, eq. (5), with the relative height h and the relative vertical
/// velocity v_rel from the range filter:
///
///     e_vz  = v_desc(h) - v_rel
///     v*_z  = v_desc(h) + Kp e_vz,  clamped to [-max_down_speed, max_up_speed]   // eq. (5)
VerticalCommand verticalVelocity(const VerticalParams& params, double height_m,
                                 double rel_velocity_mps);

/// Eq. (6), the desired velocity turned into a position setpoint, integrated at the control rate:
///
///     p*_z(k) = p*_z(k-1) + v*_z dt,  kept within max_lead_m of the vehicle's p_z   // eq. (6)
///
/// The paper writes p*_z = p_z + v*_z: the same step taken from the vehicle's height over a unit
/// time (previous_setpoint_z = vehicle_z, dt = 1 s gives it exactly). Integrating the setpoint
/// instead makes the vehicle's vertical speed converge to v*_z whatever the autopilot's position
/// time constant (adding v*_z T to p_z would scale it by T / tau); the bound is the anti-windup.
double verticalSetpoint(const VerticalParams& params, double previous_setpoint_z_m,
                        double vehicle_z_m, double velocity_mps, double dt_s);

/// Inspection's circles of growing radius around a centre: an Archimedean spiral
/// r(theta) = start_radius + radius_step * theta / (2 pi), run at a constant ground speed
/// (d theta = speed dt / r), restarting at start_radius beyond max_radius.
class InspectionPattern {
 public:
  explicit InspectionPattern(const InspectionParams& params);
  /// Start again at the first circle, at the angle `theta0_rad` (world, from +x).
  void reset(double theta0_rad = 0.0);
  /// Advance by dt_s and return the setpoint offset from the centre (world, m).
  Eigen::Vector2d step(double dt_s);
  Eigen::Vector2d offset() const;
  double radius_m() const;
  double theta_rad() const { return theta_rad_; }  ///< accumulated angle since reset, rad
  int revolutions() const;

 private:
  InspectionParams params_;
  double theta0_rad_ = 0.0;
  double theta_rad_ = 0.0;
};

/// PBVS look-and-move with ViSP's vpServo (eye-in-hand; features vpFeatureTranslation(cdMc) and
/// vpFeatureThetaU(cdRc), desired s* = 0). The desired camera pose cd is above the pad centre,
/// its optical axis along -z of the pad (looking straight down at it), its x axis the current
/// camera x axis projected on the pad plane (no yaw motion asked), at the current camera-pad
/// distance (no vertical motion asked: the state machine owns the height). The task's camera
/// velocity v_c = -lambda L^+ (s - s*) is turned into the world frame, its horizontal part limited
/// to max_speed_mps and integrated over the lead time into a position setpoint:
///
///     p*_xy = p_d,xy + lead_time * (wRc v_c)_xy
///
/// With these features the translation law is decoupled from the rotation one: v_c's linear part
/// points straight at the desired position, so (wRc v_c)_xy = lambda e_xy with e_xy the
/// horizontal error of the camera (eq. (3) measured at the camera), and the law is eq. (4)'s
/// proportional part with 1 + Kp = lambda * lead_time and Ki = 0: a P law, no integral. The
/// rotation part (deck and vehicle tilt) is computed by the task but not commanded (a quad
/// cannot hold a tilt). The camera, not the body origin, is brought above the pad centre.
class PbvsTracker {
 public:
  explicit PbvsTracker(const PbvsParams& params);
  ~PbvsTracker();
  PbvsTracker(const PbvsTracker&) = delete;
  PbvsTracker& operator=(const PbvsTracker&) = delete;

  /// cMp: pad in the camera (from PadEstimate), bMc: camera in the body, q_wb: body attitude,
  /// vehicle_xy_w: vehicle position now. Returns the position setpoint (world xy, m).
  Eigen::Vector2d step(const Eigen::Isometry3d& cMp, const Eigen::Isometry3d& bMc,
                       const Eigen::Quaterniond& q_wb, const Eigen::Vector2d& vehicle_xy_w);

  /// Camera velocity of the last step [v (m/s); omega (rad/s)] in the camera frame.
  const Eigen::Matrix<double, 6, 1>& cameraVelocity() const { return v_c_; }
  /// Horizontal velocity of the last step in the world, after the limit, m/s.
  const Eigen::Vector2d& worldVelocity() const { return v_w_; }
  /// Squared norm of the task error of the last step.
  double errorSquared() const { return error_sq_; }

  /// The desired camera pose cdMp for a current cMp (see the class comment).
  static Eigen::Isometry3d desiredPose(const Eigen::Isometry3d& cMp);

 private:
  PbvsParams params_;
  Eigen::Matrix<double, 6, 1> v_c_ = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Vector2d v_w_ = Eigen::Vector2d::Zero();
  double error_sq_ = 0.0;
};

}  // namespace deckland
