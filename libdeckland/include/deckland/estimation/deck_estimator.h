#pragma once
/// \file
/// \brief What guidance knows of the deck at one control step: its height (low-passed from the
/// pad observations), its motion (the DeckPredictor), the range's datum (the deck under the
/// rangefinder in the world and the relative height), the rangefinder's mounting offset learned
/// against vision, the range's usability and lift-off, the range hold and the pad's horizontal
/// motion.
///
/// Updated once per control step with the step's vehicle state, pad observation and range
/// estimate; publishes one DeckState. The range filter itself is a stage before it, so that it can
/// run in a process of its own: LandingPipeline and the ROS `range_filter` node run it
/// (range_stage.h), and GuidanceChain::rangeAt hands its estimate in at the control time with both
/// the relative height and, brought forward, the deck datum (the compensated filter's own state).
/// An estimate without the datum (the paper's filter) gets it here, once. Nothing downstream
/// converts one into the other: the heave is fed the deck datum, the feed-forward reads its rate,
/// and guidance the relative height; only the hold, without a range, makes a relative height
/// (eq. (2)) from the deck's predicted height.
///
/// The estimation layer does not depend on guidance: DeckEstimatorConfig holds the few landing
/// parameters it reads, and guidance builds it from its LandingConfig (deckEstimatorConfig(),
/// guidance/params.h).

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>

#include "deckland/estimation/deck_predictor.h"
#include "deckland/estimation/latency.h"
#include "deckland/estimation/pad_motion.h"
#include "deckland/types.h"

namespace deckland {

/// The parameters of DeckEstimator (each from the LandingConfig section named).
struct DeckEstimatorConfig {
  double approx_deck_height_m = 0.5;   ///< landing: deck height before the pad is seen, m
  double deck_height_tau_s = 3.0;      ///< landing: low-pass time constant of the deck height, s
  double pad_timeout_s = 0.5;          ///< landing: an older pad observation is not seen, s
  double landing_pad_timeout_s = 2.5;  ///< landing: an observation this old is still recent, s
  /// landing.align_exit_m: the range measures the deck when the pad is this close horizontally, m
  double over_pad_m = 0.30;
  double range_timeout_s = 1.5;  ///< landing: the range unusable this long is held, s (0: never)
  double range_stale_timeout_s =
      0.3;  ///< range_filter.stale_timeout_s: an older estimate is unusable, s
  double lift_off_height_m = 0.25;  ///< touchdown.range_agree_m: the range's lift-off height, m
  /// The span of the vehicle states kept for an estimate without its deck datum, s.
  double history_s = 1.0;
  DeckPredictorConfig predictor;  ///< deck_predictor
  PadMotionConfig pad_motion;     ///< pad_motion
};

/// The deck as estimated at one control step.
struct DeckState {
  double stamp_s = 0.0;  ///< the step's time, s
  /// Deck height in the world: low-passed from the pad observations (deck_height_tau_s); before
  /// the pad was ever seen, approx_deck_height_m. m
  double height_w_m = 0.0;
  bool height_seen = false;  ///< the pad has been seen at least once (height_w_m from vision)
  /// The deck's vertical velocity in the world: the heave model's rate now; NaN without a model.
  double velocity_w_mps = std::numeric_limits<double>::quiet_NaN();
  /// The pad observation: valid, finite, age at most pad_timeout_s (seen) or
  /// landing_pad_timeout_s (recent; seen implies recent).
  bool pad_seen = false;
  bool pad_recent = false;
  bool new_pad = false;    ///< a pad observation not seen before, seen this step
  double pad_age_s = 0.0;  ///< the step's time minus the observation's capture, s
  /// Where the pad is now (valid when pad_recent): the pad track's prediction with pad_motion
  /// enabled and confident, else the observation's position. World, m
  Eigen::Vector2d pad_xy_w = Eigen::Vector2d::Zero();
  /// 1-sigma of pad_xy_w (pad_recent): the track's prediction's, else the observation's. m
  double pad_xy_std_m = std::numeric_limits<double>::quiet_NaN();
  /// The deck's roll and pitch from vision (pad_recent); NaN otherwise (unknown). rad
  double roll_rad = std::numeric_limits<double>::quiet_NaN();
  double pitch_rad = std::numeric_limits<double>::quiet_NaN();

  /// The range as guidance uses it: measured (range_ok), or held (range_held).
  bool range_ok = false;      ///< the range estimate valid, not stale, finite, not too old
  double rel_height_m = 0.0;  ///< vehicle above the deck by the range (held: predicted), m
  double rel_height_at_reading_m =
      std::numeric_limits<double>::quiet_NaN();  ///< at the last reading, m
  double rel_velocity_mps = 0.0;                 ///< relative vertical velocity, m/s
  double rel_velocity_stamp_s = 0.0;             ///< the time rel_velocity_mps is of, s
  /// The range's deck datum, of the same estimate as rel_*: the deck under the rangefinder in the
  /// world, m, and its vertical velocity, m/s. The compensated filter's own state brought to the
  /// step; for an estimate without it (the paper's filter), eq. (2) once, with the vehicle's state
  /// at the estimate's time and at the time its velocity is of; NaN when unknown.
  double range_deck_height_w_m = std::numeric_limits<double>::quiet_NaN();
  double range_deck_velocity_w_mps = std::numeric_limits<double>::quiet_NaN();
  double range_lost_s = 0.0;  ///< time since the range was last usable, s (0 while it is)
  /// The range unusable: the hold's deck datum (the deck's predicted heave, or the pad seen now)
  /// and the relative height and velocity it gives by eq. (2) (hold_ok), or why there is none
  /// (hold_why_not; empty with range_timeout_s 0). Not copied into rel_* : guidance decides where
  /// it holds.
  bool hold_ok = false;
  double held_height_m = 0.0;             ///< m
  double held_velocity_mps = 0.0;         ///< m/s
  double held_deck_velocity_w_mps = 0.0;  ///< the held deck's vertical velocity, m/s
  std::string hold_why_not;
  /// The range's last lift-off: usable, from at most lift_off_height_m to above it, s.
  double lift_off_s = -1e300;
  /// The rangefinder's mounting offset: pad height minus (vehicle z - range height), learned, m.
  double range_offset_m = 0.0;
  bool range_offset_learned = false;  ///< from enough pairs (the heave from the range, the hold)

  /// The prediction (null before the estimator's first update).
  const DeckPredictor* predictor = nullptr;
  DeckPrediction predict(DeckAxis axis, double t_s) const { return predictor->predict(axis, t_s); }
  bool confident(DeckAxis axis, double horizon_s) const {
    return predictor->confident(axis, horizon_s);
  }
  /// The stamp of the axis's newest sample, s.
  double lastStamp(DeckAxis axis) const { return predictor->channel(axis).lastStamp(); }
};

/// The deck's estimator. reset(), then update() once per control step.
class DeckEstimator {
 public:
  /// Pad observations paired with a usable range before the mounting offset counts as learned.
  static constexpr int kMinOffsetPairs = 10;

  explicit DeckEstimator(const DeckEstimatorConfig& config);
  /// Forget everything (a new flight) at stamp_s.
  void reset(double stamp_s);
  /// The approximate pad position (e.g. the vessel's GPS) at stamp_s (ignored when not finite);
  /// with `track`, also fed to the pad's motion (the approximate pad's velocity). reset() keeps it
  /// and feeds it again.
  void setApproximatePad(double stamp_s, const Eigen::Vector2d& xy_w, bool track);
  /// One control step at stamp_s. Returns state().
  const DeckState& update(double stamp_s, const VehicleState& vehicle, const PadObservation& pad,
                          const RangeEstimate& range);
  const DeckState& state() const { return state_; }

  const DeckPredictor& predictor() const { return predictor_; }
  const PadMotionEstimator& padMotion() const { return motion_; }
  const std::optional<Eigen::Vector2d>& approximatePad() const { return approx_pad_xy_w_; }
  /// pad_motion: the track's prediction at stamp_s when enabled, valid and within max_track_std_m.
  std::optional<PadMotionPrediction> trackedPad(double stamp_s) const;
  /// The search's centre at stamp_s: the tracked pad, else the approximate pad moved along with
  /// its estimated velocity since its last fix (pad_motion enabled), else the approximate pad;
  /// nullopt when neither is known. `velocity_w`, when given, receives its velocity (m/s).
  std::optional<Eigen::Vector2d> searchCentre(double stamp_s,
                                              Eigen::Vector2d* velocity_w = nullptr) const;

 private:
  void feedPredictor(const VehicleState& vehicle, const PadObservation& pad);
  void hold(const VehicleState& vehicle, const PadObservation& pad);

  DeckEstimatorConfig config_;
  DeckState state_;
  DeckPredictor predictor_;
  PadMotionEstimator motion_;
  StateHistory vehicle_history_;  ///< for an estimate without its deck datum
  std::optional<Eigen::Vector2d> approx_pad_xy_w_;
  double approx_stamp_s_ = 0.0;  ///< when the approximate pad was last set, s
  double deck_z_w_ = 0.0;
  bool deck_seen_ = false;
  double last_pad_stamp_s_ = -1e300;
  double heave_offset_m_ = 0.0;
  int heave_offset_n_ = 0;
  double last_range_ok_s_ = -1e300;
  double lift_off_s_ = -1e300;
  bool range_low_ = false;  ///< the range was last usable at most lift_off_height_m
};

}  // namespace deckland
