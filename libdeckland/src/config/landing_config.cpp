#include "deckland/guidance/params.h"

#include <cmath>
#include <sstream>

#include "deckland/config/yaml_fields.h"
#include "config/config_checks.h"
#include "deckland/input_error.h"

namespace deckland {

namespace {
void check(bool ok, const std::string& section, const char* field, const std::string& expected) {
  detail::requireField(ok, section, field, expected);
}
using detail::in;
using detail::inOpen;
}  // namespace

std::string toString(HorizontalLaw law) {
  switch (law) {
    case HorizontalLaw::kPi:
      return "pi";
    case HorizontalLaw::kPbvs:
      return "pbvs";
  }
  return "unknown";
}

std::string toString(TouchdownTiming timing) {
  switch (timing) {
    case TouchdownTiming::kImmediate:
      return "immediate";
    case TouchdownTiming::kCalmWindow:
      return "calm_window";
  }
  return "unknown";
}

std::string toString(TouchdownConfirmation confirmation) {
  switch (confirmation) {
    case TouchdownConfirmation::kRange:
      return "range";
    case TouchdownConfirmation::kMultiSensor:
      return "multi_sensor";
    case TouchdownConfirmation::kAuto:
      return "auto";
  }
  return "unknown";
}

void CalmWindowParams::validate() const {
  const std::string s = "calm_window";
  check(inOpen(final_speed_mps, 0, 1), s, "final_speed_mps", "a value in (0, 1] m/s");
  check(inOpen(search_s, 0, 20), s, "search_s", "a value in (0, 20] s");
  check(inOpen(search_step_s, 0, 1), s, "search_step_s", "a value in (0, 1] s");
  check(inOpen(speed_scale_mps, 0, 5), s, "speed_scale_mps", "a value in (0, 5] m/s");
  check(inOpen(tilt_scale_rad, 0, 1), s, "tilt_scale_rad", "a value in (0, 1] rad");
  check(in(refine_s, 0, 5), s, "refine_s", "a value in [0, 5] s");
  check(inOpen(max_wait_s, 0, 120), s, "max_wait_s", "a value in (0, 120] s");
  check(in(ff_lead_s, 0, 2), s, "ff_lead_s", "a value in [0, 2] s");
  check(in(confidence_wait_s, 0, 120), s, "confidence_wait_s", "a value in [0, 120] s");
  check(inOpen(max_cost, 0, 1e6), s, "max_cost", "a value in (0, 1e6]");
  check(in(max_meet_speed_ratio, 1, 2), s, "max_meet_speed_ratio", "a value in [1, 2]");
  check(in(approach_kp_velocity, 0, 10), s, "approach_kp_velocity", "a value in [0, 10]");
  check(in(measured_ff_max_age_s, 0, 1), s, "measured_ff_max_age_s", "a value in [0, 1] s");
  check(relaxed_replans >= 0 && relaxed_replans <= 10, s, "relaxed_replans", "a count in [0, 10]");
  check(approach_recheck_until_s == 0.0 || in(approach_recheck_until_s, 0.2, 5), s,
        "approach_recheck_until_s", "0 (off) or a value in [0.2, 5] s");
  check(inOpen(approach_max_cost, 0, 1e6), s, "approach_max_cost", "a value in (0, 1e6]");
  check(approach_retime_until_s == 0.0 || in(approach_retime_until_s, 0.1, 5), s,
        "approach_retime_until_s", "0 (off) or a value in [0.1, 5] s");
  check(wait_height_m == 0.0 || inOpen(wait_height_m, 0, 2), s, "wait_height_m",
        "0 (off) or a value in (0, 2] m (and between the cut and landing heights)");
  check(in(wait_kp_velocity, 0, 10), s, "wait_kp_velocity", "a value in [0, 10]");
  check(inOpen(wait_height_max_error_m, 0, 1), s, "wait_height_max_error_m",
        "a value in (0, 1] m");
  check(in(wait_height_settle_s, 0, 10), s, "wait_height_settle_s", "a value in [0, 10] s");
  // At or below max_wait_s it changes nothing (max_wait_s ends every wait): a user who raises
  // max_wait_s past the default is not refused for a key not set.
  check(in(max_wait_confident_s, 0, 120), s, "max_wait_confident_s",
        "a value in [0, 120] s (at or below max_wait_s: off)");
}

void HorizontalPiParams::validate() const {
  const std::string s = "horizontal";
  check(in(kp, 0, 5), s, "kp", "a value in [0, 5]");
  check(in(ki_per_s, 0, 5), s, "ki_per_s", "a value in [0, 5] 1/s");
  check(inOpen(max_correction_m, 0, 10), s, "max_correction_m", "a value in (0, 10] m");
  check(in(max_integral_m, 0, 10), s, "max_integral_m", "a value in [0, 10] m");
  check(inOpen(max_setpoint_offset_m, 0, 20), s, "max_setpoint_offset_m", "a value in (0, 20] m");
}

void GustFeedForwardParams::validate() const {
  const std::string s = "gust_ff";
  check(inOpen(compliance_s2, 0, 10), s, "compliance_s2", "a value in (0, 10] s^2");
  check(inOpen(velocity_noise_mps, 0, 5), s, "velocity_noise_mps", "a value in (0, 5] m/s");
  check(inOpen(disturbance_std_mps2, 0, 20), s, "disturbance_std_mps2", "a value in (0, 20] m/s^2");
  check(inOpen(disturbance_tau_s, 0, 60), s, "disturbance_tau_s", "a value in (0, 60] s");
  check(inOpen(washout_tau_s, 0, 120), s, "washout_tau_s", "a value in (0, 120] s");
  check(inOpen(max_accel_mps2, 0, 20), s, "max_accel_mps2", "a value in (0, 20] m/s^2");
  check(inOpen(max_offset_m, 0, 2), s, "max_offset_m", "a value in (0, 2] m");
  check(inOpen(max_gap_s, 0, 5), s, "max_gap_s", "a value in (0, 5] s");
}

void PbvsParams::validate() const {
  const std::string s = "pbvs";
  check(inOpen(lambda_per_s, 0, 10), s, "lambda_per_s", "a value in (0, 10] 1/s");
  check(inOpen(lead_time_s, 0, 10), s, "lead_time_s", "a value in (0, 10] s");
  check(inOpen(max_speed_mps, 0, 10), s, "max_speed_mps", "a value in (0, 10] m/s");
}

void VerticalParams::validate() const {
  const std::string s = "vertical";
  check(inOpen(descent_gain_per_s, 0, 5), s, "descent_gain_per_s", "a value in (0, 5] 1/s");
  check(inOpen(max_descent_mps, 0, 3), s, "max_descent_mps", "a value in (0, 3] m/s");
  check(inOpen(min_descent_mps, 0, max_descent_mps), s, "min_descent_mps",
        "a value in (0, max_descent_mps] m/s");
  check(in(kp_velocity, 0, 10), s, "kp_velocity", "a value in [0, 10]");
  check(inOpen(max_lead_m, 0, 5), s, "max_lead_m", "a value in (0, 5] m");
  check(inOpen(max_down_speed_mps, 0, 5), s, "max_down_speed_mps", "a value in (0, 5] m/s");
  check(inOpen(max_up_speed_mps, 0, 5), s, "max_up_speed_mps", "a value in (0, 5] m/s");
  check(inOpen(max_accel_mps2, 0, 20), s, "max_accel_mps2", "a value in (0, 20] m/s^2");
}

void InspectionParams::validate() const {
  const std::string s = "inspection";
  check(in(start_radius_m, 0, 50), s, "start_radius_m", "a value in [0, 50] m");
  check(inOpen(radius_step_m, 0, 20), s, "radius_step_m", "a value in (0, 20] m");
  check(inOpen(max_radius_m, start_radius_m, 200), s, "max_radius_m",
        "a value in (start_radius_m, 200] m");
  check(inOpen(speed_mps, 0, 10), s, "speed_mps", "a value in (0, 10] m/s");
}

void StateMachineParams::validate() const {
  const std::string s = "landing";
  check(inOpen(max_tracking_altitude_m, min_tracking_altitude_m, 20), s, "max_tracking_altitude_m",
        "a value in (min_tracking_altitude_m, 20] m");
  check(in(min_tracking_altitude_m, 0.3, max_tracking_altitude_m) &&
            min_tracking_altitude_m < max_tracking_altitude_m,
        s, "min_tracking_altitude_m", "a value in [0.3, max_tracking_altitude_m) m");
  check(inOpen(altitude_tolerance_m, 0, 2), s, "altitude_tolerance_m", "a value in (0, 2] m");
  check(in(approx_deck_height_m, -1000, 1000), s, "approx_deck_height_m",
        "a value in [-1000, 1000] m");
  check(inOpen(deck_height_tau_s, 0, 60), s, "deck_height_tau_s", "a value in (0, 60] s");
  check(inOpen(vertical_speed_mps, 0, 5), s, "vertical_speed_mps", "a value in (0, 5] m/s");
  check(inOpen(transit_speed_mps, 0, 10), s, "transit_speed_mps", "a value in (0, 10] m/s");
  check(inOpen(position_tolerance_m, 0, 10), s, "position_tolerance_m", "a value in (0, 10] m");
  check(inOpen(align_exit_m, 0, 5), s, "align_exit_m", "a value in (0, 5] m");
  check(inOpen(align_enter_m, 0, align_exit_m), s, "align_enter_m",
        "a value in (0, align_exit_m] m");
  check(inOpen(pad_timeout_s, 0, 10), s, "pad_timeout_s", "a value in (0, 10] s");
  check(inOpen(ascend_timeout_s, 0, 600), s, "ascend_timeout_s", "a value in (0, 600] s");
  check(inOpen(cut_height_m, 0, 0.5), s, "cut_height_m", "a value in (0, 0.5] m");
  check(inOpen(landing_height_m, cut_height_m, 2), s, "landing_height_m",
        "a value in (cut_height_m, 2] m");
  check(inOpen(max_deck_roll_rad, 0, 0.8), s, "max_deck_roll_rad", "a value in (0, 0.8] rad");
  check(inOpen(max_deck_pitch_rad, 0, 0.8), s, "max_deck_pitch_rad", "a value in (0, 0.8] rad");
  check(inOpen(touchdown_align_m, 0, 1), s, "touchdown_align_m", "a value in (0, 1] m");
  check(inOpen(max_touchdown_speed_mps, 0, 3), s, "max_touchdown_speed_mps",
        "a value in (0, 3] m/s");
  check(in(abort_backoff_m, 0, 5), s, "abort_backoff_m", "a value in [0, 5] m");
  check(max_aborts >= 1 && max_aborts <= 100, s, "max_aborts", "an integer in [1, 100]");
  check(inOpen(max_attempt_s, 0, 600), s, "max_attempt_s", "a value in (0, 600] s");
  check(landing_pad_timeout_s >= pad_timeout_s && landing_pad_timeout_s <= 10, s,
        "landing_pad_timeout_s", "a value in [pad_timeout_s, 10] s");
  check(compensation_pad_timeout_s >= pad_timeout_s &&
            compensation_pad_timeout_s <= landing_pad_timeout_s,
        s, "compensation_pad_timeout_s", "a value in [pad_timeout_s, landing_pad_timeout_s] s");
  check(in(range_timeout_s, 0, 5), s, "range_timeout_s", "a value in [0, 5] s");
  check(in(misalign_timeout_s, 0, 30), s, "misalign_timeout_s", "a value in [0, 30] s");
  check(!reacquire_climb || compensation_pad_timeout_s > pad_timeout_s, s, "reacquire_climb",
        "false unless compensation_pad_timeout_s is above pad_timeout_s (the climb to see the pad "
        "again would abort at once)");
  check(inOpen(control_period_max_s, 0, 5), s, "control_period_max_s", "a value in (0, 5] s");
}

void MissionParams::validate() const {
  const std::string s = "mission";
  check(inOpen(vertical_speed_mps, 0, 5), s, "vertical_speed_mps", "a value in (0, 5] m/s");
  check(inOpen(altitude_tolerance_m, 0, 2), s, "altitude_tolerance_m", "a value in (0, 2] m");
  check(inOpen(position_tolerance_m, 0, 10), s, "position_tolerance_m", "a value in (0, 10] m");
  check(inOpen(settle_speed_mps, 0, 5), s, "settle_speed_mps", "a value in (0, 5] m/s");
}

void LandingConfig::validate() const {
  range_filter.validate();
  horizontal.validate();
  gust_ff.validate();
  pbvs.validate();
  vertical.validate();
  inspection.validate();
  landing.validate();
  mission.validate();
  deck_predictor.validate();
  calm_window.validate();
  touchdown.validate();
  latency.validate();
  state_estimate.validate();
  pad_motion.validate();
  const double furthest_s =
      (landing.landing_height_m - landing.cut_height_m) / calm_window.final_speed_mps +
      calm_window.search_s + calm_window.refine_s;
  check(calm_window.wait_height_m == 0.0 ||
            (calm_window.wait_height_m > landing.cut_height_m &&
             calm_window.wait_height_m < landing.landing_height_m),
        "calm_window", "wait_height_m",
        "0 (off) or a value between landing.cut_height_m and landing.landing_height_m (its "
        "default is " + [] {
          std::ostringstream s;
          s << CalmWindowParams{}.wait_height_m;
          return s.str();
        }() + " m: a landing_height_m at or below it needs wait_height_m lower, or 0)");
  // A press started by a false spike (a gust) flies at press_speed_mps onto the deck.
  check(touchdown.press_speed_mps <= landing.max_touchdown_speed_mps, "touchdown", "press_speed_mps",
        "0 (off) or a value up to landing.max_touchdown_speed_mps");
  check(landing.touchdown_timing != TouchdownTiming::kCalmWindow ||
            furthest_s <= deck_predictor.max_horizon_s,
        "calm_window", "search_s",
        "(landing_height_m - cut_height_m) / final_speed_mps + search_s + refine_s within "
        "deck_predictor.max_horizon_s");
}

namespace {

using detail::FieldReader;

// Reads `key` into `value` (which holds the default), validated afterwards as a whole.
void num(FieldReader& r, const char* key, double& value, const char* expected) {
  value = r.number(key, value, expected);
}
void integer(FieldReader& r, const char* key, int& value, const char* expected) {
  value = r.integer(key, value, expected);
}

// validate() of a section, re-thrown at the file and line of the offending key.
template <typename Section>
void validateAt(const Section& section, const FieldReader& r) {
  try {
    section.validate();
  } catch (const InputError& e) {
    const std::string& field = e.field();
    const std::string key = field.substr(field.find('.') + 1);
    const int line = r.has(key) ? detail::lineOf(r.node()[key]) : detail::lineOf(r.node());
    throw InputError(r.file(), line, field, e.message());
  }
}

LandingConfig readLanding(const YAML::Node& root, const std::string& file) {
  LandingConfig c;
  FieldReader top(root, file, "");
  {
    FieldReader r = top.map("range_filter");
    RangeFilterConfig& f = c.range_filter;
    num(r, "measurement_std_m", f.measurement_std_m, "metres");
    num(r, "accel_std_mps2", f.accel_std_mps2, "m/s^2");
    num(r, "initial_velocity_std_mps", f.initial_velocity_std_mps, "m/s");
    num(r, "min_range_m", f.min_range_m, "metres");
    num(r, "max_range_m", f.max_range_m, "metres");
    num(r, "gate_sigma", f.gate_sigma, "a Mahalanobis distance");
    num(r, "stale_timeout_s", f.stale_timeout_s, "seconds");
    num(r, "reinit_gap_s", f.reinit_gap_s, "seconds");
    integer(r, "reinit_after_rejections", f.reinit_after_rejections, "a count");
    num(r, "reinit_spread_m", f.reinit_spread_m, "metres");
    integer(r, "min_updates_for_valid", f.min_updates_for_valid, "a count");
    f.tilt_correction = r.boolean("tilt_correction", f.tilt_correction, "true or false");
    num(r, "max_tilt_rad", f.max_tilt_rad, "radians");
    r.finish();
    validateAt(f, r);
  }
  {
    FieldReader r = top.map("horizontal");
    HorizontalPiParams& h = c.horizontal;
    num(r, "kp", h.kp, "a gain");
    num(r, "ki_per_s", h.ki_per_s, "a gain in 1/s");
    num(r, "max_correction_m", h.max_correction_m, "metres");
    num(r, "max_integral_m", h.max_integral_m, "metres");
    num(r, "max_setpoint_offset_m", h.max_setpoint_offset_m, "metres");
    r.finish();
    validateAt(h, r);
  }
  {
    FieldReader r = top.map("gust_ff");
    GustFeedForwardParams& g = c.gust_ff;
    g.enabled = r.boolean("enabled", g.enabled, "true or false");
    num(r, "compliance_s2", g.compliance_s2, "s^2");
    num(r, "velocity_noise_mps", g.velocity_noise_mps, "m/s");
    num(r, "disturbance_std_mps2", g.disturbance_std_mps2, "m/s^2");
    num(r, "disturbance_tau_s", g.disturbance_tau_s, "seconds");
    num(r, "washout_tau_s", g.washout_tau_s, "seconds");
    num(r, "max_accel_mps2", g.max_accel_mps2, "m/s^2");
    num(r, "max_offset_m", g.max_offset_m, "metres");
    num(r, "max_gap_s", g.max_gap_s, "seconds");
    r.finish();
    validateAt(g, r);
  }
  {
    FieldReader r = top.map("pbvs");
    PbvsParams& p = c.pbvs;
    num(r, "lambda_per_s", p.lambda_per_s, "a gain in 1/s");
    num(r, "lead_time_s", p.lead_time_s, "seconds");
    num(r, "max_speed_mps", p.max_speed_mps, "m/s");
    r.finish();
    validateAt(p, r);
  }
  {
    FieldReader r = top.map("vertical");
    VerticalParams& v = c.vertical;
    num(r, "descent_gain_per_s", v.descent_gain_per_s, "a gain in 1/s");
    num(r, "min_descent_mps", v.min_descent_mps, "m/s");
    num(r, "max_descent_mps", v.max_descent_mps, "m/s");
    num(r, "kp_velocity", v.kp_velocity, "a gain");
    num(r, "max_lead_m", v.max_lead_m, "metres");
    num(r, "max_down_speed_mps", v.max_down_speed_mps, "m/s");
    num(r, "max_up_speed_mps", v.max_up_speed_mps, "m/s");
    num(r, "max_accel_mps2", v.max_accel_mps2, "m/s^2");
    r.finish();
    validateAt(v, r);
  }
  {
    FieldReader r = top.map("inspection");
    InspectionParams& i = c.inspection;
    num(r, "start_radius_m", i.start_radius_m, "metres");
    num(r, "radius_step_m", i.radius_step_m, "metres");
    num(r, "max_radius_m", i.max_radius_m, "metres");
    num(r, "speed_mps", i.speed_mps, "m/s");
    r.finish();
    validateAt(i, r);
  }
  {
    FieldReader r = top.map("landing");
    StateMachineParams& s = c.landing;
    const std::string law = r.string("horizontal_law", toString(s.horizontal_law), "pi or pbvs");
    if (law == "pi") {
      s.horizontal_law = HorizontalLaw::kPi;
    } else if (law == "pbvs") {
      s.horizontal_law = HorizontalLaw::kPbvs;
    } else {
      r.fail("horizontal_law", "expected pi or pbvs, got '" + law + "'");
    }
    num(r, "max_tracking_altitude_m", s.max_tracking_altitude_m, "metres");
    num(r, "min_tracking_altitude_m", s.min_tracking_altitude_m, "metres");
    num(r, "altitude_tolerance_m", s.altitude_tolerance_m, "metres");
    num(r, "approx_deck_height_m", s.approx_deck_height_m, "metres");
    num(r, "deck_height_tau_s", s.deck_height_tau_s, "seconds");
    num(r, "vertical_speed_mps", s.vertical_speed_mps, "m/s");
    num(r, "transit_speed_mps", s.transit_speed_mps, "m/s");
    num(r, "position_tolerance_m", s.position_tolerance_m, "metres");
    num(r, "align_enter_m", s.align_enter_m, "metres");
    num(r, "align_exit_m", s.align_exit_m, "metres");
    num(r, "pad_timeout_s", s.pad_timeout_s, "seconds");
    num(r, "ascend_timeout_s", s.ascend_timeout_s, "seconds");
    num(r, "landing_height_m", s.landing_height_m, "metres");
    num(r, "cut_height_m", s.cut_height_m, "metres");
    num(r, "max_deck_roll_rad", s.max_deck_roll_rad, "radians");
    num(r, "max_deck_pitch_rad", s.max_deck_pitch_rad, "radians");
    num(r, "touchdown_align_m", s.touchdown_align_m, "metres");
    num(r, "max_touchdown_speed_mps", s.max_touchdown_speed_mps, "m/s");
    num(r, "abort_backoff_m", s.abort_backoff_m, "metres");
    integer(r, "max_aborts", s.max_aborts, "a count");
    num(r, "max_attempt_s", s.max_attempt_s, "seconds");
    num(r, "landing_pad_timeout_s", s.landing_pad_timeout_s, "seconds");
    num(r, "compensation_pad_timeout_s", s.compensation_pad_timeout_s, "seconds");
    num(r, "range_timeout_s", s.range_timeout_s, "seconds");
    num(r, "misalign_timeout_s", s.misalign_timeout_s, "seconds");
    s.reacquire_climb = r.boolean("reacquire_climb", s.reacquire_climb, "true or false");
    num(r, "control_period_max_s", s.control_period_max_s, "seconds");
    const std::string timing =
        r.string("touchdown_timing", toString(s.touchdown_timing), "immediate or calm_window");
    if (timing == "immediate") {
      s.touchdown_timing = TouchdownTiming::kImmediate;
    } else if (timing == "calm_window") {
      s.touchdown_timing = TouchdownTiming::kCalmWindow;
    } else {
      r.fail("touchdown_timing", "expected immediate or calm_window, got '" + timing + "'");
    }
    const std::string confirmation = r.string(
        "touchdown_confirmation", toString(s.touchdown_confirmation), "range, multi_sensor or auto");
    if (confirmation == "range") {
      s.touchdown_confirmation = TouchdownConfirmation::kRange;
    } else if (confirmation == "multi_sensor") {
      s.touchdown_confirmation = TouchdownConfirmation::kMultiSensor;
    } else if (confirmation == "auto") {
      s.touchdown_confirmation = TouchdownConfirmation::kAuto;
    } else {
      r.fail("touchdown_confirmation",
             "expected range, multi_sensor or auto, got '" + confirmation + "'");
    }
    r.finish();
    validateAt(s, r);
  }
  {
    FieldReader r = top.map("mission");
    MissionParams& m = c.mission;
    num(r, "vertical_speed_mps", m.vertical_speed_mps, "m/s");
    num(r, "altitude_tolerance_m", m.altitude_tolerance_m, "metres");
    num(r, "position_tolerance_m", m.position_tolerance_m, "metres");
    num(r, "settle_speed_mps", m.settle_speed_mps, "m/s");
    r.finish();
    validateAt(m, r);
  }
  {
    FieldReader r = top.map("deck_predictor");
    DeckPredictorConfig& d = c.deck_predictor;
    num(r, "sample_period_s", d.sample_period_s, "seconds");
    num(r, "window_s", d.window_s, "seconds");
    num(r, "min_window_s", d.min_window_s, "seconds");
    num(r, "refit_period_s", d.refit_period_s, "seconds");
    num(r, "min_frequency_radps", d.min_frequency_radps, "rad/s");
    num(r, "max_frequency_radps", d.max_frequency_radps, "rad/s");
    num(r, "frequency_step_radps", d.frequency_step_radps, "rad/s");
    integer(r, "harmonics", d.harmonics, "a count");
    num(r, "fit_weight_tau_s", d.fit_weight_tau_s, "seconds");
    num(r, "max_horizon_s", d.max_horizon_s, "seconds");
    num(r, "max_gap_s", d.max_gap_s, "seconds");
    num(r, "error_tau_s", d.error_tau_s, "seconds");
    integer(r, "min_checks", d.min_checks, "a count");
    num(r, "max_error_ratio", d.max_error_ratio, "a ratio");
    num(r, "max_abs_heave_m", d.max_abs_heave_m, "metres");
    num(r, "max_abs_tilt_rad", d.max_abs_tilt_rad, "radians");
    integer(r, "resonators", d.resonators, "a count");
    num(r, "resonator_frequency_step_radps", d.resonator_frequency_step_radps, "rad/s");
    num(r, "resonator_min_damping", d.resonator_min_damping, "a damping ratio");
    num(r, "resonator_max_damping", d.resonator_max_damping, "a damping ratio");
    r.finish();
    validateAt(d, r);
  }
  {
    FieldReader r = top.map("calm_window");
    CalmWindowParams& w = c.calm_window;
    num(r, "final_speed_mps", w.final_speed_mps, "m/s");
    num(r, "search_s", w.search_s, "seconds");
    num(r, "search_step_s", w.search_step_s, "seconds");
    num(r, "speed_scale_mps", w.speed_scale_mps, "m/s");
    num(r, "tilt_scale_rad", w.tilt_scale_rad, "radians");
    num(r, "refine_s", w.refine_s, "seconds");
    num(r, "max_wait_s", w.max_wait_s, "seconds");
    w.deck_velocity_ff = r.boolean("deck_velocity_ff", w.deck_velocity_ff, "true or false");
    num(r, "ff_lead_s", w.ff_lead_s, "seconds");
    num(r, "confidence_wait_s", w.confidence_wait_s, "seconds");
    w.measured_deck_velocity_ff =
        r.boolean("measured_deck_velocity_ff", w.measured_deck_velocity_ff, "true or false");
    num(r, "measured_ff_max_age_s", w.measured_ff_max_age_s, "seconds");
    w.tilt_without_confidence =
        r.boolean("tilt_without_confidence", w.tilt_without_confidence, "true or false");
    num(r, "max_cost", w.max_cost, "a number");
    num(r, "max_meet_speed_ratio", w.max_meet_speed_ratio, "a number");
    num(r, "approach_kp_velocity", w.approach_kp_velocity, "a number");
    w.best_window_after_wait =
        r.boolean("best_window_after_wait", w.best_window_after_wait, "true or false");
    integer(r, "relaxed_replans", w.relaxed_replans, "a count");
    w.level_at_touchdown = r.boolean("level_at_touchdown", w.level_at_touchdown, "true or false");
    w.recheck_at_start = r.boolean("recheck_at_start", w.recheck_at_start, "true or false");
    w.start_with_pad_seen =
        r.boolean("start_with_pad_seen", w.start_with_pad_seen, "true or false");
    num(r, "wait_height_m", w.wait_height_m, "metres");
    num(r, "wait_kp_velocity", w.wait_kp_velocity, "a number");
    num(r, "wait_height_max_error_m", w.wait_height_max_error_m, "metres");
    num(r, "wait_height_settle_s", w.wait_height_settle_s, "seconds");
    num(r, "max_wait_confident_s", w.max_wait_confident_s, "seconds");
    num(r, "approach_recheck_until_s", w.approach_recheck_until_s, "seconds");
    num(r, "approach_max_cost", w.approach_max_cost, "a number");
    num(r, "approach_retime_until_s", w.approach_retime_until_s, "seconds");
    w.meet_at_planned_time =
        r.boolean("meet_at_planned_time", w.meet_at_planned_time, "true or false");
    r.finish();
    validateAt(w, r);
  }
  {
    FieldReader r = top.map("touchdown");
    TouchdownDetectorConfig& t = c.touchdown;
    num(r, "gravity_mps2", t.gravity_mps2, "m/s^2");
    num(r, "spike_mps2", t.spike_mps2, "m/s^2");
    num(r, "spike_hold_s", t.spike_hold_s, "seconds");
    num(r, "max_imu_age_s", t.max_imu_age_s, "seconds");
    num(r, "thrust_window_s", t.thrust_window_s, "seconds");
    num(r, "contact_thrust_ratio", t.contact_thrust_ratio, "a ratio to the hover thrust");
    num(r, "max_thrust_age_s", t.max_thrust_age_s, "seconds");
    num(r, "range_agree_m", t.range_agree_m, "metres");
    num(r, "confirm_timeout_s", t.confirm_timeout_s, "seconds");
    num(r, "press_speed_mps", t.press_speed_mps, "m/s");
    num(r, "press_max_height_m", t.press_max_height_m, "metres");
    r.finish();
    validateAt(t, r);
  }
  {
    FieldReader r = top.map("latency");
    LatencyConfig& l = c.latency;
    l.compensation = r.boolean("compensation", l.compensation, "true or false");
    num(r, "reorder_window_s", l.reorder_window_s, "seconds");
    num(r, "max_forward_s", l.max_forward_s, "seconds");
    r.finish();
    validateAt(l, r);
  }
  {
    FieldReader r = top.map("state_estimate");
    StateSmootherConfig& e = c.state_estimate;
    num(r, "position_tau_s", e.position_tau_s, "seconds");
    num(r, "max_gap_s", e.max_gap_s, "seconds");
    r.finish();
    validateAt(e, r);
  }
  {
    FieldReader r = top.map("pad_motion");
    PadMotionConfig& m = c.pad_motion;
    m.enabled = r.boolean("enabled", m.enabled, "true or false");
    num(r, "accel_noise_mps2", m.accel_noise_mps2, "m/s^2");
    num(r, "min_pad_std_m", m.min_pad_std_m, "metres");
    num(r, "gps_noise_m", m.gps_noise_m, "metres");
    num(r, "gps_accel_noise_mps2", m.gps_accel_noise_mps2, "m/s^2");
    num(r, "initial_speed_std_mps", m.initial_speed_std_mps, "m/s");
    num(r, "gate_chi2", m.gate_chi2, "a squared distance");
    integer(r, "max_outliers", m.max_outliers, "a count");
    num(r, "reset_gap_s", m.reset_gap_s, "seconds");
    num(r, "max_track_std_m", m.max_track_std_m, "metres");
    num(r, "max_ff_speed_mps", m.max_ff_speed_mps, "m/s");
    num(r, "turn_window_s", m.turn_window_s, "seconds");
    num(r, "min_turn_rate_dps", m.min_turn_rate_dps, "deg/s");
    const std::string search = r.string("search", toString(m.search), "predicted or last_seen");
    if (search == "predicted") {
      m.search = PadSearch::kPredicted;
    } else if (search == "last_seen") {
      m.search = PadSearch::kLastSeen;
    } else {
      r.fail("search", "expected predicted or last_seen, got '" + search + "'");
    }
    r.finish();
    validateAt(m, r);
  }
  top.finish();
  try {
    c.validate();
  } catch (const InputError& e) {
    throw InputError(file, detail::lineOf(root), e.field(), e.message());
  }
  return c;
}

}  // namespace

LandingConfig loadLandingConfig(const std::string& path) {
  return readLanding(detail::loadYamlFile(path), path);
}

LandingConfig parseLandingConfig(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
  return readLanding(root, name);
}

}  // namespace deckland
