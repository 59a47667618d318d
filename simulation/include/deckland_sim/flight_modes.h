#pragma once
/// \file
/// \brief A model of PX4's commander as MAVROS shows it: arming, flight modes, the offboard
/// setpoint stream and the disarm command, in front of the autopilot model (autopilot.h).
///
/// It decides which setpoint the position controller flies: in OFFBOARD the last offboard
/// setpoint (position, velocity feed-forward and yaw, each where given); in AUTO.LOITER and
/// POSCTL (sticks centred) a hold where the mode was entered; in AUTO.LAND a descent at
/// land_speed_mps to the deck, disarmed by the land detector on contact; in AUTO.RTL a climb to
/// rtl_height_m above the start, then a hold over the start (no landing there). Outside OFFBOARD
/// the offboard setpoints are ignored (and counted). OFFBOARD is accepted only while offboard
/// setpoints stream (the last within offboard_accept_s, as PX4), and left for AUTO.LOITER when
/// they stop for offboard_loss_s (PX4's COM_OF_LOSS_T, then COM_OBL_ACT hold). Disarming in the
/// air is refused unless forced (MAV_CMD_COMPONENT_ARM_DISARM param2 21196): then the motors stop
/// where the vehicle is. No ROS here: times are simulation seconds.

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "deckland/types.h"
#include "deckland_sim/pilot.h"

namespace deckland::sim {

struct FlightModeParams {
  double offboard_accept_s = 0.5;  ///< OFFBOARD accepted when a setpoint came this recently, s
  double offboard_loss_s = 1.0;    ///< OFFBOARD left for AUTO.LOITER after this long without, s
  double land_speed_mps = 0.7;     ///< AUTO.LAND descent (PX4's MPC_LAND_SPEED)
  double rtl_height_m = 5.0;       ///< AUTO.RTL height above the start (RTL_RETURN_ALT), m
  double landed_height_m = 0.15;   ///< gear height above the deck the land detector calls landed
  double land_detect_s = 0.5;      ///< time on the deck in AUTO.LAND before the disarm, s
  /// Setpoints ignored outside OFFBOARD are compared with the vehicle's position (the report's
  /// max_ignored_setpoint_offset_m) from this long after OFFBOARD was left, s.
  double hold_grace_s = 0.5;
};

/// One offboard setpoint as MAVROS delivers setpoint_raw/local (ENU world frame). Fields the
/// type mask ignores are unset.
struct OffboardSetpoint {
  double stamp_s = 0;
  std::optional<double> x_m, y_m, z_m, vx_mps, vy_mps, vz_mps, yaw_rad;
};

class FlightModes {
 public:
  /// \param home_w, home_yaw_rad the vehicle's pose at the start, \param mode the initial mode
  FlightModes(const FlightModeParams& params, const Eigen::Vector3d& home_w, double home_yaw_rad,
              const std::string& mode = "POSCTL");

  // Requests, as the MAVROS services deliver them; each is logged as an event. They return
  // whether the autopilot accepted.
  bool setMode(double t_s, const std::string& mode, const VehicleState& est);
  /// \param via the request's name for the event (e.g. "cmd/arming")
  bool arm(double t_s, bool arm, bool force, double true_height_m, const std::string& via = "");
  /// An offboard setpoint arrived (counted and ignored outside OFFBOARD).
  void offboard(const OffboardSetpoint& sp, const VehicleState& est);

  /// The setpoint the position controller flies now (motor_cut once disarmed). Before the first
  /// arming the vehicle rests at the start. \param true_height_m the gear's height above the deck
  /// (ground truth, for the land detector, which PX4 infers from thrust and vertical speed).
  Setpoint fly(double t_s, const VehicleState& est, double true_height_m);

  bool armed() const { return armed_; }
  const std::string& mode() const { return mode_; }
  /// The report of the outcome (events, counts, how the motors stopped).
  const AutopilotReport& report() const { return report_; }

 private:
  void event(double t_s, const std::string& text);
  void enterMode(double t_s, const std::string& mode, const VehicleState& est,
                 const std::string& why);
  Setpoint hold(const Eigen::Vector3d& p, double yaw) const;
  void disarm(double t_s, const std::string& by, double true_height_m);

  FlightModeParams p_;
  Eigen::Vector3d home_;
  double home_yaw_;
  std::string mode_;
  bool armed_ = false, cut_ = false, ever_armed_ = false, offboard_engaged_ = false;
  std::optional<OffboardSetpoint> offboard_;
  Setpoint offboard_sp_;  ///< the last offboard setpoint, merged over the fields it gave
  Eigen::Vector3d hold_w_ = Eigen::Vector3d::Zero();  ///< hold point of the current mode
  double hold_yaw_ = 0, on_deck_since_s_ = -1, last_fly_s_ = -1, left_offboard_s_ = -1e9;
  AutopilotReport report_;
};

}  // namespace deckland::sim
