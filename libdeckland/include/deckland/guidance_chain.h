#pragma once
/// \file
/// \brief The on-board chain after perception and the range filter: pad estimates (cMp),
/// relative heights and state estimates in, setpoints out. The ROS `landing` node is this object;
/// LandingPipeline runs it in-process behind PadPerception and RangeStage. Nothing else wires
/// guidance.
///
///     PadEstimate (cMp) --padInWorld(bMc, wMb at capture)--> PadObservation
///     RangeEstimate at capture --bringForward (latency.h)--> RangeEstimate now
///     VehicleState, PadObservation, RangeEstimate --MissionSequencer--> Setpoint
///
/// Each measurement is applied with its own capture stamp: the pad is put into the world with
/// the vehicle state at the image's capture time, from the chain's VehicleTrack (the smoothed
/// state estimates), and a relative height is brought from its capture time to the control time
/// with the vehicle's own motion since then (`landing.latency.compensation`).
///
/// \code
///   deckland::GuidanceChain chain(deckland::loadMission("land.mission"), config);
///   chain.addVehicleState(state);                 // at the autopilot's rate
///   chain.addPadEstimate(cMp_estimate, bMc);      // per camera frame
///   chain.addRelativeHeight(range_at_capture);    // per range reading (RangeStage)
///   if (auto out = chain.step(now_s)) send(out->setpoint);
/// \endcode

#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <optional>
#include <string>

#include "deckland/estimation/touchdown_detector.h"
#include "deckland/estimation/vehicle_track.h"
#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland/types.h"

namespace deckland {

/// Everything the chain needs besides the mission.
struct GuidanceChainConfig {
  LandingConfig landing;
  /// How long state estimates are kept to look up the state at a measurement's capture time, s.
  double state_history_s = 2.0;
  /// A vehicle state estimate older than this at a control step is stale: no setpoint, s.
  double vehicle_timeout_s = 0.5;
  /// How far after the newest state a pad estimate's capture may lie and wait for its state, s.
  double pad_wait_s = 0.5;
  /// Throws InputError naming the first field out of its range.
  void validate() const;
};

/// What became of a pad estimate given to GuidanceChain::addPadEstimate.
enum class PadPlacement {
  kPlaced,       ///< in the world: guidance gets it
  kNotReliable,  ///< not found or not reliable (the last placed one is kept)
  kPending,      ///< captured after the newest state: placed when a state at or after it arrives
  kNoState,      ///< no vehicle state at its capture time (older than the track, or too far ahead)
  kInvalid,      ///< a number not finite, or a mounting that is not a rigid transform
};
std::string toString(PadPlacement placement);

/// Counters of what the chain refused, for diagnostics.
struct GuidanceChainCounters {
  std::uint64_t states_refused = 0;       ///< not finite or out of order
  std::uint64_t pads_without_state = 0;   ///< PadPlacement::kNoState (and waiting ones dropped)
  std::uint64_t pads_invalid = 0;         ///< PadPlacement::kInvalid
  std::uint64_t heights_refused = 0;      ///< stamp not finite or older than the one held
  std::uint64_t steps_without_state = 0;  ///< control steps without a fresh state estimate
};

/// Not thread-safe: call it from one thread (or guard it).
class GuidanceChain {
 public:
  /// Validates the config (InputError).
  GuidanceChain(Mission mission, GuidanceChainConfig config);

  /// An autopilot state estimate (VehicleTrack::add: smoothed, refused when not finite or older
  /// than the newest).
  StateReject addVehicleState(const VehicleState& state);

  /// A pad estimate in the camera frame (its stamp the image's capture time) and the camera's
  /// mounting bMc (camera optical frame in base_link): placed in the world with the vehicle state
  /// at the capture time. Guidance keeps the last placed one. One captured after the newest state
  /// (its odometry not yet arrived: the pose of another process can overtake it) waits, up to
  /// `pad_wait_s`, for the state that covers it (kPending), instead of being placed with an
  /// extrapolated attitude. The waiting ones are placed in their order as the states come (so a
  /// link whose states come later than one image interval still places every image).
  PadPlacement addPadEstimate(const PadEstimate& estimate, const Eigen::Isometry3d& bMc);

  /// A relative height at its capture time (RangeStage::estimateAt): kept until a newer one
  /// arrives. False (and ignored) when its stamp is not finite or older than the one held.
  bool addRelativeHeight(const RangeEstimate& at_capture);

  /// An accelerometer sample (specific force in base_link, m/s^2) for the touchdown confirmation.
  /// False when refused (TouchdownDetector::addImu).
  bool addImu(double capture_stamp_s, const Eigen::Vector3d& specific_force_b);
  /// The autopilot's collective thrust relative to hover (1 = hover). False when refused.
  bool addThrust(double stamp_s, double thrust_ratio);
  /// The approximate pad position (e.g. the vessel's GPS), a live input for a vessel under way.
  void setApproximatePad(const Eigen::Vector2d& xy_w);

  /// The autopilot follows the setpoints again after it stopped (a pilot's takeover, offboard
  /// mode left): the landing resumes from a safe state at the next step
  /// (LandingStateMachine::resumeAfterInterruption). Do not step() while it does not follow.
  void resumeAfterInterruption(const std::string& reason) {
    sequencer_.resumeAfterInterruption(reason);
  }

  /// The relative height guidance gets at now_s: the last one brought forward from its capture
  /// time with the vehicle's motion (latency compensation), or marked stale (and not valid) when
  /// it is older than `range_filter.stale_timeout_s`. Brought forward, it carries its deck datum
  /// (the deck under the rangefinder in the world) too.
  RangeEstimate rangeAt(double now_s) const;

  /// One control step at `now_s`. Nothing (no setpoint) when there is no state estimate no older
  /// than `vehicle_timeout_s`: without knowing where it is the vehicle must not be steered; the
  /// caller stops streaming setpoints, so that the autopilot falls back to its own hold (PX4's
  /// offboard-loss failsafe).
  std::optional<MissionOutput> step(double now_s);

  /// True while the state estimates' velocity reads exactly zero although their position moves:
  /// the position smoother and the gust feed-forward are then off, and the user should be told.
  bool vehicleVelocityMissing() const;

  const VehicleTrack& vehicle() const { return track_; }
  /// The last placed estimate and its observation in the world (what guidance gets).
  const PadEstimate& lastEstimate() const { return estimate_; }
  const PadObservation& lastObservation() const { return observation_; }
  const TouchdownDetector& touchdownDetector() const { return touchdown_; }
  const MissionSequencer& sequencer() const { return sequencer_; }
  const GuidanceChainConfig& config() const { return config_; }
  const GuidanceChainCounters& counters() const { return counters_; }

 private:
  GuidanceChainConfig config_;
  VehicleTrack track_;
  TouchdownDetector touchdown_;
  MissionSequencer sequencer_;
  PadPlacement place(const PadEstimate& estimate, const Eigen::Isometry3d& bMc);

  std::deque<std::pair<PadEstimate, Eigen::Isometry3d>> waiting_;  ///< kPending, oldest first
  PadEstimate estimate_;                                           ///< last placed
  PadObservation observation_;                                     ///< last placed
  Eigen::Isometry3d bMc_ = Eigen::Isometry3d::Identity();
  std::optional<RangeEstimate> height_;  ///< the last relative height, at its capture time
  GuidanceChainCounters counters_;
};

}  // namespace deckland
