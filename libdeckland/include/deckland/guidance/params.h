#pragma once
/// \file
/// \brief Typed parameters of guidance, the landing state machine, missions and the range filter.
///
/// Every field has its unit in its name or comment, a default that fits the paper's scenario
/// (max tracking altitude 4 m, a 70 cm pad, motor cut under 0.10 m, 0.5 m peak-to-peak heave at
/// 0.4-1.3 rad/s) and a range checked by validate(). Each key of `config/landing.yaml` is declared
/// once, in the tables of libdeckland/src/config/landing_tables.cpp (docs/landing_config.md).
/// Heights called "altitude" here are heights of the body origin above the deck, m.

#include <string>

#include "deckland/estimation/deck_estimator.h"
#include "deckland/estimation/deck_predictor.h"
#include "deckland/estimation/latency.h"
#include "deckland/estimation/pad_motion.h"
#include "deckland/estimation/range_filter.h"
#include "deckland/estimation/touchdown_detector.h"
#include "deckland/guidance/height_check.h"

namespace deckland {

/// Which horizontal tracking law runs in holding, descending, compensation and landing.
enum class HorizontalLaw {
  kPi,    ///< eq. (3)-(4): PI on the vision-relative horizontal error (the paper's)
  kPbvs,  ///< ViSP vpServo PBVS look-and-move (needs the camera-frame PadEstimate and bMc)
};
std::string toString(HorizontalLaw law);

/// When landing makes its final descent (docs/guidance.md "Calm-window touchdown").
enum class TouchdownTiming {
  kImmediate,   ///< the paper's: descend as soon as the deck is level and the vehicle aligned
  kCalmWindow,  ///< wait for a predicted quiet moment of the deck (DeckPredictor), then descend
};
std::string toString(TouchdownTiming timing);

/// What confirms the touchdown before the motor cut (docs/guidance.md "Touchdown confirmation").
enum class TouchdownConfirmation {
  kRange,        ///< the paper's: the range filter's height under cut_height_m
  kMultiSensor,  ///< range, accelerometer spike and thrust fall agree (TouchdownDetectorConfig)
  kAuto,  ///< multi_sensor once an accelerometer and a thrust sample have both been received, range
          ///< before
};
std::string toString(TouchdownConfirmation confirmation);

/// Horizontal platform tracking, eq. (3)-(4): p* = p_plat + Kp e + Ki int(e).
struct HorizontalPiParams {
  double kp = 0.3;                     ///< proportional gain, dimensionless, [0, 5]
  double ki_per_s = 0.5;               ///< integral gain, 1/s, [0, 5]
  double max_correction_m = 1.0;       ///< |Kp e + Ki int e| limit (output limit), m, (0, 10]
  double max_integral_m = 0.5;         ///< |Ki int e| limit (anti-windup clamp), m, [0, 10]
  double max_setpoint_offset_m = 2.0;  ///< |p* - p_d| limit, m, (0, 20]
  void validate() const;
};

/// Gust feed-forward (GustFeedForward in laws.h): the horizontal acceleration the tilt does not
/// explain, high-passed, turned into a position-setpoint offset against it.
struct GustFeedForwardParams {
  bool enabled = true;  ///< offset the setpoint against gusts; false: the paper's setpoint
  double compliance_s2 =
      0.58;  ///< autopilot's steady offset per m/s^2 of disturbance, s^2, (0, 10]
  double velocity_noise_mps =
      0.05;  ///< 1-sigma noise of the velocity estimate per sample, m/s, (0, 5]
  double disturbance_std_mps2 = 0.5;  ///< 1-sigma of the disturbance acceleration, m/s^2, (0, 20]
  double disturbance_tau_s = 2.0;     ///< its correlation time (Gauss-Markov), s, (0, 60]
  double washout_tau_s =
      3.0;  ///< high-pass time constant (steady wind left to the autopilot), s, (0, 120]
  double max_accel_mps2 = 3.0;  ///< disturbance estimate norm limit, m/s^2, (0, 20]
  double max_offset_m = 0.4;    ///< |offset| limit, m, (0, 2]
  double max_gap_s = 0.5;  ///< a longer gap between vehicle states restarts the observer, s, (0, 5]
  void validate() const;
};

/// PBVS look-and-move (Fig. 3 of the paper) with vpServo, eye-in-hand.
struct PbvsParams {
  double lambda_per_s = 1.0;   ///< vpServo gain, 1/s, (0, 10]
  double lead_time_s = 1.3;    ///< p* = p_d + v_xy * lead_time, s, (0, 10]
  double max_speed_mps = 1.5;  ///< limit of the horizontal task velocity, m/s, (0, 10]
  void validate() const;
};

/// Vertical platform compensation, eq. (5)-(6).
struct VerticalParams {
  double descent_gain_per_s =
      0.5;  ///< v_desc(h) = -clamp(gain h, min_descent, max_descent), 1/s, (0, 5]
  double min_descent_mps = 0.15;  ///< slowest commanded relative descent, m/s, (0, max_descent_mps]
  double max_descent_mps = 0.5;   ///< fastest commanded relative descent, m/s, (0, 3]
  double kp_velocity = 1.0;  ///< Kp of eq. (5) on e_vz = v_desc - v_rel, dimensionless, [0, 10]
  double max_lead_m = 0.6;   ///< |p*_z - p_z| limit of the integrated setpoint (eq. (6)), m, (0, 5]
  double max_down_speed_mps = 1.0;  ///< limit of v*_z downwards, m/s, (0, 5]
  double max_up_speed_mps = 1.5;    ///< limit of v*_z upwards, m/s, (0, 5]
  double max_accel_mps2 = 2.0;      ///< limit of the change of v*_z, m/s^2, (0, 20]
  void validate() const;
};

/// Inspection: circles of growing radius (an Archimedean spiral) around the approximate pad.
struct InspectionParams {
  double start_radius_m = 1.0;  ///< radius of the first circle, m, [0, 50]
  double radius_step_m = 1.5;   ///< radius growth per revolution, m, (0, 20]
  double max_radius_m =
      12.0;  ///< beyond it the spiral restarts at start_radius_m, m, (start_radius_m, 200]
  double speed_mps = 1.0;  ///< ground speed of the setpoint along the circles, m/s, (0, 10]
  void validate() const;
};

/// Calm-window touchdown (landing.touchdown_timing: calm_window): t* minimises the predicted
/// J(t) = (v_deck,z(t) / speed_scale_mps)^2 + (tilt(t) / tilt_scale_rad)^2 over the reachable
/// touchdown times; the vehicle waits, then descends at final_speed_mps relative to the deck.
struct CalmWindowParams {
  double final_speed_mps = 0.135;  ///< relative descent speed of the final approach, m/s, (0, 1]
  double search_s = 3.0;           ///< touchdown times searched beyond the earliest, s, (0, 20]
  double search_step_s = 0.1;      ///< step of that search, s, (0, 1]
  double speed_scale_mps =
      0.2;  ///< deck vertical speed weighing as much as tilt_scale_rad, m/s, (0, 5]
  double tilt_scale_rad = 0.025;  ///< deck tilt weighing as much as speed_scale_mps, rad, (0, 1]
  double refine_s = 0.5;  ///< the planned t* may move this much as predictions refresh, s, [0, 5]
  double max_wait_s = 10.0;      ///< longest wait for a window, then the fall-back, s, (0, 120]
  bool deck_velocity_ff = true;  ///< feed the predicted deck vertical velocity forward
  double ff_lead_s = 0.3;  ///< the velocity fed forward is predicted this far ahead, s, [0, 2]
  double confidence_wait_s =
      120.0;  ///< longest wait for a confident heave prediction, then the fall-back, s, [0, 120]
  bool measured_deck_velocity_ff =
      true;  ///< without a confident prediction, feed forward the measured deck velocity
  double measured_ff_max_age_s =
      0.1;  ///< ... only while its relative velocity is at most this old, s, [0, 1]
  bool tilt_without_confidence =
      true;  ///< roll and pitch enter J wherever modelled, not only where confident
  double max_cost =
      1.0;  ///< a window is taken only when J(t*) is at most this, dimensionless, (0, 1e6]
  bool meet_at_planned_time = true;  ///< the final approach's speed is set to meet the deck at t*
  double max_meet_speed_ratio =
      1.0;  ///< upper end of that speed, x final_speed_mps (lower end 0.75), [1, 2]
  double approach_kp_velocity =
      0.5;  ///< Kp of eq. (5) in the final approach and the fall-back, dimensionless, [0, 10]
  bool best_window_after_wait =
      true;  ///< after max_wait_s the best reachable t* is taken, whatever its J
  int relaxed_replans =
      1;  ///< interrupted relaxed approaches planned again before the fall-back, [0, 10]
  bool level_at_touchdown =
      true;  ///< a planned approach goes on while the deck is predicted level at t*
  bool recheck_at_start =
      true;  ///< the approach starts only while the refreshed J(t*) is within max_cost
  bool start_with_pad_seen =
      true;  ///< the approach starts only while the pad is seen (not merely recent)
  double wait_height_m = 0.25;  ///< wait at this relative height while the pad is seen steadily, m,
                                ///< 0 (off) or (cut_height_m, landing_height_m)
  double wait_height_max_error_m = 0.04;  ///< "steadily": horizontal error within this, m, (0, 1]
  double wait_height_settle_s = 1.0;      ///< ... for this long, s, [0, 10]
  double wait_kp_velocity =
      0.5;  ///< Kp of eq. (5) while waiting for the window, dimensionless, [0, 10]
  double max_wait_confident_s =
      15.0;  ///< longest wait while the heave is predicted with confidence, s, [0, 120]
  double approach_recheck_until_s =
      0.8;  ///< J(t*) rechecked in the approach until this long before t*, s, 0 (off) or [0.2, 5]
  double approach_max_cost =
      2.0;  ///< above this rechecked J the approach is broken off, dimensionless, (0, 1e6]
  double approach_retime_until_s =
      0.3;  ///< t* moved to the least J in reach until this long before it, s, 0 (off) or [0.1, 5]
  void validate() const;
};

/// The landing state machine's thresholds and timeouts.
struct StateMachineParams {
  HorizontalLaw horizontal_law = HorizontalLaw::kPi;  ///< horizontal tracking law, pi or pbvs
  double max_tracking_altitude_m =
      4.0;  ///< initialization/ascending/inspection height, m, (min_tracking_altitude_m, 20]
  double min_tracking_altitude_m =
      1.0;  ///< end of descending, start of compensation, m, [0.3, max_tracking_altitude_m)
  double altitude_tolerance_m = 0.15;  ///< "at an altitude" when within it, m, (0, 2]
  double approx_deck_height_m =
      0.5;  ///< deck height in the world before the pad is seen, m, [-1000, 1000]
  double deck_height_tau_s = 3.0;  ///< low-pass time constant of the seen deck height, s, (0, 60]
  double vertical_speed_mps =
      0.5;                         ///< speed of the altitude waypoints (climb/descend), m/s, (0, 5]
  double transit_speed_mps = 1.5;  ///< initialization's flight to the approximate pad, m/s, (0, 10]
  double position_tolerance_m = 0.5;  ///< "reached" the initialization point, m, (0, 10]
  double align_enter_m =
      0.15;  ///< aligned when the horizontal error is under it, m, (0, align_exit_m]
  double align_exit_m = 0.30;     ///< misaligned when over it (hysteresis), m, (0, 5]
  double pad_timeout_s = 0.5;     ///< pad observation older than this: lost, s, (0, 10]
  double ascend_timeout_s = 6.0;  ///< ascending still lost after it: inspection, s, (0, 600]
  double landing_height_m =
      0.35;  ///< compensation -> landing under this relative height, m, (cut_height_m, 2]
  double cut_height_m = 0.10;         ///< motor cut under this relative height, m, (0, 0.5]
  double max_deck_roll_rad = 0.087;   ///< deck roll limit for landing (5 deg), rad, (0, 0.8]
  double max_deck_pitch_rad = 0.087;  ///< deck pitch limit for landing (5 deg), rad, (0, 0.8]
  double touchdown_align_m = 0.12;    ///< horizontal error limit at the motor cut, m, (0, 1]
  /// The final descent above the cut height needs the pad seen within this (the error is
  /// otherwise the last observation's carried by a drifting state estimate), s,
  /// (0, landing_pad_timeout_s]
  double touchdown_pad_age_s = 1.5;
  double max_touchdown_speed_mps =
      0.6;  ///< |relative vertical speed| limit at the cut, m/s, (0, 3]
  double abort_backoff_m =
      0.5;             ///< after an abort, hold at min_tracking_altitude_m + this, m, [0, 5]
  int max_aborts = 3;  ///< aborts before giving up, [1, 100]
  double max_attempt_s = 45.0;  ///< compensation + landing longer than this: abort, s, (0, 600]
  double landing_pad_timeout_s =
      2.5;  ///< in landing, a pad observation this old still counts, s, [pad_timeout_s, 10]
  double compensation_pad_timeout_s =
      2.5;  ///< in compensation, the pad unseen this long holds before the abort, s,
            ///< [pad_timeout_s, landing_pad_timeout_s]
  double range_timeout_s = 1.5;  ///< the range unusable this long holds before the abort, s, [0, 5]
  bool reacquire_climb = true;   ///< the pad unseen close to the deck: climb to see it again
  double misalign_timeout_s =
      3.0;  ///< misaligned this long holds (no descent) before the abort, s, [0, 30]
  double control_period_max_s = 0.5;  ///< larger steps reset the integrators, s, (0, 5]
  TouchdownTiming touchdown_timing =
      TouchdownTiming::kCalmWindow;  ///< when the final descent starts, immediate or calm_window
  TouchdownConfirmation touchdown_confirmation =
      TouchdownConfirmation::kAuto;  ///< what confirms the touchdown, range, multi_sensor or auto
  void validate() const;
};

/// Mission tasks other than land (docs/architecture.md mission format).
struct MissionParams {
  double vertical_speed_mps = 1.0;    ///< takeoff/climb/descend setpoint speed, m/s, (0, 5]
  double altitude_tolerance_m = 0.2;  ///< takeoff/climb/descend done within it, m, (0, 2]
  double position_tolerance_m = 0.3;  ///< cruise done within it of the target, m, (0, 10]
  double settle_speed_mps = 0.3;      ///< and with the vehicle slower than this, m/s, (0, 5]
  void validate() const;
};

/// Everything `config/landing.yaml` holds.
struct LandingConfig {
  RangeFilterConfig range_filter;
  HorizontalPiParams horizontal;
  GustFeedForwardParams gust_ff;  ///< the gust feed-forward of the horizontal setpoint (laws.h)
  PbvsParams pbvs;
  VerticalParams vertical;
  InspectionParams inspection;
  StateMachineParams landing;
  MissionParams mission;
  DeckPredictorConfig deck_predictor;  ///< the deck-motion model (deck_predictor.h)
  CalmWindowParams calm_window;
  TouchdownDetectorConfig touchdown;  ///< landing.touchdown_confirmation: multi_sensor
  LatencyConfig latency;              ///< latency compensation of the range (latency.h)
  PadMotionConfig pad_motion;  ///< pad velocity, feed-forward, intercept, search (pad_motion.h)
  StateSmootherConfig state_estimate;  ///< smoothing of the autopilot's position (latency.h)
  HeightCheckParams height_check;      ///< the range against camera and odometry (height_check.h)
  void validate() const;               ///< every section's, and the checks across sections
};

/// Read `config/landing.yaml` (every key optional, unknown keys refused). Throws InputError.
LandingConfig loadLandingConfig(const std::string& path);
/// The same from YAML text; `name` stands for the file name in messages.
LandingConfig parseLandingConfig(const std::string& yaml_text,
                                 const std::string& name = "<landing>");

/// The DeckEstimator's parameters from the landing config's sections (landing, range_filter,
/// touchdown, deck_predictor, pad_motion).
DeckEstimatorConfig deckEstimatorConfig(const LandingConfig& config);

}  // namespace deckland
