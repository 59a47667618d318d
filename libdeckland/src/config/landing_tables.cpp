// The keys of config/landing.yaml, one table per section: each key's YAML name, field, unit, range
// and one-line meaning, declared once (the default is the default-constructed struct's). The
// tables drive the reading (landing_config.cpp), the range checks of the structs' validate() and
// the reference (docs/landing_config.md, written by deckland_config_reference).

#include "config/landing_tables.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "config/config_table.h"
#include "deckland/config/landing_config_reference.h"
#include "deckland/guidance/params.h"
#include "deckland/input_error.h"

namespace deckland::detail {

const Section<HeightCheckParams>& heightCheckTable();  // height_check_table.cpp
// estimation_tables.cpp: the sections of the estimation layer's classes.
const Section<DeckPredictorConfig>& deckPredictorTable();
const Section<LatencyConfig>& latencyTable();
const Section<StateSmootherConfig>& stateEstimateTable();
const Section<PadMotionConfig>& padMotionTable();

namespace {

const Section<RangeFilterConfig>& rangeFilterTable() {
  using S = RangeFilterConfig;
  static const Section<S> t{
      "range_filter",
      "eq. (2): constant-velocity Kalman filter on the ultrasonic range",
      {
          number("measurement_std_m", &S::measurement_std_m, "m", "(0, 1]",
                 "sqrt(R), 1-sigma noise of one reading"),
          number("accel_std_mps2", &S::accel_std_mps2, "m/s^2", "(0, 50]",
                 "sqrt(q), white relative acceleration of Q"),
          number("initial_velocity_std_mps", &S::initial_velocity_std_mps, "m/s", "(0, 20]",
                 "velocity 1-sigma at a (re)start"),
          number("min_range_m", &S::min_range_m, "m", "[0, max_range_m)",
                 "readings at or below are refused (an HC-SR04 reads 0 without an echo)"),
          number("max_range_m", &S::max_range_m, "m", "(min_range_m, 20]",
                 "readings at or above are refused (an HC-SR04 reads its maximum)"),
          number("gate_sigma", &S::gate_sigma, "", "[1, 100]",
                 "innovation gate, Mahalanobis distance: spikes beyond it are refused"),
          number("stale_timeout_s", &S::stale_timeout_s, "s", "(0, 10]",
                 "no accepted reading for longer: stale (and not valid)"),
          number("reinit_gap_s", &S::reinit_gap_s, "s", "(0, 60]",
                 "a reading after a longer gap restarts the filter at it"),
          count("reinit_after_rejections", &S::reinit_after_rejections, "[2, 100]",
                "consecutive gate refusals that agree restart the filter (a real step)",
                "an integer"),
          number("reinit_spread_m", &S::reinit_spread_m, "m", "(0, 5]",
                 "they agree when their max - min is under this"),
          count("min_updates_for_valid", &S::min_updates_for_valid, "[1, 100]",
                "accepted readings after a restart before the estimate is valid", "an integer"),
          flag("tilt_correction", &S::tilt_correction,
               "with the attitude given, use range * cos(tilt) (the sensor looks along body z)"),
          number("max_tilt_rad", &S::max_tilt_rad, "rad", "(0, 1.4]",
                 "readings at a larger body tilt are refused"),
      }};
  return t;
}

const Section<HorizontalPiParams>& horizontalTable() {
  using S = HorizontalPiParams;
  static const Section<S> t{"horizontal",
                            "eq. (3)-(4): p* = p_plat + Kp e + Ki int(e)",
                            {
                                number("kp", &S::kp, "", "[0, 5]", "proportional gain"),
                                number("ki_per_s", &S::ki_per_s, "1/s", "[0, 5]", "integral gain"),
                                number("max_correction_m", &S::max_correction_m, "m", "(0, 10]",
                                       "output limit on |Kp e + Ki int e|"),
                                number("max_integral_m", &S::max_integral_m, "m", "[0, 10]",
                                       "anti-windup clamp on |Ki int e|"),
                                number("max_setpoint_offset_m", &S::max_setpoint_offset_m, "m",
                                       "(0, 20]", "limit on |p* - p_vehicle|"),
                            }};
  return t;
}

const Section<GustFeedForwardParams>& gustTable() {
  using S = GustFeedForwardParams;
  static const Section<S> t{
      "gust_ff",
      "gust feed-forward: the disturbance acceleration observed, high-passed, against the setpoint",
      {
          flag("enabled", &S::enabled,
               "offset the setpoint against gusts; false: the paper's setpoint"),
          number("compliance_s2", &S::compliance_s2, "s^2", "(0, 10]",
                 "the autopilot's steady position offset per m/s^2 of disturbance"),
          number("velocity_noise_mps", &S::velocity_noise_mps, "m/s", "(0, 5]",
                 "1-sigma white noise of the velocity estimate per sample"),
          number("disturbance_std_mps2", &S::disturbance_std_mps2, "m/s^2", "(0, 20]",
                 "1-sigma of the disturbance acceleration"),
          number("disturbance_tau_s", &S::disturbance_tau_s, "s", "(0, 60]",
                 "its correlation time (Gauss-Markov)"),
          number("washout_tau_s", &S::washout_tau_s, "s", "(0, 120]",
                 "high-pass time constant: a steady wind is left to the autopilot's integrator"),
          number("max_accel_mps2", &S::max_accel_mps2, "m/s^2", "(0, 20]",
                 "the disturbance estimate clamped to this norm (contacts)"),
          number("max_offset_m", &S::max_offset_m, "m", "(0, 2]", "limit on |offset|"),
          number("max_gap_s", &S::max_gap_s, "s", "(0, 5]",
                 "a longer gap between vehicle states restarts the observer"),
      }};
  return t;
}

const Section<PbvsParams>& pbvsTable() {
  using S = PbvsParams;
  static const Section<S> t{
      "pbvs",
      "PBVS look-and-move with vpServo (landing.horizontal_law: pbvs)",
      {
          number("lambda_per_s", &S::lambda_per_s, "1/s", "(0, 10]", "vpServo gain lambda"),
          number("lead_time_s", &S::lead_time_s, "s", "(0, 10]", "p* = p + v * lead_time"),
          number("max_speed_mps", &S::max_speed_mps, "m/s", "(0, 10]",
                 "limit of the horizontal task velocity"),
      }};
  return t;
}

const Section<VerticalParams>& verticalTable() {
  using S = VerticalParams;
  static const Section<S> t{
      "vertical",
      "eq. (5)-(6), in compensation and landing",
      {
          number("descent_gain_per_s", &S::descent_gain_per_s, "1/s", "(0, 5]",
                 "v_desc(h) = -clamp(gain * h, min_descent, max_descent)"),
          number("min_descent_mps", &S::min_descent_mps, "m/s", "(0, max_descent_mps]",
                 "slowest commanded relative descent"),
          number("max_descent_mps", &S::max_descent_mps, "m/s", "(0, 3]",
                 "fastest commanded relative descent"),
          number("kp_velocity", &S::kp_velocity, "", "[0, 10]",
                 "Kp of eq. (5) on e_vz = v_desc - v_rel"),
          number("max_lead_m", &S::max_lead_m, "m", "(0, 5]",
                 "the integrated setpoint of eq. (6) stays within this of the vehicle"),
          number("max_down_speed_mps", &S::max_down_speed_mps, "m/s", "(0, 5]",
                 "limit of v*_z downwards"),
          number("max_up_speed_mps", &S::max_up_speed_mps, "m/s", "(0, 5]",
                 "limit of v*_z upwards"),
          number("max_accel_mps2", &S::max_accel_mps2, "m/s^2", "(0, 20]",
                 "limit of the change of v*_z between steps"),
      }};
  return t;
}

const Section<InspectionParams>& inspectionTable() {
  using S = InspectionParams;
  static const Section<S> t{
      "inspection",
      "circles of growing radius around the approximate pad position",
      {
          number("start_radius_m", &S::start_radius_m, "m", "[0, 50]",
                 "radius of the first circle"),
          number("radius_step_m", &S::radius_step_m, "m", "(0, 20]",
                 "growth per revolution (under the camera footprint at max altitude)"),
          number("max_radius_m", &S::max_radius_m, "m", "(start_radius_m, 200]",
                 "beyond it the search starts again at start_radius_m"),
          number("speed_mps", &S::speed_mps, "m/s", "(0, 10]", "ground speed along the circles"),
      }};
  return t;
}

const Section<StateMachineParams>& landingTable() {
  using S = StateMachineParams;
  static const Section<S> t{
      "landing",
      "the state machine",
      {
          choice("horizontal_law", &S::horizontal_law,
                 std::vector<HorizontalLaw>{HorizontalLaw::kPi, HorizontalLaw::kPbvs},
                 "horizontal tracking law: pi (eq. (3)-(4)) or pbvs (vpServo look-and-move)"),
          number("max_tracking_altitude_m", &S::max_tracking_altitude_m, "m",
                 "(min_tracking_altitude_m, 20]",
                 "initialization, ascending, inspection and give-up altitude"),
          number("min_tracking_altitude_m", &S::min_tracking_altitude_m, "m",
                 "[0.3, max_tracking_altitude_m)", "descending ends, compensation starts here"),
          number("altitude_tolerance_m", &S::altitude_tolerance_m, "m", "(0, 2]",
                 "\"at an altitude\" within this"),
          number("approx_deck_height_m", &S::approx_deck_height_m, "m", "[-1000, 1000]",
                 "deck height in the world frame until the pad is seen"),
          number("deck_height_tau_s", &S::deck_height_tau_s, "s", "(0, 60]",
                 "low-pass time constant of the seen deck height"),
          number("vertical_speed_mps", &S::vertical_speed_mps, "m/s", "(0, 5]",
                 "speed of the altitude waypoints (descending, ascending, holding)"),
          number("transit_speed_mps", &S::transit_speed_mps, "m/s", "(0, 10]",
                 "initialization's flight to the approximate pad position"),
          number("position_tolerance_m", &S::position_tolerance_m, "m", "(0, 10]",
                 "initialization point reached within this horizontally"),
          number("align_enter_m", &S::align_enter_m, "m", "(0, align_exit_m]",
                 "aligned when the horizontal error is under this"),
          number("align_exit_m", &S::align_exit_m, "m", "(0, 5]",
                 "misaligned when over this (hysteresis)"),
          number("pad_timeout_s", &S::pad_timeout_s, "s", "(0, 10]",
                 "a pad observation older than this is lost"),
          number("ascend_timeout_s", &S::ascend_timeout_s, "s", "(0, 600]",
                 "ascending still without the pad after this: inspection"),
          number("landing_height_m", &S::landing_height_m, "m", "(cut_height_m, 2]",
                 "compensation -> landing under this relative height (range)"),
          number("cut_height_m", &S::cut_height_m, "m", "(0, 0.5]",
                 "motor cut under this relative height (range)"),
          number("max_deck_roll_rad", &S::max_deck_roll_rad, "rad", "(0, 0.8]",
                 "deck roll limit for landing and touchdown"),
          number("max_deck_pitch_rad", &S::max_deck_pitch_rad, "rad", "(0, 0.8]",
                 "deck pitch limit for landing and touchdown"),
          number("touchdown_align_m", &S::touchdown_align_m, "m", "(0, 1]",
                 "horizontal error limit at the motor cut"),
          number("touchdown_pad_age_s", &S::touchdown_pad_age_s, "s", "(0, landing_pad_timeout_s]",
                 "the final descent above the cut height needs the pad seen within this"),
          number("max_touchdown_speed_mps", &S::max_touchdown_speed_mps, "m/s", "(0, 3]",
                 "|relative vertical speed| limit at the motor cut"),
          number("abort_backoff_m", &S::abort_backoff_m, "m", "[0, 5]",
                 "after an abort, hold at min_tracking_altitude_m + this"),
          count("max_aborts", &S::max_aborts, "[1, 100]",
                "aborts before giving up (hold at max_tracking_altitude_m for good)", "an integer"),
          number("max_attempt_s", &S::max_attempt_s, "s", "(0, 600]",
                 "an attempt (compensation + landing) longer than this aborts"),
          number("landing_pad_timeout_s", &S::landing_pad_timeout_s, "s", "[pad_timeout_s, 10]",
                 "in landing, the last pad observation counts this long"),
          number("compensation_pad_timeout_s", &S::compensation_pad_timeout_s, "s",
                 "[pad_timeout_s, landing_pad_timeout_s]",
                 "in compensation, the pad unseen this long holds the height before the abort"),
          number(
              "range_timeout_s", &S::range_timeout_s, "s", "[0, 5]",
              "in compensation and landing, the range unusable this long holds before the abort"),
          flag("reacquire_climb", &S::reacquire_climb,
               "the pad unseen close to the deck: climb to see it again (needs "
               "compensation_pad_timeout_s > pad_timeout_s)"),
          number("misalign_timeout_s", &S::misalign_timeout_s, "s", "[0, 30]",
                 "misaligned this long holds (no descent) before the abort"),
          number("control_period_max_s", &S::control_period_max_s, "s", "(0, 5]",
                 "a longer step is a gap: integrators reset, nothing integrated"),
          choice("touchdown_timing", &S::touchdown_timing,
                 std::vector<TouchdownTiming>{TouchdownTiming::kImmediate,
                                              TouchdownTiming::kCalmWindow},
                 "when the final descent starts: immediate (the paper's) or calm_window"),
          choice("touchdown_confirmation", &S::touchdown_confirmation,
                 std::vector<TouchdownConfirmation>{TouchdownConfirmation::kRange,
                                                    TouchdownConfirmation::kMultiSensor,
                                                    TouchdownConfirmation::kAuto},
                 "what confirms the touchdown before the motor cut (section touchdown)"),
      }};
  return t;
}

const Section<MissionParams>& missionTable() {
  using S = MissionParams;
  static const Section<S> t{
      "mission",
      "takeoff, climb, cruise, descend tasks",
      {
          number("vertical_speed_mps", &S::vertical_speed_mps, "m/s", "(0, 5]",
                 "takeoff/climb/descend setpoint speed"),
          number("altitude_tolerance_m", &S::altitude_tolerance_m, "m", "(0, 2]",
                 "takeoff/climb/descend done within this of the height"),
          number("position_tolerance_m", &S::position_tolerance_m, "m", "(0, 10]",
                 "cruise done within this of the target"),
          number("settle_speed_mps", &S::settle_speed_mps, "m/s", "(0, 5]",
                 "and with the vehicle slower than this"),
      }};
  return t;
}

const Section<CalmWindowParams>& calmWindowTable() {
  using S = CalmWindowParams;
  static const Section<S> t{
      "calm_window",
      "landing.touchdown_timing: calm_window; t* = argmin (v_deck/speed_scale)^2 + "
      "(tilt/tilt_scale)^2",
      {
          number("final_speed_mps", &S::final_speed_mps, "m/s", "(0, 1]",
                 "relative descent speed of the final approach"),
          number("search_s", &S::search_s, "s", "(0, 20]",
                 "touchdown times searched beyond the earliest reachable"),
          number("search_step_s", &S::search_step_s, "s", "(0, 1]", "step of that search"),
          number("speed_scale_mps", &S::speed_scale_mps, "m/s", "(0, 5]",
                 "deck vertical speed that weighs as much as tilt_scale_rad"),
          number("tilt_scale_rad", &S::tilt_scale_rad, "rad", "(0, 1]",
                 "deck tilt that weighs as much as speed_scale_mps"),
          number("refine_s", &S::refine_s, "s", "[0, 5]",
                 "the planned touchdown may move this much as predictions refresh"),
          number("max_wait_s", &S::max_wait_s, "s", "(0, 120]",
                 "longest wait for a window, then the fall-back"),
          flag("deck_velocity_ff", &S::deck_velocity_ff,
               "feed the predicted deck vertical velocity forward while waiting and descending"),
          number("ff_lead_s", &S::ff_lead_s, "s", "[0, 2]",
                 "the velocity fed forward is the one predicted this far ahead"),
          number("confidence_wait_s", &S::confidence_wait_s, "s", "[0, 120]",
                 "longest wait for the heave to be predicted with confidence, then the fall-back"),
          flag("measured_deck_velocity_ff", &S::measured_deck_velocity_ff,
               "without a confident prediction, feed forward the deck velocity measured"),
          number("measured_ff_max_age_s", &S::measured_ff_max_age_s, "s", "[0, 1]",
                 "... only while its relative velocity is at most this old"),
          flag("tilt_without_confidence", &S::tilt_without_confidence,
               "roll and pitch enter J wherever modelled, not only where confident"),
          number("max_cost", &S::max_cost, "", "(0, 1e6]",
                 "a window is taken only when J(t*) is at most this"),
          flag("meet_at_planned_time", &S::meet_at_planned_time,
               "the final approach's speed is set so that it meets the deck at t*"),
          number("max_meet_speed_ratio", &S::max_meet_speed_ratio, "", "[1, 2]",
                 "upper end of that speed, x final_speed_mps (the lower end is 0.75)"),
          number("approach_kp_velocity", &S::approach_kp_velocity, "", "[0, 10]",
                 "Kp of eq. (5) in the final approach and the fall-back"),
          flag("best_window_after_wait", &S::best_window_after_wait,
               "after max_wait_s the best reachable touchdown time is taken, whatever its J"),
          count("relaxed_replans", &S::relaxed_replans, "[0, 10]",
                "times an interrupted relaxed approach is planned again before the fall-back"),
          flag("level_at_touchdown", &S::level_at_touchdown,
               "a planned approach goes on while the deck is predicted level at t*"),
          flag("recheck_at_start", &S::recheck_at_start,
               "the approach starts only while the refreshed J(t*) is within max_cost"),
          flag("start_with_pad_seen", &S::start_with_pad_seen,
               "the approach starts only while the pad is seen, not merely recent"),
          number("wait_height_m", &S::wait_height_m, "m", "0 (off) or (0, 2]",
                 "wait at this relative height (between cut_height_m and landing_height_m) while "
                 "the pad is seen steadily",
                 "a value", " (and between the cut and landing heights)"),
          number("wait_height_max_error_m", &S::wait_height_max_error_m, "m", "(0, 1]",
                 "\"steadily\": the horizontal error within this"),
          number("wait_height_settle_s", &S::wait_height_settle_s, "s", "[0, 10]",
                 "... for this long"),
          number("wait_kp_velocity", &S::wait_kp_velocity, "", "[0, 10]",
                 "Kp of eq. (5) while waiting for the window"),
          number("max_wait_confident_s", &S::max_wait_confident_s, "s", "[0, 120]",
                 "longest wait while the heave is predicted with confidence (at or below "
                 "max_wait_s: off)",
                 "a value", " (at or below max_wait_s: off)"),
          number("approach_recheck_until_s", &S::approach_recheck_until_s, "s",
                 "0 (off) or [0.2, 5]",
                 "J(t*) is rechecked in the approach until this long before t*"),
          number("approach_max_cost", &S::approach_max_cost, "", "(0, 1e6]",
                 "above this rechecked J the approach is broken off"),
          number("approach_retime_until_s", &S::approach_retime_until_s, "s", "0 (off) or [0.1, 5]",
                 "t* moves to the least J in the approach's reach until this long before it"),
      }};
  return t;
}

const Section<TouchdownDetectorConfig>& touchdownTable() {
  using S = TouchdownDetectorConfig;
  static const Section<S> t{
      "touchdown",
      "landing.touchdown_confirmation: multi_sensor; contact = accelerometer spike and thrust "
      "fall, agreeing with the range",
      {
          number("gravity_mps2", &S::gravity_mps2, "m/s^2", "[9, 10.5]", "|g|"),
          number("spike_mps2", &S::spike_mps2, "m/s^2", "(0, 100]",
                 "| |specific force| - g | above this is a contact spike"),
          number("spike_hold_s", &S::spike_hold_s, "s", "(0, 10]", "a spike counts this long"),
          number("max_imu_age_s", &S::max_imu_age_s, "s", "(0, 2]",
                 "newest accelerometer sample older than this: stale, no evidence"),
          number("thrust_window_s", &S::thrust_window_s, "s", "(0, 5]",
                 "collective thrust (relative to hover) averaged over this"),
          number("contact_thrust_ratio", &S::contact_thrust_ratio, "", "(0, 1]",
                 "mean thrust below this fraction of hover: the weight is on the deck"),
          number("max_thrust_age_s", &S::max_thrust_age_s, "s", "(0, 2]",
                 "newest thrust sample older than this: stale, no evidence"),
          number("range_agree_m", &S::range_agree_m, "m", "(0, 2]",
                 "contact evidence agrees with a range height up to this; higher: veto"),
          number("confirm_timeout_s", &S::confirm_timeout_s, "s", "(0, 30]",
                 "range under cut_height_m without contact evidence this long: veto"),
          number("press_speed_mps", &S::press_speed_mps, "m/s", "0 (off) or (0, 2]",
                 "after a contact spike, press down at this speed relative to the deck (at most "
                 "landing.max_touchdown_speed_mps)"),
          number("press_max_height_m", &S::press_max_height_m, "m", "(0, 0.5]",
                 "the range at most this for the press (at most range_agree_m)"),
      }};
  return t;
}

/// Calls f(table, member) for every section, in file order.
template <typename F>
void forEachSection(F&& f) {
  f(rangeFilterTable(), &LandingConfig::range_filter);
  f(horizontalTable(), &LandingConfig::horizontal);
  f(gustTable(), &LandingConfig::gust_ff);
  f(pbvsTable(), &LandingConfig::pbvs);
  f(verticalTable(), &LandingConfig::vertical);
  f(inspectionTable(), &LandingConfig::inspection);
  f(landingTable(), &LandingConfig::landing);
  f(missionTable(), &LandingConfig::mission);
  f(deckPredictorTable(), &LandingConfig::deck_predictor);
  f(calmWindowTable(), &LandingConfig::calm_window);
  f(touchdownTable(), &LandingConfig::touchdown);
  f(latencyTable(), &LandingConfig::latency);
  f(stateEstimateTable(), &LandingConfig::state_estimate);
  f(padMotionTable(), &LandingConfig::pad_motion);
  f(heightCheckTable(), &LandingConfig::height_check);
}

// validate() of a section, re-thrown at the file and line of the offending key.
template <typename Section>
void validateAt(const Section& section, const FieldReader& r) {
  try {
    section.validate();
  } catch (const InputError& e) {
    const std::string& field = e.field();
    const std::string key = field.substr(field.find('.') + 1);
    const int line = r.has(key) ? lineOf(r.node()[key]) : lineOf(r.node());
    throw InputError(r.file(), line, field, e.message());
  }
}

/// The shortest text that reads back as v (plain decimals where they do).
std::string shortest(double v) {
  char b[40];
  if (std::abs(v) >= 1e-4 && std::abs(v) < 1e9) {
    for (int d = 0; d <= 12; ++d) {
      std::snprintf(b, sizeof b, "%.*f", d, v);
      if (std::strtod(b, nullptr) == v) return b;
    }
  }
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(b, sizeof b, "%.*g", p, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

template <typename S>
std::string defaultText(const Key<S>& k) {
  static const S d{};
  switch (k.kind) {
    case KeyKind::kNumber: {
      std::string t = shortest(d.*k.number);  // a number reads as one: 4.0, not 4
      if (t.find_first_of(".en") == std::string::npos) t += ".0";
      return t;
    }
    case KeyKind::kCount:
      return std::to_string(d.*k.count);
    case KeyKind::kFlag:
      return d.*k.flag ? "true" : "false";
    case KeyKind::kChoice: {
      const int i = k.get_choice(d);
      return i >= 0 ? k.choices[static_cast<std::size_t>(i)] : "";
    }
  }
  return "";
}

}  // namespace

void checkRanges(const RangeFilterConfig& s) { checkSection(rangeFilterTable(), s); }
void checkRanges(const HorizontalPiParams& s) { checkSection(horizontalTable(), s); }
void checkRanges(const GustFeedForwardParams& s) { checkSection(gustTable(), s); }
void checkRanges(const PbvsParams& s) { checkSection(pbvsTable(), s); }
void checkRanges(const VerticalParams& s) { checkSection(verticalTable(), s); }
void checkRanges(const InspectionParams& s) { checkSection(inspectionTable(), s); }
void checkRanges(const StateMachineParams& s) { checkSection(landingTable(), s); }
void checkRanges(const MissionParams& s) { checkSection(missionTable(), s); }
void checkRanges(const DeckPredictorConfig& s) { checkSection(deckPredictorTable(), s); }
void checkRanges(const CalmWindowParams& s) { checkSection(calmWindowTable(), s); }
void checkRanges(const TouchdownDetectorConfig& s) { checkSection(touchdownTable(), s); }
void checkRanges(const LatencyConfig& s) { checkSection(latencyTable(), s); }
void checkRanges(const StateSmootherConfig& s) { checkSection(stateEstimateTable(), s); }
void checkRanges(const PadMotionConfig& s) { checkSection(padMotionTable(), s); }

void readLandingSections(FieldReader& top, LandingConfig& c) {
  forEachSection([&](const auto& t, auto member) {
    FieldReader r = top.map(t.name);
    auto& s = c.*member;
    readKeys(r, t, s);
    r.finish();
    validateAt(s, r);
  });
}

}  // namespace deckland::detail

namespace deckland {

const std::vector<LandingConfigSection>& landingConfigTable() {
  static const std::vector<LandingConfigSection> table = [] {
    std::vector<LandingConfigSection> out;
    detail::forEachSection([&](const auto& t, auto member) {
      LandingConfigSection sec{t.name, t.meaning, {}};
      for (const auto& k : t.keys) {
        LandingConfigKey v;
        v.key = k.name;
        v.default_value = detail::defaultText(k);
        v.unit = k.unit;
        v.meaning = k.meaning;
        switch (k.kind) {
          case detail::KeyKind::kNumber:
            v.kind = "number";
            v.get = [member, m = k.number](const LandingConfig& c) { return (c.*member).*m; };
            v.set = [member, m = k.number](LandingConfig& c, double x) { (c.*member).*m = x; };
            break;
          case detail::KeyKind::kCount:
            v.kind = "integer";
            v.get = [member, m = k.count](const LandingConfig& c) {
              return static_cast<double>((c.*member).*m);
            };
            v.set = [member, m = k.count](LandingConfig& c, double x) {
              (c.*member).*m = static_cast<int>(x);
            };
            break;
          case detail::KeyKind::kFlag:
            v.kind = "boolean";
            v.range = "true or false";
            break;
          case detail::KeyKind::kChoice:
            v.kind = "choice";
            v.range = detail::choiceText(k.choices);
            break;
        }
        if (v.get) {
          const detail::Interval& r = k.range;
          v.range = (r.zero_off ? "0 (off) or " : "") + r.text;
          v.lo = r.lo;
          v.hi = r.hi;
          v.lo_key = r.lo_key;
          v.hi_key = r.hi_key;
          v.lo_open = r.lo_open;
          v.hi_open = r.hi_open;
          v.zero_off = r.zero_off;
        }
        v.check = [&t, &k, member](const LandingConfig& c) { detail::checkKey(t, k, c.*member); };
        sec.keys.push_back(std::move(v));
      }
      out.push_back(std::move(sec));
    });
    return out;
  }();
  return table;
}

namespace {
std::string cell(const std::string& s) {
  std::string o;
  for (char ch : s) {
    if (ch == '|') o += '\\';
    o += ch;
  }
  return o;
}
}  // namespace

std::string landingConfigReference() {
  std::ostringstream o;
  o << "# config/landing.yaml: the keys\n\n"
       "Generated from the tables of libdeckland/src/config/landing_tables.cpp by\n"
       "`build/bin/deckland_config_reference > docs/landing_config.md`; do not edit by hand.\n"
       "Every key is optional (its default is used); an unknown key is an error.\n";
  for (const LandingConfigSection& s : landingConfigTable()) {
    o << "\n## " << s.name << "\n\n" << cell(s.meaning) << "\n\n";
    o << "| key | default | unit | range | meaning |\n|---|---|---|---|---|\n";
    for (const LandingConfigKey& k : s.keys) {
      o << "| " << k.key << " | " << cell(k.default_value) << " | " << cell(k.unit) << " | "
        << cell(k.range) << " | " << cell(k.meaning) << " |\n";
    }
  }
  return o.str();
}

std::string landingConfigYaml() {
  std::ostringstream o;
  o << "# deckland guidance, landing state machine, missions and range filter parameters.\n"
       "# Every key is optional (its default is the value written here); an unknown key is an "
       "error.\n"
       "# Each comment: meaning; unit; accepted range. Written from the tables of\n"
       "# libdeckland/src/config/landing_tables.cpp (build/bin/deckland_config_reference --yaml).\n"
       "# \"Altitude\" below is the height of the quad's body origin above the deck.\n";
  auto line = [&](const std::string& head, const std::string& comment) {
    std::string h = head;
    if (h.size() < 32) h.resize(32, ' ');
    o << h << " # " << comment << "\n";
  };
  for (const LandingConfigSection& s : landingConfigTable()) {
    o << "\n";
    line(s.name + ":", s.meaning);
    for (const LandingConfigKey& k : s.keys) {
      std::string c = k.meaning;
      if (!k.unit.empty()) c += "; " + k.unit;
      if (k.kind != "boolean") c += "; " + k.range;
      line("  " + k.key + ": " + k.default_value, c);
    }
  }
  return o.str();
}

}  // namespace deckland
