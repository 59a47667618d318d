#include "deckland_sim/flight_modes.h"

#include <cmath>
#include <cstdio>

namespace deckland::sim {

namespace {
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}
bool holds(const std::string& mode) {
  return mode == "AUTO.LOITER" || mode == "POSCTL" || mode == "ALTCTL" || mode == "AUTO.READY";
}
}  // namespace

FlightModes::FlightModes(const FlightModeParams& params, const Eigen::Vector3d& home_w,
                         double home_yaw_rad, const std::string& mode)
    : p_(params),
      home_(home_w),
      home_yaw_(home_yaw_rad),
      mode_(mode),
      hold_w_(home_w),
      hold_yaw_(home_yaw_rad) {
  offboard_sp_.position_w = home_w;
  offboard_sp_.yaw_rad = home_yaw_rad;
}

void FlightModes::event(double t_s, const std::string& text) {
  report_.events.push_back({t_s, text});
}

void FlightModes::enterMode(double t_s, const std::string& mode, const VehicleState& est,
                            const std::string& why) {
  const std::string from = mode_;
  if (from == "OFFBOARD") left_offboard_s_ = t_s;
  mode_ = mode;
  hold_w_ = est.position_w;
  const Eigen::Matrix3d R = est.q_wb.toRotationMatrix();
  hold_yaw_ = std::atan2(R(1, 0), R(0, 0));
  on_deck_since_s_ = -1;
  event(t_s, "mode " + from + " -> " + mode + (why.empty() ? "" : ": " + why));
}

bool FlightModes::setMode(double t_s, const std::string& mode, const VehicleState& est) {
  const std::string req = "set_mode " + mode;
  if (cut_) {
    event(t_s, req + ": refused (motors stopped)");
    return false;
  }
  if (mode == "OFFBOARD") {
    if (!offboard_ || t_s - offboard_->stamp_s > p_.offboard_accept_s) {
      event(t_s,
            req + ": refused (no offboard setpoint within " + fmt(p_.offboard_accept_s) + " s)");
      return false;
    }
  } else if (!holds(mode) && mode != "AUTO.LAND" && mode != "AUTO.RTL") {
    event(t_s, req + ": refused (mode not modelled)");
    return false;
  }
  event(t_s, req + ": accepted");
  if (mode != mode_) enterMode(t_s, mode, est, "");
  return true;
}

bool FlightModes::arm(double t_s, bool arm, bool force, double true_height_m,
                      const std::string& via) {
  const std::string req =
      (via.empty() ? "" : via + ": ") + (arm ? "arm" : "disarm") + (force ? " (forced)" : "");
  if (arm) {
    if (cut_) {
      event(t_s, req + ": refused (motors stopped)");
      return false;
    }
    event(t_s, req + ": accepted");
    armed_ = ever_armed_ = true;
    return true;
  }
  if (!armed_) {
    event(t_s, req + ": accepted (already disarmed)");
    return true;
  }
  const bool landed = true_height_m < p_.landed_height_m;
  if (!landed && !force) {
    event(t_s,
          req + ": refused (in the air, not forced), true height " + fmt(true_height_m) + " m");
    return false;
  }
  event(t_s, req + ": accepted, true height " + fmt(true_height_m) + " m above the deck");
  disarm(t_s, "disarm_command", true_height_m);
  return true;
}

void FlightModes::disarm(double t_s, const std::string& by, double true_height_m) {
  armed_ = false;
  cut_ = true;
  report_.motors_stopped_by = by;
  report_.disarm_true_height_m = true_height_m;
  event(t_s, "disarmed (" + by + "): the motors stop" +
                 (true_height_m >= p_.landed_height_m ? " in the air" : " on the deck"));
}

void FlightModes::offboard(const OffboardSetpoint& sp, const VehicleState& est) {
  ++report_.offboard_setpoints;
  offboard_ = sp;
  if (mode_ != "OFFBOARD") {
    ++report_.offboard_setpoints_ignored;
    // Past the grace after leaving OFFBOARD (the sender learns it from the next state message).
    if (sp.x_m && sp.y_m && sp.z_m && sp.stamp_s > left_offboard_s_ + p_.hold_grace_s) {
      const double d = (Eigen::Vector3d(*sp.x_m, *sp.y_m, *sp.z_m) - est.position_w).norm();
      report_.max_ignored_setpoint_offset_m = std::max(report_.max_ignored_setpoint_offset_m, d);
    }
    return;
  }
  // Axes without a position: velocity control from where the vehicle is.
  offboard_sp_.stamp_s = sp.stamp_s;
  offboard_sp_.position_w = {sp.x_m.value_or(est.position_w.x()),
                             sp.y_m.value_or(est.position_w.y()),
                             sp.z_m.value_or(est.position_w.z())};
  offboard_sp_.velocity_ff_w = {sp.vx_mps.value_or(0), sp.vy_mps.value_or(0),
                                sp.vz_mps.value_or(0)};
  offboard_sp_.has_velocity_ff = offboard_sp_.velocity_ff_w.squaredNorm() > 0;
  if (sp.yaw_rad) offboard_sp_.yaw_rad = *sp.yaw_rad;
}

Setpoint FlightModes::hold(const Eigen::Vector3d& p, double yaw) const {
  Setpoint s;
  s.position_w = p;
  s.yaw_rad = yaw;
  return s;
}

Setpoint FlightModes::fly(double t_s, const VehicleState& est, double true_height_m) {
  const double dt_s = last_fly_s_ >= 0 ? t_s - last_fly_s_ : 0.0;
  last_fly_s_ = t_s;
  if (cut_) {
    Setpoint s = hold(est.position_w, hold_yaw_);
    s.motor_cut = true;
    return s;
  }
  if (!ever_armed_) return hold(home_, home_yaw_);  // on the ground, idle
  if (mode_ == "OFFBOARD") {
    if (!offboard_ || t_s - offboard_->stamp_s > p_.offboard_loss_s) {
      enterMode(t_s, "AUTO.LOITER", est, "offboard setpoints lost (failsafe: hold)");
      return hold(hold_w_, hold_yaw_);
    }
    offboard_engaged_ = true;
    return offboard_sp_;
  }
  if (offboard_engaged_) report_.time_outside_offboard_s += dt_s;
  if (mode_ == "AUTO.LAND") {
    // Down at the land speed from where the mode was entered, then the land detector.
    Setpoint s = hold(hold_w_, hold_yaw_);
    s.position_w.z() = est.position_w.z() - p_.land_speed_mps * 0.5;
    s.has_velocity_ff = true;
    s.velocity_ff_w = Eigen::Vector3d(0, 0, -p_.land_speed_mps);
    if (true_height_m < p_.landed_height_m) {
      if (on_deck_since_s_ < 0) on_deck_since_s_ = t_s;
      if (t_s - on_deck_since_s_ >= p_.land_detect_s) {
        event(t_s, "land detector: landed");
        disarm(t_s, "land_detector", true_height_m);
        s.motor_cut = true;
      }
    } else {
      on_deck_since_s_ = -1;
    }
    return s;
  }
  if (mode_ == "AUTO.RTL") {
    const double z = std::max(hold_w_.z(), home_.z() + p_.rtl_height_m);
    if (est.position_w.z() < z - 0.3) return hold({hold_w_.x(), hold_w_.y(), z}, hold_yaw_);
    return hold({home_.x(), home_.y(), z}, hold_yaw_);
  }
  return hold(hold_w_, hold_yaw_);  // AUTO.LOITER, POSCTL with the sticks centred
}

}  // namespace deckland::sim
