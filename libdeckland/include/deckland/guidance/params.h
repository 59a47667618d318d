#pragma once
/// \file
/// \brief Typed parameters of guidance, the landing state machine, missions and the range filter.
///
/// Every field has its unit in its name or comment, a default that fits the paper's scenario
/// (max tracking altitude 4 m, a 70 cm pad, motor cut under 0.10 m, 0.5 m peak-to-peak heave at
/// 0.4-1.3 rad/s) and a range checked by validate(). `config/landing.yaml` documents each key.
/// Heights called "altitude" here are heights of the body origin above the deck, m.

#include <string>

#include "deckland/estimation/deck_predictor.h"
#include "deckland/estimation/latency.h"
#include "deckland/estimation/pad_motion.h"
#include "deckland/estimation/range_filter.h"
#include "deckland/estimation/touchdown_detector.h"

namespace deckland {

/// Which horizontal tracking law runs in holding, descending, compensation and landing.
enum class HorizontalLaw {
  kPi,    ///< eq. (3)-(4): PI on the vision-relative horizontal error (the paper's)
  kPbvs,  ///< ViSP vpServo PBVS look-and-move (needs the camera-frame PadEstimate and bMc)
};
std::string toString(HorizontalLaw law);

/// When landing makes its final descent (beyond the paper, docs/guidance.md "Calm-window touchdown").
enum class TouchdownTiming {
  kImmediate,   ///< the paper's: descend as soon as the deck is level and the vehicle aligned
  kCalmWindow,  ///< wait for a predicted quiet moment of the deck (DeckPredictor), then descend
};
std::string toString(TouchdownTiming timing);

/// The calm window's fall-back descent (calm_window.fallback_descent).
enum class CalmFallback {
  kPaper,   ///< eq. (5), no feed-forward (the paper's descent)
  kShaped,  ///< the final approach at final_speed_mps relative to the deck, deck velocity fed forward
};
std::string toString(CalmFallback fallback);

/// What confirms the touchdown before the motor cut (docs/guidance.md "Touchdown confirmation").
enum class TouchdownConfirmation {
  kRange,        ///< the paper's: the range filter's height under cut_height_m
  kMultiSensor,  ///< range, accelerometer spike and thrust fall agree (TouchdownDetectorConfig)
  /// multi_sensor once an accelerometer and a thrust sample have both been received (ever), range
  /// before: an integration that feeds neither flies the paper's cut, one that feeds both is
  /// protected, and a source that goes stale after it was seen vetoes the cut (no silent fallback).
  kAuto,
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

/// Gust feed-forward (beyond the paper, GustFeedForward in laws.h): the horizontal acceleration
/// the tilt does not explain, high-passed, turned into a position-setpoint offset that pushes
/// against it before it shows as an error of eq. (3).
struct GustFeedForwardParams {
  /// On by default since session 8 (3 m/s gusts 100 % landed against 45 %, docs/results.md);
  /// false: the paper's setpoint, unchanged.
  bool enabled = true;
  /// The autopilot's steady position offset per m/s^2 of disturbance acceleration it must resist:
  /// 1 / (position gain * velocity gain) of a cascaded P / PI position controller (PX4's defaults
  /// MPC_XY_P 0.95 1/s, MPC_XY_VEL_P_ACC 1.8 1/s: 0.58 s^2). s^2, (0, 10]
  double compliance_s2 = 0.58;
  /// 1-sigma white noise of the velocity estimate per sample (the filter's measurement noise):
  /// larger trusts the thrust model more and follows a gust more slowly. m/s, (0, 5]
  double velocity_noise_mps = 0.05;
  double disturbance_std_mps2 = 0.5;  ///< 1-sigma of the disturbance acceleration, m/s^2, (0, 20]
  double disturbance_tau_s = 2.0;     ///< its correlation time (Gauss-Markov), s, (0, 60]
  /// The autopilot's velocity integrator takes a steady disturbance (a steady wind) itself; only
  /// what changes faster than this is fed forward (first-order high-pass). s, (0, 120]
  double washout_tau_s = 3.0;
  double max_accel_mps2 = 3.0;  ///< the disturbance estimate clamped to this norm (contacts), m/s^2, (0, 20]
  double max_offset_m = 0.4;    ///< |offset| limit, m, (0, 2]
  double max_gap_s = 0.5;       ///< a longer gap between vehicle states restarts the observer, s, (0, 5]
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
  /// Descent-rate law v_desc(h) = -clamp(descent_gain_per_s * h, min_descent_mps, max_descent_mps)
  double descent_gain_per_s = 0.5;  ///< 1/s, (0, 5]
  double min_descent_mps = 0.15;    ///< slowest commanded relative descent, m/s, (0, max_descent]
  double max_descent_mps = 0.5;     ///< fastest commanded relative descent, m/s, (0, 3]
  double kp_velocity = 1.0;         ///< Kp on e_vz = v_desc - v_rel, dimensionless, [0, 10] eq. (5)
  double max_lead_m = 0.6;  ///< |p*_z - p_z| limit of the integrated setpoint (eq. (6)), m, (0, 5]
  double max_down_speed_mps = 1.0;  ///< limit of v*_z downwards, m/s, (0, 5]
  double max_up_speed_mps = 1.5;    ///< limit of v*_z upwards, m/s, (0, 5]
  double max_accel_mps2 = 2.0;      ///< limit of the change of v*_z, m/s^2, (0, 20]
  void validate() const;
};

/// Inspection: circles of growing radius (an Archimedean spiral) around the approximate pad.
struct InspectionParams {
  double start_radius_m = 1.0;  ///< radius of the first circle, m, [0, 50]
  double radius_step_m = 1.5;   ///< radius growth per revolution, m, (0, 20]
  double max_radius_m = 12.0;   ///< beyond it the spiral restarts at start_radius, m, (start, 200]
  double speed_mps = 1.0;       ///< ground speed of the setpoint along the circles, m/s, (0, 10]
  void validate() const;
};

/// Calm-window touchdown (landing.touchdown_timing: calm_window). In landing, the touchdown time
/// t* is chosen among the times the final approach can reach, now + T_desc ... now + T_desc +
/// search_s (T_desc = (h - cut_height_m) / final_speed_mps), as the minimum of the predicted
///     J(t) = (v_deck,z(t) / speed_scale_mps)^2 + (tilt(t) / tilt_scale_rad)^2
/// (tilt = sqrt(roll^2 + pitch^2)); the vehicle waits at landing_height_m until now + T_desc
/// reaches t*, then descends at final_speed_mps relative to the deck, with the predicted deck
/// velocity fed forward.
struct CalmWindowParams {
  double final_speed_mps = 0.135;  ///< relative descent speed of the final approach, m/s, (0, 1]
  double search_s = 3.0;           ///< touchdown times searched beyond the earliest, s, (0, 20]
  double search_step_s = 0.1;      ///< step of that search, s, (0, 1]
  double speed_scale_mps = 0.2;    ///< deck vertical speed weighing as much as tilt_scale, m/s, (0, 5]
  double tilt_scale_rad = 0.025;   ///< deck tilt weighing as much as speed_scale, rad, (0, 1]
  double refine_s = 0.5;           ///< the planned t* may move this much as predictions refresh, s, [0, 5]
  double max_wait_s = 10.0;        ///< longest wait for the window; then the fall-back, s, (0, 120]
  bool deck_velocity_ff = true;    ///< feed the predicted deck vertical velocity forward
  /// The velocity fed forward is the one predicted this far ahead (the autopilot's lag), s, [0, 2]
  double ff_lead_s = 0.3;
  /// Longest wait in landing for the heave to be predicted with confidence over the final
  /// approach; then the fall-back at once (max_wait_s still bounds the whole wait), s, [0, 120]
  double confidence_wait_s = 120.0;
  /// What the fall-back flies (no window found): the paper's descent (eq. (5)) or the shaped
  /// final approach (final_speed_mps relative to the deck, the deck velocity fed forward).
  CalmFallback fallback_descent = CalmFallback::kShaped;
  /// Where no confident prediction exists, feed forward the deck velocity measured: the
  /// vehicle's vertical velocity minus the range filter's relative velocity (eq. (2)), the former
  /// taken at the time the latter is of (RangeEstimate::velocity_stamp_s).
  bool measured_deck_velocity_ff = true;
  /// ... and only while that relative velocity is at most this old, s: across an uncompensated
  /// sensor latency (latency.compensation: false) the fed-forward loop oscillates. Compensated,
  /// its age is 0; uncompensated, the latency plus the time since the last reading.
  double measured_ff_max_age_s = 0.1;
  /// Roll and pitch enter J wherever the predictor has a model of them, not only where it is
  /// confident (their errors are scored only after a horizon's worth of time, rarely within a
  /// landing: without this the tilt seldom counts).
  bool tilt_without_confidence = true;
  /// A window is taken only when J(t*) is at most this; otherwise the search goes on at the next
  /// step (until max_wait_s), dimensionless, (0, 1e6] (1e6: the best reachable is always taken)
  double max_cost = 1.0;
  /// The final approach meets the deck at t*: its relative speed is (h - cut_height_m) / (t* -
  /// now), kept within [0.75, max_meet_speed_ratio] x final_speed_mps, instead of final_speed_mps
  /// throughout (a range filter that lags makes a constant command arrive early, where the tilt
  /// has moved on).
  bool meet_at_planned_time = true;
  /// Upper end of that speed, x final_speed_mps, [1, 2] (the lower end is 0.75).
  double max_meet_speed_ratio = 1.0;
  /// Kp of eq. (5) on the relative velocity in the final approach and the shaped fall-back,
  /// dimensionless, [0, 10] (the range filter's relative velocity lags: with the autopilot's lag,
  /// a gain of 1 leaves the descent oscillating).
  double approach_kp_velocity = 0.5;
  /// The heave enters the plan wherever the predictor has a model of it, not only where it is
  /// confident over the final approach (measured worse than waiting: docs/results.md, session 11).
  bool heave_without_confidence = false;
  /// After max_wait_s without a window, the best reachable touchdown time within search_s is
  /// taken, whatever its J and the heave's confidence (the deck's tilt and heave still chosen
  /// on the model), rather than the fall-back descending at once; the fall-back only when
  /// nothing is admissible search_s later.
  bool best_window_after_wait = true;
  /// With best_window_after_wait, how many times a final approach interrupted past that deadline
  /// (deck not level, vehicle not aligned) is planned again (over the next search_s) before the
  /// fall-back; 0: the fall-back at once.
  int relaxed_replans = 1;
  /// A planned final approach (not the fall-back) goes on while the deck is level *at its planned
  /// touchdown time* by the predicted roll and pitch, though the deck seen now is not (a steep,
  /// fast sea: the deck is level for less than the approach takes). The motor cut still needs the
  /// deck seen level (landing.max_deck_roll_rad / max_deck_pitch_rad). false: the tilt now, as in
  /// the paper's descent.
  bool level_at_touchdown = true;
  /// The final approach starts only while the refreshed J(t*) is still at most max_cost; a plan
  /// whose J has risen past it by then is dropped and the search goes on (until max_wait_s).
  /// false: a plan once made is flown whatever its J at the start (refine_s still bounds t*).
  bool recheck_at_start = true;
  /// The final approach starts only while the pad is seen (landing.pad_timeout_s), not merely
  /// recent (landing_pad_timeout_s): blind, the horizontal error is the last observation's carried
  /// by the state estimate, which drifts (a GPS-like estimate by decimetres in the seconds of
  /// waiting). A plan whose start finds the pad unseen waits for it until its touchdown time is
  /// missed (refine_s), then the search goes on. false: started blind as well.
  bool start_with_pad_seen = true;
  /// Waiting at landing_height_m for the window (no final approach flown, not the fall-back), the
  /// pad unseen for landing.pad_timeout_s: back to compensation at once, which climbs to see it
  /// again (needs landing.reacquire_climb) and comes back to landing when aligned. With the key
  /// the wait's clock (max_wait_s) runs from the attempt's first entry into landing across every
  /// re-entry (this climb, reacquire_climb's, misaligned); without it each entry starts it anew.
  /// With start_with_pad_seen no approach starts blind, so waiting blind only ends in
  /// landing_pad_timeout_s's abort (the whole descent again). false: wait blind (measured better
  /// on faults.yaml, docs/results.md "Session 16"). Without landing.reacquire_climb there is no
  /// climb (compensation would only hold the height, blind), only the kept clock.
  bool reacquire_while_waiting = false;
  /// The wait's clock (max_wait_s) runs from the attempt's first entry into landing across every
  /// re-entry (misaligned in landing, reacquire_climb's climb), as with reacquire_while_waiting
  /// but without its climb; false: each entry into landing starts the wait anew (gusts that push
  /// the vehicle off the pad again and again then wait max_wait_s each time, into
  /// landing.max_attempt_s's abort). The kept wait is max_wait_confident_s's if the heave was
  /// predicted with confidence when landing was left (until the re-entry's first search).
  bool wait_per_attempt = false;
  /// Waiting at landing_height_m for the window (plan made, no final approach flown), the vehicle
  /// is held no higher than landing_height_m + this above the deck: above it, brought back down
  /// (no faster than final_speed_mps, on a measured range only). Without it nothing pulls a
  /// vehicle that is not allowed lower back down, and the deck-velocity feed-forward's noise and
  /// bias drift it up, lengthening the final approach and the horizon it must be predicted over.
  /// 0: off. m, 0 or [0.05, 2].
  double wait_ceiling_m = 0.0;
  /// Waiting in landing for the window (plan made, no final approach flown) with the pad seen
  /// steadily (wait_height_max_error_m, wait_height_settle_s), the vehicle is brought down from
  /// landing_height_m to this relative height (no faster than final_speed_mps, on a measured
  /// range only) and held there, up to wait_ceiling_m above it; otherwise it goes back up to
  /// landing_height_m, where the camera's view is wider. Low over the pad the camera sees the centre tag larger and
  /// measures the deck's tilt better (on rough.yaml about 0.3 deg of error at 0.25 m, 1 deg at
  /// 0.40 m), and the final approach is shorter: a nearer horizon to predict. But the view is
  /// smaller, so gusts and a wandering state estimate lose the pad sooner (docs/results.md
  /// "Session 21", "Session 22"). The default since session 24, with wait_kp_velocity 0.5 and
  /// latency.compensation (docs/results.md "Session 24"). 0: off (the wait at landing_height_m).
  /// m, 0 or (cut_height_m, landing_height_m).
  double wait_height_m = 0.25;
  /// wait_height_m goes down only once the pad has been seen without a break for
  /// wait_height_settle_s with the horizontal error within wait_height_max_error_m; the error over
  /// it, or the pad unseen, the floor is landing_height_m again at once. Low over the pad the
  /// camera's view is small (at 0.25 m about 0.28 x 0.21 m around a 0.10 m centre tag): in gusts
  /// and with a wandering state estimate an error of 5-7 cm loses the tag (faults.yaml: "pad lost
  /// in landing" aborts), while in still air (rough.yaml, p99 3.5 cm) the vehicle stays low.
  /// m, (0, 1].
  double wait_height_max_error_m = 0.04;
  /// How long the pad must have been seen so before the wait goes low (one good frame in a gust
  /// does not bring it down), s, [0, 10].
  double wait_height_settle_s = 1.0;
  /// Kp of eq. (5) on the relative velocity while waiting in landing for the window (plan made,
  /// no final approach flown), dimensionless, [0, 10]; vertical.kp_velocity elsewhere before the
  /// final approach. The deck's velocity is fed forward in the wait too, so the feedback has
  /// little to do; with a gain of 1 around the range filter's and the autopilot's lags (and a
  /// sensor latency) the waiting vehicle oscillated on faults.yaml by +-0.2 m at 0.8 Hz, which at a
  /// low wait_height_m reached the deck (docs/results.md "Session 22"). 0.5 since session 24.
  double wait_kp_velocity = 0.5;
  /// The heave model's deck velocity fed forward (deck_velocity_ff) is corrected by its mean
  /// disagreement with the deck velocity measured (the vehicle's vz at a reading's time minus the
  /// range filter's relative velocity, eq. (2), over the pad), averaged with this time constant. A
  /// heave seen through a wandering state estimate (a GPS-like one) misleads the harmonics into a
  /// rate that is wrong for seconds, and fed forward it drifts the vehicle off its height. The
  /// correction lapses without a reading for this long (at least 1 s). 0: off. s, 0 or [0.5, 60].
  double ff_bias_tau_s = 0.0;
  /// The wait for a window (max_wait_s) goes on to this long while the heave is predicted with
  /// confidence over the final approach: the search is running and has found no J <= max_cost yet,
  /// and the sea's next quiet moment may come. Where the heave is not predicted with confidence
  /// (a gusty sea seen through a wandering state estimate) waiting longer only adds time a few
  /// decimetres above the deck, and max_wait_s ends the wait as before. At or below max_wait_s
  /// (0 among them): off, max_wait_s ends every wait. s, [0, 120]; 15 s since session 19.
  double max_wait_confident_s = 15.0;
  /// During a planned final approach (not the relaxed one after max_wait_s, not the fall-back),
  /// J(t*) is computed again from the newest predictions at every step until this long before
  /// t*; when it exceeds approach_max_cost the approach is broken off (back up towards
  /// landing_height_m) and the search goes on. The prediction 2 s ahead, when the approach
  /// starts, is worse than 1 s ahead. 0: off (a started approach is flown to the deck unless the
  /// deck is predicted not level or the vehicle is not aligned). s, 0 or [0.2, 5].
  double approach_recheck_until_s = 0.8;
  double approach_max_cost = 2.0;  ///< that J's limit, dimensionless, (0, 1e6]
  /// During a planned final approach (not the fall-back), at every step until this long before
  /// t*, t* moves to the time of least J among those the approach can still meet (its speed
  /// within [0.75, max_meet_speed_ratio] x final_speed_mps, meet_at_planned_time), from the
  /// newest predictions (a nearer horizon than when it was planned). 0: off (t* as planned).
  /// s, 0 or [0.1, 5]. 0.3 s, the default since session 19 (with the resonator tilt model and
  /// max_wait_confident_s 15 s), lands on a more level deck on eight of the eleven shipped
  /// scenarios, not calm.yaml, lost_pad.yaml or faults.yaml (docs/results.md "Session 19").
  double approach_retime_until_s = 0.3;
  /// A sea whose tilt is predicted badly over the final approach gets a shorter one: when the
  /// scored RMS error of the roll or the pitch at the approach's horizon ((h - cut_height_m) /
  /// final_speed_mps ahead) exceeds fast_tilt_error_rad, the final approach is flown at
  /// fast_final_speed_mps instead (for the rest of the attempt). 0: off. m/s, 0 or
  /// [final_speed_mps, 1].
  double fast_final_speed_mps = 0.0;
  double fast_tilt_error_rad = 0.0175;  ///< that error (1 deg), rad, (0, 1]
  void validate() const;
};

/// The landing state machine's thresholds and timeouts.
struct StateMachineParams {
  HorizontalLaw horizontal_law = HorizontalLaw::kPi;
  double max_tracking_altitude_m =
      4.0;  ///< initialization/ascending/inspection height, m, (min, 20]
  double min_tracking_altitude_m =
      1.0;                             ///< end of descending, start of compensation, m, [0.3, max)
  double altitude_tolerance_m = 0.15;  ///< "at an altitude" when within it, m, (0, 2]
  double approx_deck_height_m = 0.5;   ///< deck height in the world before the pad is seen, m
  double deck_height_tau_s = 3.0;  ///< low-pass time constant of the seen deck height, s, (0, 60]
  double vertical_speed_mps =
      0.5;                         ///< speed of the altitude waypoints (climb/descend), m/s, (0, 5]
  double transit_speed_mps = 1.5;  ///< initialization's flight to the approx pad, m/s, (0, 10]
  double position_tolerance_m = 0.5;  ///< "reached" the initialization point, m, (0, 10]
  double align_enter_m =
      0.15;  ///< aligned when the horizontal error is under it, m, (0, align_exit]
  double align_exit_m = 0.30;     ///< misaligned when over it (hysteresis), m, (0, 5]
  double pad_timeout_s = 0.5;     ///< pad observation older than this: lost, s, (0, 10]
  double ascend_timeout_s = 6.0;  ///< ascending still lost after it: inspection, s, (0, 600]
  double landing_height_m =
      0.35;                    ///< compensation -> landing under this relative height, m, (cut, 2]
  double cut_height_m = 0.10;  ///< motor cut under this relative height, m, (0, 0.5]
  double max_deck_roll_rad = 0.087;   ///< deck roll limit for landing (5 deg), rad, (0, 0.8]
  double max_deck_pitch_rad = 0.087;  ///< deck pitch limit for landing (5 deg), rad, (0, 0.8]
  double touchdown_align_m = 0.12;    ///< horizontal error limit at the motor cut, m, (0, 1]
  double max_touchdown_speed_mps =
      0.6;                       ///< |relative vertical speed| limit at the cut, m/s, (0, 3]
  double abort_backoff_m = 0.5;  ///< after an abort, hold at min_tracking + this, m, [0, 5]
  int max_aborts = 3;            ///< aborts before giving up, [1, 100]
  double max_attempt_s = 45.0;   ///< compensation + landing longer than this: abort, s, (0, 600]
  /// In landing, a pad observation this old still counts (its position and the deck's tilt):
  /// in the last decimetres the camera is too close to see a whole tag, and the paper's final
  /// phase relies on the ultrasonic sensor. s, [pad_timeout_s, 10]
  double landing_pad_timeout_s = 2.5;
  /// In compensation, a pad observation this old still counts: the vehicle holds its height above
  /// the deck (reacquire_climb: climbs) over the pad's last (or, with pad_motion, predicted)
  /// position, and aborts only when the pad stays unseen longer (an occlusion, a few dropped
  /// frames, the camera too close to see a tag). pad_timeout_s: the paper's immediate abort.
  /// With range_timeout_s and reacquire_climb the default since session 5 (faults.yaml,
  /// docs/results.md). s, [pad_timeout_s, landing_pad_timeout_s]
  double compensation_pad_timeout_s = 2.5;
  /// In compensation and landing, the range unusable (stale or invalid) for up to this long,
  /// counted from its last usable estimate, holds instead of the abort: no descent and no motor
  /// cut, on a relative height from eq. (2) in reverse (vehicle height minus the deck's height:
  /// the deck predictor's heave when confident, else the pad's last observation carried by the
  /// heave model, else the pad seen now), pulled back up to landing_height_m. With none of them,
  /// or after this long, the paper's abort. 0: the paper's immediate abort. s, [0, 5]
  double range_timeout_s = 1.5;
  /// The pad unseen close to the deck: climb to see it again instead of waiting blind. In
  /// compensation (within compensation_pad_timeout_s) the vehicle climbs towards
  /// min_tracking_altitude_m instead of holding its height; in landing, unseen (over pad_timeout_s)
  /// and not aligned for touchdown (over touchdown_align_m, so it would not descend), it goes back
  /// to compensation (not an abort; the attempt's max_attempt_s runs on) instead of waiting blind
  /// until landing_pad_timeout_s aborts. false: hold and wait (the behaviour before).
  bool reacquire_climb = true;
  /// In compensation and landing, a horizontal error over align_exit_m (a gust) for up to this
  /// long without a break does not abort: the descent stops (landing goes
  /// back to compensation, not an abort; max_attempt_s runs on) and the vehicle holds its height
  /// above the deck until the error is back within align_enter_m. Longer: the paper's abort.
  /// Touchdown still needs touchdown_align_m. 0: the paper's immediate abort. The default since
  /// session 6 (3 m/s gusts, docs/results.md). s, [0, 30]
  double misalign_timeout_s = 3.0;
  /// The vehicle's side of eq. (3) is the position estimate at the step a new pad observation
  /// arrives; from there on, while that observation is recent (between frames, and unseen in
  /// landing's last decimetres or a short occlusion), it is carried by the integrated velocity
  /// estimate instead of being read from the position estimate at each step. The position's
  /// sample-to-sample noise and jumps (a GPS-like estimate, an EKF reset) then do not enter the
  /// error the motor cut is checked on. false (the default): the position estimate at every step,
  /// the behaviour before. On faults.yaml's GPS-like estimate, which the pipeline's StateSmoother
  /// already smooths, it measured no better over 200 seeds (session 7, docs/results.md), so it is
  /// an option for estimates that jump.
  bool blind_from_velocity = false;
  double control_period_max_s = 0.5;  ///< larger steps reset the integrators, s, (0, 5]
  /// When the final descent starts: calm_window (CalmWindowParams; the default: lower |rel vz| on
  /// every shipped scenario measured, lower tilt on most, about the paper's on rough_latency and
  /// range_glitch, docs/results.md "Session 13") or immediate (the paper's,
  /// config/landing_paper.yaml).
  TouchdownTiming touchdown_timing = TouchdownTiming::kCalmWindow;
  /// What confirms the touchdown: range (the paper's) or multi_sensor (section touchdown).
  TouchdownConfirmation touchdown_confirmation = TouchdownConfirmation::kAuto;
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
  LatencyConfig latency;  ///< latency compensation of the range (latency.h)
  PadMotionConfig pad_motion;  ///< pad velocity, feed-forward, intercept, search (pad_motion.h)
  StateSmootherConfig state_estimate;  ///< smoothing of the autopilot's position (latency.h)
  /// Also checks that the calm window's furthest time is within deck_predictor.max_horizon_s.
  void validate() const;
};

/// Read `config/landing.yaml` (every key optional, unknown keys refused). Throws InputError.
LandingConfig loadLandingConfig(const std::string& path);
/// The same from YAML text; `name` stands for the file name in messages.
LandingConfig parseLandingConfig(const std::string& yaml_text,
                                 const std::string& name = "<landing>");

}  // namespace deckland
