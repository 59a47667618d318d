// The keys of config/landing.yaml's sections that configure the estimation layer: the deck
// predictor, latency compensation, the state smoother and the pad's motion (landing_tables.cpp
// holds the others).
#include "config/config_table.h"
#include "config/landing_tables.h"
#include "deckland/guidance/params.h"

namespace deckland::detail {

const Section<DeckPredictorConfig>& deckPredictorTable() {
  using S = DeckPredictorConfig;
  static const Section<S> t{
      "deck_predictor",
      "deck heave (harmonic model), roll and pitch (resonator model) over a sliding window",
      {
          number("sample_period_s", &S::sample_period_s, "s", "(0, 1]",
                 "samples are averaged into bins this long", "a period"),
          number("window_s", &S::window_s, "s", "[5, 600]", "fit window", "a duration"),
          number("min_window_s", &S::min_window_s, "s", "[2, window_s]",
                 "data span needed before the first fit", "a duration"),
          number("refit_period_s", &S::refit_period_s, "s", "(0, 60]", "time between refits",
                 "a period"),
          number("min_frequency_radps", &S::min_frequency_radps, "rad/s",
                 "(0, max_frequency_radps)", "lowest frequency searched", "a frequency"),
          number("max_frequency_radps", &S::max_frequency_radps, "rad/s", "(0, 20]",
                 "highest frequency searched", "a frequency"),
          number("frequency_step_radps", &S::frequency_step_radps, "rad/s", "(0, 1]",
                 "grid step of the harmonic model's frequency search", "a step"),
          count("harmonics", &S::harmonics, "[1, 32]", "harmonics fitted to the heave"),
          number("fit_weight_tau_s", &S::fit_weight_tau_s, "s", "(0, 1e4]",
                 "a sample's weight in the fit is exp(-age / this)", "a duration"),
          number("max_horizon_s", &S::max_horizon_s, "s", "[0.5, 60]", "furthest prediction",
                 "a horizon"),
          number("max_gap_s", &S::max_gap_s, "s", "(sample_period_s, 600]",
                 "a longer gap in a signal's samples restarts its model", "a duration"),
          number("error_tau_s", &S::error_tau_s, "s", "(0, 1e4]",
                 "memory of the scored prediction errors (the uncertainty)", "a duration"),
          count("min_checks", &S::min_checks, "[1, 10000]",
                "scored predictions at a horizon before the model is trusted there"),
          number("max_error_ratio", &S::max_error_ratio, "", "(0, 10]",
                 "trusted when the scored RMS error is at most this times the signal's RMS",
                 "a ratio"),
          number("max_abs_heave_m", &S::max_abs_heave_m, "m", "(0, 1e5]",
                 "deck heights beyond this are refused", "a height"),
          number("max_abs_tilt_rad", &S::max_abs_tilt_rad, "rad", "(0, 1.5]",
                 "deck roll or pitch beyond this is refused", "an angle"),
          count("resonators", &S::resonators, "[1, 4]",
                "damped oscillators of the resonator model, at most"),
          number("resonator_frequency_step_radps", &S::resonator_frequency_step_radps, "rad/s",
                 "(0, 0.5]", "the resonator model's frequency grid step", "a step"),
          number("resonator_min_damping", &S::resonator_min_damping, "",
                 "[0.001, resonator_max_damping]", "lowest damping ratio searched",
                 "a damping ratio"),
          number("resonator_max_damping", &S::resonator_max_damping, "", "[0.001, 0.9]",
                 "highest damping ratio searched (three, geometric)", "a damping ratio"),
      }};
  return t;
}

const Section<LatencyConfig>& latencyTable() {
  using S = LatencyConfig;
  static const Section<S> t{
      "latency",
      "latency compensation of the range",
      {
          flag("compensation", &S::compensation,
               "bring the range estimate to the control time with the vehicle's own motion "
               "(false: the paper's relative filter)"),
          number("reorder_window_s", &S::reorder_window_s, "s", "[0, 2]",
                 "out-of-order readings this much older than the newest are re-ordered"),
          number("max_forward_s", &S::max_forward_s, "s", "(0, 2]",
                 "longest interval a range estimate is brought forward over"),
      }};
  return t;
}

const Section<StateSmootherConfig>& stateEstimateTable() {
  using S = StateSmootherConfig;
  static const Section<S> t{
      "state_estimate",
      "the autopilot's position estimate: its smoothing and the delay of its stamps",
      {
          number("position_tau_s", &S::position_tau_s, "s", "[0, 5]",
                 "complementary filter's time constant on the position (0: off)"),
          number("max_gap_s", &S::max_gap_s, "s", "(0, 10]",
                 "a longer gap between estimates restarts the filter"),
          number("stamp_delay_s", &S::stamp_delay_s, "s", "[0, 0.1]",
                 "each estimate describes the vehicle this long before its stamp (stamped on "
                 "arrival, without time synchronisation): re-stamped this much earlier"),
      }};
  return t;
}

const Section<PadMotionConfig>& padMotionTable() {
  using S = PadMotionConfig;
  static const Section<S> t{
      "pad_motion",
      "the pad's horizontal motion (constant-velocity Kalman filter): feed-forward, intercept, "
      "search centre",
      {
          flag("enabled", &S::enabled,
               "guidance uses the estimate; false: the paper's law and search"),
          number("accel_noise_mps2", &S::accel_noise_mps2, "m/s^2", "(0, 20]",
                 "white-acceleration noise of the pad's motion"),
          number("min_pad_std_m", &S::min_pad_std_m, "m", "(0, 5]",
                 "floor of an observation's 1-sigma"),
          number("gps_noise_m", &S::gps_noise_m, "m", "(0, 50]",
                 "1-sigma of the approximate pad (vessel GPS)"),
          number("gps_accel_noise_mps2", &S::gps_accel_noise_mps2, "m/s^2", "(0, 20]",
                 "white-acceleration noise of the approximate pad's filter"),
          number("initial_speed_std_mps", &S::initial_speed_std_mps, "m/s", "(0, 50]",
                 "prior 1-sigma of the pad's velocity when no GPS velocity is known"),
          number("gate_chi2", &S::gate_chi2, "", "(0, 1e4]",
                 "an observation further than this squared Mahalanobis distance is an outlier"),
          count("max_outliers", &S::max_outliers, "[1, 1000]",
                "outliers in a row before the track restarts at the new observation", "an integer"),
          number("reset_gap_s", &S::reset_gap_s, "s", "(0, 600]",
                 "a longer gap between observations restarts the track"),
          number("max_track_std_m", &S::max_track_std_m, "m", "(0, 100]",
                 "the track's prediction is used while its 1-sigma is under this"),
          number("max_ff_speed_mps", &S::max_ff_speed_mps, "m/s", "(0, 20]",
                 "limit of the horizontal velocity fed forward"),
          number("turn_window_s", &S::turn_window_s, "s", "[0.5, 30]",
                 "the pad's yaw observations over this give the turn rate"),
          number("min_turn_rate_dps", &S::min_turn_rate_dps, "deg/s", "[0, 30]",
                 "from this turn rate on, predictions follow a coordinated turn"),
          choice("search", &S::search,
                 std::vector<PadSearch>{PadSearch::kPredicted, PadSearch::kLastSeen},
                 "centre of the search for a lost pad: predicted or last_seen (the paper's)"),
      }};
  return t;
}

}  // namespace deckland::detail
