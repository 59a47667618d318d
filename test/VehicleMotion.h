// A vehicle state on a straight line at constant velocity, for the tests of the classes that keep
// the state estimates (RangeStage, VehicleTrack, GuidanceChain).
#pragma once

#include <Eigen/Core>

#include "deckland/types.h"

namespace deckland::test {

/// The state at time t of a vehicle at p0 at t = 0 moving at v (world frame).
inline VehicleState moving(double t, const Eigen::Vector3d& p0, const Eigen::Vector3d& v) {
  VehicleState s;
  s.stamp_s = t;
  s.position_w = p0 + v * t;
  s.velocity_w = v;
  return s;
}

}  // namespace deckland::test
