#pragma once
/// \file
/// \brief The range stage of the on-board chain: rangefinder readings in, the relative height at
/// each reading's capture time out. The compensated range filter (eq. (2), latency.h) applied to
/// each reading with the vehicle's state at its capture time, from the stage's own VehicleTrack.
///
/// The ROS `range_filter` node is this stage (it publishes estimateAt(reading stamp) as
/// `relative_height`); LandingPipeline runs it in-process. Either way GuidanceChain takes the
/// estimates with addRelativeHeight() and brings them to its control time.
///
/// \code
///   deckland::RangeStage range(config.landing, 2.0);
///   range.addVehicleState(state);                         // at the autopilot's rate
///   range.addRange(capture_stamp_s, range_m);             // at the rangefinder's rate
///   send(range.estimateAt(capture_stamp_s));              // to GuidanceChain::addRelativeHeight
/// \endcode

#include "deckland/estimation/latency.h"
#include "deckland/estimation/range_filter.h"
#include "deckland/estimation/vehicle_track.h"
#include "deckland/guidance/params.h"

namespace deckland {

class RangeStage {
 public:
  /// Reads `range_filter`, `latency` and `state_estimate` of the landing config; `state_history_s`
  /// how long vehicle states are kept. Throws InputError when a section does not validate.
  RangeStage(const LandingConfig& config, double state_history_s);

  /// An autopilot state estimate (VehicleTrack::add).
  StateReject addVehicleState(const VehicleState& state) { return track_.add(state); }

  /// A reading captured at `capture_stamp_s`, m along the sensor's axis: tilt-corrected with the
  /// attitude at that time and, with latency compensation, turned into the deck's height in the
  /// world with the vehicle's height then. Without a vehicle state covering the capture the
  /// reading is not tilt-corrected, and with compensation it is refused (kNoState).
  RangeReject addRange(double capture_stamp_s, double range_m);

  /// The relative height and rate at t (a reading's capture time, or now when no reading came):
  /// CompensatedRangeFilter::estimate with this stage's vehicle states.
  RangeEstimate estimateAt(double t) const { return filter_.estimate(t, track_.history()); }

  const CompensatedRangeFilter& filter() const { return filter_; }
  const VehicleTrack& vehicle() const { return track_; }

 private:
  CompensatedRangeFilter filter_;
  VehicleTrack track_;
};

}  // namespace deckland
