#pragma once
/// \file
/// \brief The whole on-board chain in one object: images, ranges and state estimates in,
/// setpoints out. What the simulator runs in one process, and what a C++ application on the robot
/// can run instead of the ROS nodes (which call the same pieces one per node).
///
///     image --TagDetector/PadEstimator--> PadEstimate (cMp) --padInWorld(bMc, wMb at capture)-->
///     PadObservation range --RangeFilter (eq. (2))--> RangeEstimate vehicle state, PadObservation,
///     RangeEstimate --MissionSequencer/LandingStateMachine--> Setpoint
///
/// Each measurement is applied with its own capture stamp: the vehicle state used to put a pad
/// estimate into the world (and the attitude used to tilt-correct a range) is the one at the
/// capture time, interpolated in a short history of state estimates, not the latest one. The
/// range estimate is brought forward from its last reading to the control time with the vehicle's
/// own motion (latency.h, `landing.latency.compensation`); out-of-order ranges are re-ordered.
///
/// \code
///   deckland::LandingPipeline pipeline(deckland::loadPadLayout("pad.yaml"),
///                                      deckland::loadCameraModel("camera.yaml"),
///                                      deckland::loadMission("land.mission"), config);
///   pipeline.addVehicleState(state);            // at the autopilot's rate
///   pipeline.addRange(stamp_s, range_m);        // at the rangefinder's rate
///   pipeline.addImage(view, capture_stamp_s);   // at the camera's rate
///   if (auto out = pipeline.step(now_s))        // at the control rate
///     send(out->setpoint);                      // motor_cut only when every landing condition
///     holds
/// \endcode

#include <Eigen/Geometry>

#include <deque>
#include <memory>
#include <optional>
#include <string>

#include "deckland/perception/camera_model.h"
#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland/guidance_chain.h"
#include "deckland/image.h"
#include "deckland/estimation/latency.h"
#include "deckland/perception/pad_estimator.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/pad_tracker.h"
#include "deckland/estimation/range_filter.h"
#include "deckland/estimation/range_stage.h"
#include "deckland/perception/tag_detector.h"
#include "deckland/estimation/touchdown_detector.h"
#include "deckland/types.h"

namespace deckland {

/// The camera optical frame of a downward camera in base_link: optical axis along the body's -z,
/// image right along the body's -y, image down along the body's -x (the top of the image looks
/// forward). `position_b` is the optical centre in base_link, m.
Eigen::Isometry3d downwardCameraMount(const Eigen::Vector3d& position_b);

/// Perception settings of `config/perception.yaml`.
struct PerceptionConfig {
  DetectorConfig detector;
  PadEstimatorConfig estimator;
  TrackingConfig tracking;  ///< where each frame is searched (pad_tracker.h)
  void validate() const;
};

/// Read `config/perception.yaml` (every key optional; unknown keys refused). Throws InputError.
PerceptionConfig loadPerceptionConfig(const std::string& path);
/// The same from YAML text; `name` stands for the file in messages.
PerceptionConfig parsePerceptionConfig(const std::string& yaml_text,
                                       const std::string& name = "<perception>");

/// Everything the pipeline needs besides the pad, the camera and the mission.
struct LandingPipelineConfig {
  PerceptionConfig perception;
  LandingConfig landing;
  /// Camera optical frame in base_link (the mounting, from calibration or the URDF).
  Eigen::Isometry3d bMc = downwardCameraMount(Eigen::Vector3d(0.05, 0.0, -0.06));
  /// How long state estimates are kept to look up the state at a measurement's capture time, s.
  double state_history_s = 2.0;
  /// A vehicle state estimate older than this at a control step is stale: no setpoint, s.
  double vehicle_timeout_s = 0.5;
  void validate() const;
};

/// The on-board chain: PadPerception, RangeStage and GuidanceChain wired together, each fed the
/// same inputs as the ROS nodes feed them (pad_detector, range_filter, landing). Not thread-safe:
/// call it from one thread (or guard it).
class LandingPipeline {
 public:
  /// Validates everything (InputError).
  LandingPipeline(PadLayout layout, CameraModel camera, Mission mission,
                  LandingPipelineConfig config);

  /// An autopilot state estimate (stamps must not go backwards; an older one is ignored and
  /// false returned; a non-finite one too). Its position is smoothed (StateSmoother,
  /// `landing.state_estimate`) before anything uses it.
  bool addVehicleState(const VehicleState& state);

  /// A camera frame captured at `capture_stamp_s`: detection, pad estimate, and the observation in
  /// the world with the vehicle state at the capture time. Returns this frame's estimate; guidance
  /// gets the last valid (found, reliable) one with its capture stamp, so that it judges its age.
  /// InputError on a malformed image.
  const PadEstimate& addImage(const GrayImageView& image, double capture_stamp_s);

  /// A rangefinder reading taken at `capture_stamp_s`, m along the sensor's axis; tilt-corrected
  /// with the attitude at that time when a state is known. Returns why it was refused, if it was.
  RangeReject addRange(double capture_stamp_s, double range_m);

  /// An accelerometer sample (specific force in base_link, m/s^2) for the touchdown confirmation
  /// (landing.touchdown_confirmation: multi_sensor). False when refused (not finite, out of order).
  bool addImu(double capture_stamp_s, const Eigen::Vector3d& specific_force_b);
  /// The autopilot's collective thrust relative to hover (1 = hover), for the same. False when
  /// refused (not finite, outside [0, 10], out of order).
  bool addThrust(double stamp_s, double thrust_ratio);

  /// The approximate pad position (e.g. the vessel's GPS), a live input for a vessel under way.
  void setApproximatePad(const Eigen::Vector2d& xy_w);

  /// One control step at `now_s` (GuidanceChain::step): nothing when the state estimate is stale.
  std::optional<MissionOutput> step(double now_s);

  /// True while the vehicle states' velocity reads exactly zero although their position moves
  /// (an odometry without its twist): the position smoother and the gust feed-forward are then
  /// off (StateSmoother, GustFeedForward), and the user should be told.
  bool vehicleVelocityMissing() const { return chain_.vehicle().velocityMissing(); }

  /// The vehicle state at time t from the history (interpolated; the nearest end outside it).
  std::optional<VehicleState> stateAt(double t) const { return chain_.vehicle().at(t); }

  /// The last valid estimate and its observation in the world (what guidance gets).
  const PadEstimate& lastEstimate() const { return chain_.lastEstimate(); }
  const PadObservation& lastObservation() const { return chain_.lastObservation(); }
  /// The estimate of the last frame, valid or not.
  const PadEstimate& lastFrameEstimate() const { return last_; }
  const RangeFilter& rangeFilter() const { return range_.filter().filter(); }
  /// The range filter with its re-ordering and latency compensation.
  const CompensatedRangeFilter& compensatedRange() const { return range_.filter(); }
  const RangeStage& rangeStage() const { return range_; }
  const GuidanceChain& guidance() const { return chain_; }
  const TouchdownDetector& touchdownDetector() const { return chain_.touchdownDetector(); }
  const MissionSequencer& sequencer() const { return chain_.sequencer(); }
  /// The deck-motion predictor of the landing procedure (read only; fed while `land` runs).
  const DeckPredictor& deckPredictor() const {
    return chain_.sequencer().landing().deckPredictor();
  }
  PadPerception& perception() { return perception_; }
  const LandingPipelineConfig& config() const { return config_; }

 private:
  LandingPipelineConfig config_;
  PadPerception perception_;
  RangeStage range_;
  GuidanceChain chain_;
  PadEstimate last_;  ///< last frame
};

}  // namespace deckland
