#pragma once
/// \file
/// \brief The autopilot's state estimates as every stage of the on-board chain sees them: refused
/// when not finite or older than the newest, smoothed (StateSmoother, `landing.state_estimate`),
/// and kept in a short StateHistory to look up the state at a measurement's capture time.
///
/// Each stage that needs the vehicle's state keeps its own track and feeds it the same estimates:
/// the range stage (the ROS `range_filter` node) and the guidance chain (the ROS `landing` node)
/// in two processes, both inside LandingPipeline in one. Fed the same estimates, they hold the
/// same states.

#include <optional>

#include "deckland/estimation/latency.h"
#include "deckland/types.h"

namespace deckland {

/// Why a state estimate was not added to a VehicleTrack.
enum class StateReject {
  kNone,        ///< added
  kNotFinite,   ///< a stamp, position, velocity or attitude not finite, or a zero quaternion
  kOutOfOrder,  ///< older than the newest state of the track
};
std::string toString(StateReject reject);

class VehicleTrack {
 public:
  /// `span_s`: how long states are kept before the newest, s.
  VehicleTrack(const StateSmootherConfig& smoothing, double span_s);

  /// One estimate, re-stamped by StateSmootherConfig::stamp_delay_s and smoothed before it is
  /// kept. A refused one leaves the track unchanged (a stamp going backwards would restart the
  /// smoother).
  StateReject add(const VehicleState& estimate);

  /// The state at t (StateHistory::at: interpolated; the oldest before the track; the newest
  /// extrapolated for at most 0.1 s after it). Nothing when empty.
  std::optional<VehicleState> at(double t) const { return history_.at(t); }
  /// True when t lies within the track: from its oldest state to 0.1 s after its newest.
  bool covers(double t) const;

  bool empty() const { return history_.empty(); }
  const VehicleState& newest() const { return history_.newest(); }  ///< not when empty()
  const StateHistory& history() const { return history_; }
  /// True while the estimates' velocity reads exactly zero although their position moves (an
  /// odometry without its twist): StateSmoother::velocityMissing().
  bool velocityMissing() const { return smoother_.velocityMissing(); }

 private:
  StateSmoother smoother_;
  StateHistory history_;
  double stamp_delay_s_;  ///< StateSmootherConfig::stamp_delay_s
};

}  // namespace deckland
