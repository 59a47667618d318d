#pragma once
/// \file
/// \brief The landing state machine of the paper (Sec. II-E, Fig. 7): seven states, one function
/// per state, every transition a named predicate, every switch logged with time, from, to, reason,
/// and what happens within a state (the start, the calm window's notes, the motor cut) recorded
/// as events.
///
/// Called at a fixed control rate with the latest data and their ages (GuidanceInput); returns a
/// position setpoint for the autopilot, or a motor-cut request when, and only when, every landing
/// condition holds (GuidanceOutput). See docs/guidance.md for the diagram.
///
/// "Altitude" is the height of the vehicle above the deck: vehicle z minus the deck height, the
/// latter low-passed from the pad observations (deck_height_tau_s) and, before the pad was ever
/// seen, `approx_deck_height_m`. The relative height in compensation and landing comes from the
/// range filter only (the paper: the ultrasonic sensor, at a higher rate than vision).
///
/// What is known of the deck (its height, motion, the range's use, the pad's motion) comes from
/// a DeckEstimator (estimation/deck_estimator.h) updated at each step; the calm-window touchdown
/// is a CalmWindowPlanner's (calm_window_planner.h), which the landing state asks.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "deckland/estimation/deck_estimator.h"
#include "deckland/estimation/deck_predictor.h"
#include "deckland/guidance/calm_window_planner.h"
#include "deckland/guidance/height_check.h"
#include "deckland/guidance/laws.h"
#include "deckland/guidance/params.h"
#include "deckland/estimation/latency.h"
#include "deckland/estimation/pad_motion.h"
#include "deckland/types.h"

namespace deckland {

/// The seven states of the paper.
enum class LandingState {
  kInitialization,
  kInspection,
  kHolding,
  kDescending,
  kAscending,
  kCompensation,
  kLanding,
};
constexpr std::size_t kLandingStateCount = 7;

/// Lower-case name: initialization, inspection, holding, descending, ascending, compensation,
/// landing (the keys of outcome.json's `states`).
const char* toString(LandingState state);
/// Inverse of toString(); nullopt for any other text.
std::optional<LandingState> landingStateFromString(const std::string& name);
/// All states, in declaration order.
const std::array<LandingState, kLandingStateCount>& allLandingStates();

/// Everything guidance reads at one control step. Fill it from the latest data, with their own
/// capture stamps: guidance judges their age against `stamp_s` itself.
struct GuidanceInput {
  double stamp_s = 0.0;  ///< control time now (same clock as every stamp below), s
  VehicleState vehicle;  ///< autopilot state estimate
  PadObservation pad;    ///< latest pad observation (valid=false when none)
  /// PBVS only: the camera-frame estimate the observation came from, and the camera mounting.
  std::optional<PadEstimate> pad_camera;
  Eigen::Isometry3d bMc = Eigen::Isometry3d::Identity();
  RangeEstimate range;  ///< range filter's estimate (RangeFilter::estimate(stamp_s))
  /// Accelerometer and thrust evidence of a contact (TouchdownDetector::evidence(stamp_s)); read
  /// with landing.touchdown_confirmation: multi_sensor only. Default: unavailable.
  TouchdownEvidence touchdown;
};

/// One logged switch.
struct Transition {
  double stamp_s = 0.0;
  LandingState from = LandingState::kInitialization;
  LandingState to = LandingState::kInitialization;
  std::string reason;
};

/// Something recorded within a state, not a switch: the start, the calm window's notes
/// ("calm window: ..."), the motor cut.
struct Event {
  double stamp_s = 0.0;
  LandingState state = LandingState::kInitialization;  ///< the state it happened in
  std::string text;
};

/// One entry of the record, in the order things happened: a transition (log()[index]) or an
/// event (events()[index]).
struct RecordEntry {
  bool event = false;
  std::size_t index = 0;
};

/// Why the landing asks, at one step, to hand the vehicle back to its autopilot (a ROS node maps
/// it to `~give_up_action`): it gave up, the pad stayed lost past the ascent's timeout (the search
/// begins), or the range was lost in the final approach.
enum class HandBack { kNone, kGaveUp, kPadLost, kRangeLost };
const char* toString(HandBack hand_back);

/// What guidance asks of the autopilot at one step, and why.
struct GuidanceOutput {
  Setpoint setpoint;  ///< position + yaw (+ velocity feed-forward); motor_cut when landing
  LandingState state = LandingState::kInitialization;
  std::string reason;    ///< reason of the last transition (or of starting)
  double since_s = 0.0;  ///< time in the current state, s
  int aborts = 0;        ///< landing attempts aborted so far
  bool gave_up = false;  ///< max_aborts reached: holding at the safe altitude for good
  bool landed = false;   ///< the motor cut has been requested (latched)
  /// false: the vehicle state was unusable (NaN, zero quaternion, time going backwards, or older
  /// than control_period_max_s): the last setpoint is held and nothing else happens.
  bool input_ok = true;
  /// height_check: why the range is not vouched for this step ("" when it is, or not judged); a
  /// disagreement holds the descent, keeps compensation from landing and landing from the cut.
  std::string height_veto;
  /// Set at the step where the landing can no longer go on by itself (kNone otherwise).
  HandBack hand_back = HandBack::kNone;
};

/// Quantities derived from one GuidanceInput that the transition predicates read.
struct Situation {
  double now_s = 0.0;
  bool pad_seen = false;  ///< valid, finite, age <= pad_timeout_s
  /// valid, finite, age <= landing_pad_timeout_s: what landing goes on (the camera is too
  /// close to see a whole tag in the last decimetres). The error and tilt below come from
  /// this last observation when the pad is recent but not seen.
  bool pad_recent = false;
  double pad_age_s = 0.0;
  double pad_xy_std_m = 0.0;  ///< 1-sigma of the pad's position now (DeckState::pad_xy_std_m), m
  Eigen::Vector2d horizontal_error_m = Eigen::Vector2d::Zero();  ///< pad - vehicle, eq. (3)
  double altitude_m = 0.0;    ///< vehicle above the deck (low-passed deck height), m
  bool range_ok = false;      ///< range valid, not stale, finite
  double rel_height_m = 0.0;  ///< range filter height, m
  /// range filter height at its last accepted reading (RangeEstimate::reading_height_m), m; NaN:
  /// not given, the motor cut then reads rel_height_m alone
  double rel_height_at_reading_m = std::numeric_limits<double>::quiet_NaN();
  double rel_velocity_mps = 0.0;  ///< range filter velocity, m/s
  /// The time rel_velocity_mps is of (RangeEstimate::velocity_stamp_s; stamp_s when not given;
  /// now when held), s.
  double rel_velocity_stamp_s = 0.0;
  /// The deck's vertical velocity in the world as the range measures it (its deck datum), or as
  /// the hold predicts it; NaN when unknown. The measured deck-velocity feed-forward. m/s
  double deck_velocity_w_mps = std::numeric_limits<double>::quiet_NaN();
  /// Time since the range was last usable (range_ok), s; 0 while it is.
  double range_lost_s = 0.0;
  /// range_timeout_s: the relative height and velocity come from the deck's predicted heave or
  /// the pad seen now, not from the range, this step (nothing descends or cuts on them).
  bool range_held = false;
  double deck_roll_rad = 0.0;
  double deck_pitch_rad = 0.0;
  double time_in_state_s = 0.0;
  double distance_to_target_m = 0.0;  ///< initialization: horizontal distance to its target, m
  double hold_altitude_m =
      0.0;                 ///< holding's altitude target (above the minimum after an abort), m
  double attempt_s = 0.0;  ///< time since compensation was entered (the attempt), s
};

/// The transition conditions, each named after the arc it guards (docs/guidance.md lists the
/// parameter each reads). Pure functions of the situation and the parameters.
namespace transitions {
/// The pad is seen: a valid observation no older than pad_timeout_s.
bool padSeen(const Situation& s, const StateMachineParams& p);
/// The pad is lost: not padSeen.
bool padLost(const Situation& s, const StateMachineParams& p);
/// Landing: the last valid observation is no older than landing_pad_timeout_s.
bool padRecent(const Situation& s, const StateMachineParams& p);
/// Landing: the last valid observation is no older than touchdown_pad_age_s, what the final
/// descent above the cut height needs.
bool padFreshForTouchdown(const Situation& s, const StateMachineParams& p);
/// Aligned: pad seen and |e_xy| <= align_enter_m.
bool aligned(const Situation& s, const StateMachineParams& p);
/// Misaligned: pad seen and |e_xy| > align_exit_m (hysteresis with aligned).
bool misaligned(const Situation& s, const StateMachineParams& p);
/// Above the minimum tracking altitude: altitude > min_tracking_altitude_m + altitude_tolerance_m.
bool aboveMinTrackingAltitude(const Situation& s, const StateMachineParams& p);
/// At (or below) the minimum tracking altitude: not aboveMinTrackingAltitude.
bool atMinTrackingAltitude(const Situation& s, const StateMachineParams& p);
/// At the maximum tracking altitude: |altitude - max_tracking_altitude_m| <= altitude_tolerance_m.
bool atMaxTrackingAltitude(const Situation& s, const StateMachineParams& p);
/// The range estimate is usable: valid, not stale and finite.
bool rangeUsable(const Situation& s, const StateMachineParams& p);
/// Initialization's point reached: within position_tolerance_m horizontally and at the maximum
/// tracking altitude.
bool reachedInitialPoint(const Situation& s, const StateMachineParams& p);
/// Ascending has not seen the pad for ascend_timeout_s.
bool ascendTimedOut(const Situation& s, const StateMachineParams& p);
/// Deck level: |roll| <= max_deck_roll_rad and |pitch| <= max_deck_pitch_rad (from vision).
bool deckLevel(const Situation& s, const StateMachineParams& p);
/// Close to the deck: range usable and relative height <= landing_height_m.
bool closeToDeck(const Situation& s, const StateMachineParams& p);
/// The attempt (compensation then landing) has lasted longer than max_attempt_s.
bool attemptTimedOut(const Situation& s, const StateMachineParams& p);

/// Holding has reached its altitude target: |altitude - hold_altitude_m| <= altitude_tolerance_m
/// (after an abort it first climbs to the back-off altitude).
bool atHoldAltitude(const Situation& s, const StateMachineParams& p);
/// Holding -> descending: aligned, above the minimum tracking altitude, at the hold altitude.
bool holdingToDescending(const Situation& s, const StateMachineParams& p);
/// Holding -> compensation: aligned, at the minimum tracking altitude, range usable, and holding
/// there (not backing off after an abort: hold_altitude_m <= min + altitude_tolerance_m).
bool holdingToCompensation(const Situation& s, const StateMachineParams& p);
/// Compensation -> landing: close to the deck, deck level, and aligned.
bool compensationToLanding(const Situation& s, const StateMachineParams& p);

/// The motor-cut conditions, each on its own, so that a refusal can name what failed.
struct TouchdownCheck {
  bool below_cut_height = false;  ///< range usable and relative height < cut_height_m
  bool pad_recent = false;        ///< the pad seen within landing_pad_timeout_s
  double pad_age_s = 0.0;         ///< age of the last pad observation, s (named when not recent)
  bool aligned = false;           ///< pad recent and |e_xy| <= touchdown_align_m
  bool deck_level = false;        ///< pad recent and deckLevel
  bool slow = false;              ///< |relative vertical velocity| <= max_touchdown_speed_mps
  bool all() const { return below_cut_height && aligned && deck_level && slow; }
  /// Names of the failed conditions, comma separated ("" when all hold). With the pad not recent,
  /// "pad unseen for N s" stands for the alignment and the deck's tilt, which cannot be judged.
  std::string failed() const;
};
TouchdownCheck touchdownCheck(const Situation& s, const StateMachineParams& p);
}  // namespace transitions

/// The landing procedure. Construct, start(), then step() at the control rate.
class LandingStateMachine {
 public:
  /// Throws InputError when the config does not validate.
  explicit LandingStateMachine(const LandingConfig& config);

  /// Enter initialization at stamp_s: climb to the maximum tracking altitude above the
  /// approximate pad position (or above the vehicle's own position when none is given).
  void start(double stamp_s, const VehicleState& vehicle,
             const std::optional<Eigen::Vector2d>& approx_pad_xy_w = std::nullopt);
  /// Update the approximate pad position (e.g. the vessel's GPS, for a vessel under way): the
  /// initialization target and the inspection's centre follow it. With pad_motion enabled it also
  /// feeds the approximate pad's velocity estimate, stamped with the last step's time.
  void setApproximatePad(const Eigen::Vector2d& xy_w);

  /// The autopilot stopped following the setpoints (the pilot took over, or it left offboard
  /// mode) and follows them again from the next step(): the landing must not carry on from where
  /// it was. At that step the setpoint starts from where the vehicle is; a descent, compensation
  /// or final approach becomes holding at the current height above the deck (not an abort: no
  /// attempt is counted), holding holds the current height, and the other states carry on. The
  /// switch (or an event) is recorded with `reason`. Call it instead of stepping while the
  /// autopilot does not follow: steps against a vehicle that ignores them would run the landing
  /// on in the air.
  void resumeAfterInterruption(const std::string& reason);

  /// One control step. Must follow start(); stamps must not go backwards.
  GuidanceOutput step(const GuidanceInput& input);

  LandingState state() const { return state_; }
  bool started() const { return started_; }
  int aborts() const { return aborts_; }
  bool gaveUp() const { return gave_up_; }
  bool landed() const { return landed_; }
  /// The transitions (real switches only), in order.
  const std::vector<Transition>& log() const { return log_; }
  /// The events (start, calm-window notes, motor cut), in order.
  const std::vector<Event>& events() const { return events_; }
  /// Transitions and events merged in the order they happened.
  const std::vector<RecordEntry>& record() const { return record_; }
  /// The gust feed-forward's observer (gust_ff); its offset is in the setpoint when enabled.
  const GustFeedForward& gustFeedForward() const { return gust_; }
  /// Seconds spent in each state, indexed by static_cast<size_t>(LandingState).
  const std::array<double, kLandingStateCount>& timeInStates() const { return time_in_; }
  /// The situation of the last step (what the predicates saw).
  const Situation& situation() const { return sit_; }
  const std::optional<Eigen::Vector2d>& approximatePad() const { return deck_.approximatePad(); }
  double deckHeight() const { return deck_.state().height_w_m; }
  const LandingConfig& config() const { return config_; }
  /// The deck-motion model, fed at each step from the range filter (vehicle height minus the
  /// relative height, when over the pad) and the pad observations (height, roll, pitch).
  const DeckPredictor& deckPredictor() const { return deck_.predictor(); }
  const CalmWindowPlan& calmWindowPlan() const { return planner_.plan(); }
  /// The deck as estimated at the last step.
  const DeckState& deckState() const { return deck_.state(); }
  const DeckEstimator& deckEstimator() const { return deck_; }
  const CalmWindowPlanner& calmWindowPlanner() const { return planner_; }
  /// The height-consistency check (height_check.h): its last verdict and its counters.
  const HeightConsistencyCheck& heightCheck() const { return height_; }
  /// The pad's horizontal motion (pad_motion.h), fed with the pad observations and the
  /// approximate pad (fed whether or not pad_motion.enabled; used only when it is).
  const PadMotionEstimator& padMotion() const { return deck_.padMotion(); }
  /// Where the search (ascending, inspection) is centred at stamp_s with pad_motion enabled and
  /// pad_motion.search: predicted: the pad track's prediction while its 1-sigma is at most
  /// max_track_std_m, else the approximate pad moved along with its estimated velocity since its
  /// last fix; nullopt when neither is known. (With last_seen, or pad_motion off, ascending holds
  /// its setpoint and inspection circles approximatePad() instead.)
  /// `velocity_w`, when given, receives the centre's velocity (m/s).
  std::optional<Eigen::Vector2d> searchCentre(double stamp_s,
                                              Eigen::Vector2d* velocity_w = nullptr) const {
    return deck_.searchCentre(stamp_s, velocity_w);
  }

 private:
  // One function per state: sets the setpoint and takes at most one transition.
  void runInitialization(const GuidanceInput& in);
  void runInspection(const GuidanceInput& in);
  void runHolding(const GuidanceInput& in);
  void runDescending(const GuidanceInput& in);
  void runAscending(const GuidanceInput& in);
  void runCompensation(const GuidanceInput& in);
  void runLanding(const GuidanceInput& in);
  void runGaveUp(const GuidanceInput& in);
  // landing.touchdown_confirmation: multi_sensor. True when it took over the step (cut, veto,
  // refusal, or the gentle descent while waiting for contact evidence). touchdown_confirmation.cpp
  bool confirmTouchdown(const GuidanceInput& in, const transitions::TouchdownCheck& check);
  // height_check: true when the range is vouched for (or not judged). The first step of a
  // disagreement is an event naming `what` it stops (with `noted` given; *noted says that one
  // was recorded now).
  // touchdown_confirmation.cpp
  bool heightAgrees(const char* what, bool* noted);

  void switchTo(LandingState to, const std::string& reason);
  void resumeSafely(const std::string& reason);  // at the step after resumeAfterInterruption()
  void note(double stamp_s, const std::string& text);  // an event in the current state
  void abort(LandingState to, const std::string& reason);
  void situate(const GuidanceInput& in);
  // The setpoints (state_machine_setpoints.cpp): the horizontal law into sp_xy_ (track), ...
  void track(const GuidanceInput& in);
  // eq. (5)-(6) into sp_z_; final_approach: the calm window's constant relative descent. Not
  // allowed to descend, it holds the relative height, pulled back up to floor_m (landing_height_m
  // when negative).
  // press: touchdown.press_speed_mps down relative to the deck instead (after a contact spike).
  void compensate(const GuidanceInput& in, bool may_descend, bool final_approach = false,
                  double floor_m = -1.0, bool press = false);
  // landing.range_timeout_s: with the range unusable, the DeckEstimator's hold (the relative
  // height and velocity from the deck's predicted heave, or from the pad seen now) into sit_
  // (range_held). False: no hold (too long, neither source, or the rangefinder's offset to the
  // pad not learned) with the reason in why_not, and the caller aborts.
  bool holdRange(std::string* why_not);
  void rampZ(double target_z_w);  // altitude waypoints at vertical_speed_mps
  void setHorizontalFf(const Eigen::Vector2d& v_w);
  double deckZ() const { return deck_.state().height_w_m; }

  LandingConfig config_;
  HorizontalPi pi_;
  GustFeedForward gust_;  ///< gust_ff: the setpoint's offset against the disturbance
  PbvsTracker pbvs_;
  InspectionPattern inspection_;

  bool started_ = false;
  LandingState state_ = LandingState::kInitialization;
  double state_since_s_ = 0.0;
  double last_stamp_s_ = 0.0;
  double dt_s_ = 0.0;
  std::string reason_;
  int aborts_ = 0;
  bool gave_up_ = false;
  bool landed_ = false;
  std::vector<Transition> log_;
  std::vector<Event> events_;
  std::vector<RecordEntry> record_;
  std::array<double, kLandingStateCount> time_in_{};
  Situation sit_;

  Eigen::Vector2d init_xy_w_ = Eigen::Vector2d::Zero();  ///< initialization target
  /// The approximate pad's last new value in initialization (its motion carries the setpoint).
  std::optional<Eigen::Vector2d> init_prev_target_xy_w_;
  double init_prev_target_t_s_ = 0.0;                            ///< when it was seen to move, s
  Eigen::Vector2d init_target_vel_w_ = Eigen::Vector2d::Zero();  ///< its velocity estimate, m/s
  double hold_altitude_m_ = 0.0;  ///< holding: altitude target above the deck
  Eigen::Vector2d sp_xy_ = Eigen::Vector2d::Zero();
  double sp_z_ = 0.0;
  std::optional<std::string> resume_reason_;  ///< set by resumeAfterInterruption()
  HandBack hand_back_ = HandBack::kNone;      ///< of this step
  bool gave_up_reported_ = false;
  double vehicle_z_m_ = 0.0;      ///< vehicle height at the current step, world, m
  double vehicle_vz_mps_ = 0.0;   ///< vehicle vertical speed at the current step, m/s
  double attempt_since_s_ = 0.0;  ///< when compensation was entered
  double vz_cmd_mps_ = 0.0;       ///< last v*_z of compensation/landing (rate-limited)
  double sp_yaw_ = 0.0;
  Eigen::Vector3d ff_w_ = Eigen::Vector3d::Zero();
  bool has_ff_ = false;
  bool motor_cut_ = false;
  bool tracking_fresh_ = true;     ///< reset the integrators at the next tracking step
  DeckEstimator deck_;             ///< the deck, the range's use, the pad's motion
  CalmWindowPlanner planner_;      ///< the calm-window touchdown
  HeightConsistencyCheck height_;  ///< height_check: the range against camera and odometry
  double height_note_s_ = std::numeric_limits<double>::quiet_NaN();  ///< its last event, s
  bool confirm_waiting_ = false;  ///< multi_sensor: below the cut height, waiting for contact
  double confirm_since_s_ = 0.0;  ///< since when, s
  Eigen::Vector2d ff_xy_w_ =
      Eigen::Vector2d::Zero();          ///< horizontal feed-forward of this step, m/s
  double last_blind_climb_s_ = -1e300;  ///< reacquire_climb: the last step of a blind climb, s
  /// calm_window.wait_height_m: since when, in landing, the pad has been seen without a break
  /// with the horizontal error within wait_height_max_error_m (NaN: not so now), s.
  double steady_since_s_ = std::numeric_limits<double>::quiet_NaN();
  /// The vehicle's horizontal position in eq. (3): the position estimate, m.
  Eigen::Vector2d error_vehicle_xy_w_ = Eigen::Vector2d::Zero();
  /// misalign_timeout_s: the horizontal error went over align_exit_m in this attempt's
  /// compensation or landing and has not come back within align_enter_m (no descent)...
  bool misaligned_ = false;
  bool over_exit_ = false;           ///< ...it is over align_exit_m now, since misaligned_since_s_
  double misaligned_since_s_ = 0.0;  ///< s
  /// An abort's back-off (min_tracking_altitude_m + abort_backoff_m) still to be flown: kept by
  /// holding however it is entered (an abort to ascending, or holding -> ascending -> holding
  /// when the pad flickers), until descending or compensation is entered again.
  bool backoff_pending_ = false;
};

}  // namespace deckland
