#pragma once
/// \file
/// \brief A model of PX4's multicopter controllers, standing in for the real autopilot.
///
/// Cascade (as PX4's mc_pos_control / mc_att_control): position error -> velocity setpoint (plus
/// the optional feed-forward of the Setpoint, limited) -> acceleration (PID) -> thrust vector, tilt
/// limited -> attitude error (geometric, on SO(3)) -> body-rate setpoint -> body torques, then a
/// first-order motor lag and the thrust limits. No Bullet here: it maps a state to wrenches.

#include <Eigen/Geometry>

#include "deckland/types.h"
#include "deckland_sim/scenario.h"

namespace deckland::sim {

/// Gains of the model (PX4-like defaults), units in the names.
struct AutopilotGains {
  double pos_p_xy = 0.95, pos_p_z = 1.0;  ///< 1/s
  double vel_p_xy = 1.8, vel_i_xy = 0.4;  ///< 1/s, 1/s^2
  double vel_p_z = 4.0, vel_i_z = 2.0;    ///< 1/s, 1/s^2
  double max_vel_up_mps = 3.0, max_vel_down_mps = 1.5;
  double att_p = 6.5;    ///< 1/s, attitude error -> body rate
  double rate_p = 20.0;  ///< 1/s, rate error -> angular acceleration
  double max_rate_radps = 4.0;
  double max_torque_nm = 2.0;  ///< per axis
};

/// The quad's state: its ground truth (QuadTruth), or the navigation estimate the autopilot
/// controls on (NavigationModel::estimate(), navigation.h).
struct QuadState {
  Eigen::Vector3d position_w = Eigen::Vector3d::Zero();  ///< base_link, m
  Eigen::Vector3d velocity_w = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_b = Eigen::Vector3d::Zero();  ///< body rates, rad/s, base_link
};
/// The ground truth of the quad.
using QuadTruth = QuadState;

/// Collective thrust along body z (N) and body torques (N m, base_link), after the motor lag.
struct Wrench {
  double thrust_n = 0.0;
  Eigen::Vector3d torque_b = Eigen::Vector3d::Zero();
};

class Autopilot {
 public:
  Autopilot(const QuadConfig& quad, const Eigen::Vector3d& inertia_kgm2,
            const AutopilotGains& gains = {});

  /// One control step of dt seconds towards the setpoint, on the state `x` the autopilot knows:
  /// its navigation estimate (position, velocity and attitude for the control errors; the body
  /// rates are the gyro's). After a motor cut (or before arming) the output is zero; a motor cut
  /// is final.
  Wrench step(const Setpoint& sp, const QuadState& x, double dt_s);

  void arm() { armed_ = true; }
  bool armed() const { return armed_ && !cut_; }
  bool motorsCut() const { return cut_; }
  /// The thrust the controller asked for before the lag (N), for tests.
  double commandedThrust() const { return cmd_.thrust_n; }
  /// The collective thrust after the motor lag relative to the hover thrust m g (what PX4
  /// reports as the normalised thrust over the hover thrust), dimensionless.
  double thrustRatio() const { return out_.thrust_n / (quad_.mass_kg * 9.81); }

 private:
  QuadConfig quad_;
  Eigen::Vector3d inertia_;
  AutopilotGains g_;
  bool armed_ = false, cut_ = false;
  Eigen::Vector3d vel_int_ = Eigen::Vector3d::Zero();
  Wrench cmd_, out_;
};

}  // namespace deckland::sim
