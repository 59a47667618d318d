#include "deckland_sim/autopilot.h"

#include <algorithm>
#include <cmath>

namespace deckland::sim {

namespace {
constexpr double kG = 9.81;
Eigen::Vector3d vee(const Eigen::Matrix3d& m) { return {m(2, 1), m(0, 2), m(1, 0)}; }
}  // namespace

Autopilot::Autopilot(const QuadConfig& quad, const Eigen::Vector3d& inertia_kgm2,
                     const AutopilotGains& gains)
    : quad_(quad), inertia_(inertia_kgm2), g_(gains) {}

Wrench Autopilot::step(const Setpoint& sp, const QuadState& x, double dt) {
  if (sp.motor_cut && armed_) cut_ = true;
  if (!armed() || !(dt > 0)) {
    out_ = cmd_ = Wrench{};
    return out_;
  }
  const double m = quad_.mass_kg;
  // Position -> velocity setpoint (+ feed-forward), limited like PX4's MPC_XY_VEL_MAX /
  // MPC_Z_VEL_MAX.
  const Eigen::Vector3d e_p = sp.position_w - x.position_w;
  Eigen::Vector3d v_sp(g_.pos_p_xy * e_p.x(), g_.pos_p_xy * e_p.y(), g_.pos_p_z * e_p.z());
  if (sp.has_velocity_ff) v_sp += sp.velocity_ff_w;
  const double vxy = v_sp.head<2>().norm();
  if (vxy > quad_.max_speed_mps) v_sp.head<2>() *= quad_.max_speed_mps / vxy;
  v_sp.z() = std::clamp(v_sp.z(), -g_.max_vel_down_mps, g_.max_vel_up_mps);
  // Velocity -> acceleration (PID), -> thrust vector.
  const Eigen::Vector3d e_v = v_sp - x.velocity_w;
  Eigen::Vector3d a_sp(g_.vel_p_xy * e_v.x(), g_.vel_p_xy * e_v.y(), g_.vel_p_z * e_v.z());
  a_sp += vel_int_;
  Eigen::Vector3d f = m * (a_sp + Eigen::Vector3d(0, 0, kG));
  f.z() = std::max(f.z(), 0.1 * m * kG);
  const double max_tilt = quad_.max_tilt_deg * M_PI / 180;
  const double fxy = f.head<2>().norm(), fxy_max = f.z() * std::tan(max_tilt);
  const bool sat_xy = fxy > fxy_max;
  if (sat_xy) f.head<2>() *= fxy_max / fxy;
  double thrust_des = std::min(f.norm(), quad_.max_thrust_n);
  const bool sat_z = f.norm() >= quad_.max_thrust_n;
  // Anti-windup: integrate only while not saturated.
  if (!sat_xy) {
    vel_int_.x() += g_.vel_i_xy * e_v.x() * dt;
    vel_int_.y() += g_.vel_i_xy * e_v.y() * dt;
  }
  if (!sat_z) vel_int_.z() += g_.vel_i_z * e_v.z() * dt;
  vel_int_ = vel_int_.cwiseMax(-3.0).cwiseMin(3.0);
  // Desired attitude: body z along f, heading towards yaw.
  const Eigen::Vector3d zb = f.normalized();
  const Eigen::Vector3d xc(std::cos(sp.yaw_rad), std::sin(sp.yaw_rad), 0);
  Eigen::Vector3d yb = zb.cross(xc);
  if (yb.norm() < 1e-6) yb = Eigen::Vector3d::UnitY();
  yb.normalize();
  Eigen::Matrix3d R_d;
  R_d.col(0) = yb.cross(zb);
  R_d.col(1) = yb;
  R_d.col(2) = zb;
  const Eigen::Matrix3d R = x.q_wb.toRotationMatrix();
  // Collective thrust: the part of f along the current body z (PX4 projects likewise).
  cmd_.thrust_n = std::clamp(thrust_des * std::max(0.0, zb.dot(R.col(2))), 0.0, quad_.max_thrust_n);
  // Attitude (geometric, Lee et al.) -> rates -> torques.
  const Eigen::Vector3d e_R = 0.5 * vee(R_d.transpose() * R - R.transpose() * R_d);
  Eigen::Vector3d w_sp = -g_.att_p * e_R;
  w_sp = w_sp.cwiseMax(-g_.max_rate_radps).cwiseMin(g_.max_rate_radps);
  const Eigen::Vector3d alpha = g_.rate_p * (w_sp - x.omega_b);
  const Eigen::Vector3d Jw = inertia_.cwiseProduct(x.omega_b);
  cmd_.torque_b = inertia_.cwiseProduct(alpha) + x.omega_b.cross(Jw);
  cmd_.torque_b = cmd_.torque_b.cwiseMax(-g_.max_torque_nm).cwiseMin(g_.max_torque_nm);
  // Motor lag (first order), then the limits.
  const double k = quad_.motor_tau_s > 0 ? std::min(1.0, dt / quad_.motor_tau_s) : 1.0;
  out_.thrust_n += k * (cmd_.thrust_n - out_.thrust_n);
  out_.torque_b += k * (cmd_.torque_b - out_.torque_b);
  out_.thrust_n = std::clamp(out_.thrust_n, 0.0, quad_.max_thrust_n);
  return out_;
}

}  // namespace deckland::sim
