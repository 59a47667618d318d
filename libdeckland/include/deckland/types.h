#pragma once
/// \file
/// \brief Plain data exchanged between deckland's stages (perception, range filter, guidance).
///
/// No ROS, no ViSP: a node, the simulator or a user's application fills these and reads them.
/// Times are seconds on one monotonic clock chosen by the caller (ROS time, simulation time, ...);
/// every measurement carries the time it was captured, not the time it was processed.
///
/// Frames (docs/architecture.md): `w` world (map/odom, ENU, m), `b` body base_link (FLU), `c`
/// camera optical (z forward, x right, y down), `p` pad (origin at the pad centre, z up out of the
/// pad). A pose `aMb` is frame b expressed in frame a.

#include <Eigen/Geometry>

#include <limits>
#include <string>
#include <vector>

namespace deckland {

/// Which pad-centre estimator produced a PadEstimate.
enum class PadMethod {
  kAreaWeighted,  ///< the paper's: per-tag poses composed with eq. (1), weighted by image area
  kJoint,         ///< one pose from the corners of all visible tags (vpPose + VVS)
};

/// Perception's output for one image: the pad in the camera optical frame.
struct PadEstimate {
  double stamp_s = 0.0;  ///< capture time of the image
  bool found = false;    ///< false: no usable tag of the layout in this image
  /// false when the pose may be a flipped solution of the planar ambiguity (or is otherwise
  /// doubtful); guidance must not act on an unreliable estimate.
  bool reliable = false;
  PadMethod method = PadMethod::kJoint;
  Eigen::Isometry3d cMp = Eigen::Isometry3d::Identity();  ///< pad in camera optical, m
  /// Covariance of [t (m); theta-u rotation (rad)] of cMp, in the camera frame (6x6).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  double reprojection_error_px = 0.0;  ///< RMS over the corners used
  std::vector<int> tags_used;          ///< ids, in ascending order
};

/// The pad in the world, from a PadEstimate, the camera mounting and the vehicle's attitude.
struct PadObservation {
  double stamp_s = 0.0;                                  ///< capture time of the image it came from
  bool valid = false;                                    ///< found and reliable
  Eigen::Vector3d position_w = Eigen::Vector3d::Zero();  ///< pad centre in the world, m
  double yaw_rad = 0.0;         ///< heading of the pad's x axis (the bow) in the world, rad
  double deck_roll_rad = 0.0;   ///< deck roll about the pad's x axis, rad
  double deck_pitch_rad = 0.0;  ///< deck pitch about the pad's y axis, rad
  double position_std_m = 0.0;  ///< 1-sigma horizontal position uncertainty, m
  std::vector<int> tags_used;
};

/// The range filter's output (the paper's eq. (2)): the rangefinder's height above the deck.
struct RangeEstimate {
  double stamp_s = 0.0;       ///< time of the estimate
  bool valid = false;         ///< converged and fed with good readings
  bool stale = true;          ///< no good reading within the filter's timeout
  double height_m = 0.0;      ///< relative height, m (positive: above the deck)
  double velocity_mps = 0.0;  ///< d(height)/dt, m/s (negative while closing in)
  double height_var_m2 = 0.0;
  double velocity_var_m2ps2 = 0.0;
  /// The filtered height at the last accepted reading, not predicted forward to stamp_s, m; NaN
  /// when not given. The motor cut needs it under the cut height too (docs/guidance.md "Fault
  /// fixes"): a prediction over a late reading with a lagging velocity must not cut the motors.
  double reading_height_m = std::numeric_limits<double>::quiet_NaN();
  /// The time whose relative velocity velocity_mps is, s: the last accepted reading's capture
  /// stamp for RangeFilter (its constant-velocity prediction carries that velocity unchanged), the
  /// estimate's own time when the vehicle's velocity now is in it (latency compensation,
  /// bringForward). NaN when not given: taken as stamp_s. The deck's velocity is the vehicle's
  /// velocity *at this time* minus velocity_mps (docs/guidance.md "Latency
  /// compensation").
  double velocity_stamp_s = std::numeric_limits<double>::quiet_NaN();
  /// The deck under the rangefinder in the world at stamp_s, m, and its vertical velocity, m/s:
  /// with latency compensation the filter's own state (latency.h), carried forward by
  /// bringForward(); NaN when not given (the paper's filter, or a relative height received
  /// without it), and then derived once from the vehicle's state: by bringForward() at the
  /// capture, or for the paper's filter by DeckEstimator::update.
  double deck_height_w_m = std::numeric_limits<double>::quiet_NaN();
  double deck_velocity_w_mps = std::numeric_limits<double>::quiet_NaN();
};

/// The autopilot's own state estimate (PX4 local position), in the world frame.
struct VehicleState {
  double stamp_s = 0.0;
  Eigen::Vector3d position_w = Eigen::Vector3d::Zero();      ///< base_link origin in the world, m
  Eigen::Vector3d velocity_w = Eigen::Vector3d::Zero();      ///< m/s, world frame
  Eigen::Quaterniond q_wb = Eigen::Quaterniond::Identity();  ///< body attitude in the world
};

/// What guidance asks of the autopilot at one control step.
struct Setpoint {
  double stamp_s = 0.0;
  Eigen::Vector3d position_w = Eigen::Vector3d::Zero();  ///< desired base_link position, m
  double yaw_rad = 0.0;                                  ///< desired heading, rad (ENU)
  bool has_velocity_ff = false;
  Eigen::Vector3d velocity_ff_w = Eigen::Vector3d::Zero();  ///< feed-forward velocity, m/s
  bool motor_cut = false;  ///< request to stop the motors (only when the landing conditions hold)
};

std::string toString(PadMethod method);

}  // namespace deckland
