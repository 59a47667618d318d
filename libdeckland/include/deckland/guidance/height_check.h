#pragma once
/// \file
/// \brief The height-consistency check (`height_check:`, beyond the paper): the range's relative
/// height, which alone decides the final approach and the motor cut, must agree with the height
/// the camera and the odometry give the vehicle above the pad. A false echo (a rope, a railing,
/// a net under the sonar) that the range filter follows then vetoes the entry into landing and
/// the motor cut instead of cutting the motors in the air (docs/guidance.md "Height
/// consistency").
///
/// Two references, each the height of the body origin above the pad, plus `range_offset_m`
/// (what the range reads minus that height: the rangefinder's mounting):
/// - the camera: the last reliable pad estimate cMp through the camera mounting bMc and the
///   vehicle's attitude, its vertical component h_c = -(R_wb (t_bc + R_bc t_cp))_z, carried to
///   now by the vehicle's own vertical motion since the capture; while the estimate is at most
///   `camera_max_age_s` old;
/// - the odometry: the vehicle's height now minus the pad's height in the world at its last
///   valid observation (PadObservation::position_w.z()), while that is at most `pad_max_age_s`
///   old.
/// Each agrees when |range - reference| <= tolerance_m + the deck's possible motion since the
/// reference's capture: max_deck_speed_mps times its age, at most the span of the pad heights
/// seen over `heave_window_s` (the heave seen; vision only, so the range cannot vouch for itself
/// through the deck predictor, which the range feeds over the pad).
///
/// Without any reference (the camera too close to see a tag, the pad observation too old) the
/// last verdict with a reference stands for `agreement_hold_s`; after it, with no reference, the
/// range is not vouched for and the check vetoes. A range that is not usable is not judged (the
/// range's own timeouts and hold decide then).

#include <Eigen/Geometry>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "deckland/types.h"

namespace deckland {

/// `height_check:` of config/landing.yaml.
struct HeightCheckParams {
  bool enabled = true;  ///< false: the range alone, as the paper
  /// The largest disagreement of range and reference that counts as agreement, before the
  /// deck's motion since the reference's capture is added, m, (0, 2]
  double tolerance_m = 0.10;
  /// What the range reads minus the body origin's height above the pad (a sensor mounted below
  /// base_link reads less: negative), m, [-1, 1]
  double range_offset_m = 0.0;
  double camera_max_age_s = 0.3;  ///< an older camera estimate is no reference, s, (0, 5]
  double pad_max_age_s = 2.5;     ///< an older pad observation is no odometry reference, s, (0, 10]
  double max_deck_speed_mps = 1.0;  ///< the deck's vertical speed at most, m/s, [0, 10]
  /// The span of the pad heights seen over this bounds the deck's motion (the heave seen), s,
  /// 0 (off) or [2, 120]
  double heave_window_s = 20.0;
  /// Without a reference, the last verdict with one stands this long, s, [0, 10]
  double agreement_hold_s = 1.0;
  void validate() const;
};

/// The check's result at one step.
struct HeightCheckVerdict {
  bool judged = false;     ///< enabled and the range usable: consistent means something
  bool consistent = true;  ///< false: the range is not vouched for (veto)
  double range_m = std::numeric_limits<double>::quiet_NaN();  ///< the range's relative height, m
  /// The references' expected range (NaN: unavailable) and their allowed disagreement, m.
  double camera_m = std::numeric_limits<double>::quiet_NaN();
  double camera_allow_m = 0.0;
  double odometry_m = std::numeric_limits<double>::quiet_NaN();
  double odometry_allow_m = 0.0;
  bool held = false;  ///< no reference now: the last verdict with one (within agreement_hold_s)
  /// Why it vetoes, e.g. "the range says 0.08 m, the camera 1.12 +- 0.12 m" ("" when consistent).
  std::string why;
};

/// What the check has done since reset(): steps judged, steps each reference was used, steps
/// held on the last verdict, steps it disagreed, and disagreements begun (vetoes).
struct HeightCheckCounters {
  long judged = 0;
  long camera = 0;
  long odometry = 0;
  long held = 0;
  long disagreeing = 0;
  long vetoes = 0;
};

/// The check. reset() for a new flight, update() once per control step.
class HeightConsistencyCheck {
 public:
  explicit HeightConsistencyCheck(const HeightCheckParams& params);
  void reset();
  /// One step at now_s: the vehicle state, the latest pad observation, the latest camera
  /// estimate (with bMc), and the range's relative height when usable. Non-finite inputs make
  /// the reference they feed unavailable.
  const HeightCheckVerdict& update(double now_s, const VehicleState& vehicle,
                                   const PadObservation& pad,
                                   const std::optional<PadEstimate>& camera,
                                   const Eigen::Isometry3d& bMc, bool range_usable,
                                   double range_height_m);
  const HeightCheckVerdict& verdict() const { return verdict_; }
  const HeightCheckCounters& counters() const { return counters_; }
  /// The disagreement began at this step (one veto, for the record).
  bool vetoStarted() const { return veto_started_; }

 private:
  void observeCamera(double now_s, const VehicleState& vehicle,
                     const std::optional<PadEstimate>& camera, const Eigen::Isometry3d& bMc);
  void observePad(const PadObservation& pad);
  double deckMotion(double age_s) const;  // the deck's possible motion over age_s, m

  HeightCheckParams params_;
  HeightCheckVerdict verdict_;
  HeightCheckCounters counters_;
  bool veto_started_ = false;
  // The last reliable camera estimate: the body's height above the pad then, the vehicle's height
  // at its capture (estimated), and its capture stamp.
  double camera_h_m_ = std::numeric_limits<double>::quiet_NaN();
  double camera_vehicle_z_m_ = 0.0;
  double camera_stamp_s_ = std::numeric_limits<double>::quiet_NaN();
  // The last valid pad observation's height in the world and its capture stamp.
  double pad_z_m_ = std::numeric_limits<double>::quiet_NaN();
  double pad_stamp_s_ = std::numeric_limits<double>::quiet_NaN();
  std::deque<std::pair<double, double>> heave_;  ///< (stamp, pad z) over heave_window_s
  // The last verdict with a reference: when, and whether it agreed.
  double last_judged_s_ = -std::numeric_limits<double>::infinity();
  bool last_agreed_ = false;
  bool disagreeing_ = false;
};

}  // namespace deckland
