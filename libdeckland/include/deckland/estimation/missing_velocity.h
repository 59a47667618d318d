#pragma once
/// \file
/// \brief Telling a state estimate whose velocity was never filled in.
///
/// A nav_msgs/Odometry carries the pose and the twist; a driver or a relay that fills only the
/// pose sends a velocity of exactly zero. Everything that propagates the state with its velocity
/// (StateSmoother, GustFeedForward) would then be wrong without a word: the smoother would lag the
/// position by speed times its time constant, the gust observer would read every manoeuvre's tilt
/// as a disturbance. A real estimate is never exactly zero in all three axes while the vehicle
/// moves, and a vehicle at rest that reads zero is not flagged, so the test is exact zero together
/// with a moving position.

#include <Eigen/Core>

namespace deckland {

class MissingVelocityCheck {
 public:
  /// How far, m, horizontally, a run of exactly-zero velocities must have moved to count as a
  /// missing velocity.
  static constexpr double kMove_m = 0.25;

  /// One state estimate (finite values; the caller refuses others). Returns missing().
  bool update(const Eigen::Vector3d& position_w, const Eigen::Vector3d& velocity_w);
  /// True once a run of exactly-zero velocities has moved over kMove_m, until a velocity that is
  /// not exactly zero arrives (or reset()).
  bool missing() const { return missing_; }
  void reset();

 private:
  bool zero_run_ = false;  ///< the velocity has read exactly zero since run_from_w_
  Eigen::Vector2d run_from_w_ = Eigen::Vector2d::Zero();  ///< position where that run began, m
  bool missing_ = false;
};

}  // namespace deckland
