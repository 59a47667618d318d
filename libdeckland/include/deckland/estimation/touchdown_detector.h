#pragma once
/// \file
/// \brief Touchdown evidence besides the range: the contact's acceleration spike and the fall of
/// the thrust the vehicle needs (its apparent weight is taken by the deck). Beyond the paper
/// (docs/guidance.md "Touchdown confirmation").
///
/// Inputs, each with its capture stamp:
///  - accelerometer samples: specific force in base_link (what an IMU measures: a_body - g, so
///    about (0, 0, +9.81) m/s^2 at hover), m/s^2;
///  - the autopilot's collective thrust relative to hover: 1 at hover, 0 at zero thrust
///    (PX4: the normalised thrust setpoint divided by MPC_THR_HOVER / the hover-thrust estimate;
///    the simulator: thrust / (m g)), dimensionless.
///
/// Evidence at time t:
///  - spike: some accelerometer sample of the last spike_hold_s has | |f| - g | > spike_mps2
///    (a contact stops the relative descent within a few milliseconds: a large, short spike);
///  - thrust low: the mean thrust ratio over the last thrust_window_s is below
///  contact_thrust_ratio.
/// Contact evidence is both together. NaN or Inf samples and samples whose stamp goes backwards
/// are refused; evidence is unavailable when the newest sample of a source is older than its
/// max age (stale) or there was never one.
///
/// touchdownVerdict() combines the evidence with the range (what the state machine reads):
/// contact when the contact evidence is there and the range says at most range_agree_m (with the
/// feet on the deck a sonar reads about its own height above them, 0.10 m on the simulated quad,
/// which is the paper's cut height: the range need not go under the cut height as well),
/// disagreement when the evidence is there and the range says higher (or is unusable).

#include <Eigen/Core>

#include <deque>
#include <limits>
#include <string>

namespace deckland {

/// Parameters of the touchdown evidence (section `touchdown` of config/landing.yaml).
struct TouchdownDetectorConfig {
  double gravity_mps2 = 9.81;          ///< |g|, m/s^2, [9, 10.5]
  double spike_mps2 = 4.0;             ///< | |f| - g | above it: a spike, m/s^2, (0, 100]
  double spike_hold_s = 1.5;           ///< a spike counts this long, s, (0, 10]
  double max_imu_age_s = 0.1;          ///< newest accelerometer sample older: stale, s, (0, 2]
  double thrust_window_s = 0.3;        ///< thrust ratio averaged over this, s, (0, 5]
  double contact_thrust_ratio = 0.85;  ///< mean thrust / hover thrust below it: low, (0, 1]
  double max_thrust_age_s = 0.2;       ///< newest thrust sample older: stale, s, (0, 2]
  double range_agree_m =
      0.25;  ///< contact evidence agrees with a range height up to this, m, (0, 2]
  double confirm_timeout_s =
      2.0;  ///< below the cut height without contact evidence this long: veto, s, (0, 30]
  double press_speed_mps =
      0.5;  ///< press down at this relative speed after a contact spike, m/s, 0 (off) or (0, 2]
  double press_max_height_m = 0.15;  ///< the range at most this for the press, m, (0, 0.5]
  /// Throws InputError naming the first field out of its range ("touchdown.<field>").
  void validate() const;
};

/// The evidence at one time (what GuidanceInput carries).
struct TouchdownEvidence {
  bool imu_ok = false;           ///< an accelerometer sample no older than max_imu_age_s
  bool thrust_ok = false;        ///< a thrust sample no older than max_thrust_age_s
  bool spike = false;            ///< imu_ok and a spike within spike_hold_s
  bool thrust_low = false;       ///< thrust_ok and the mean ratio below contact_thrust_ratio
  double peak_spike_mps2 = 0.0;  ///< largest | |f| - g | within spike_hold_s, m/s^2
  /// Stamp of the newest sample above spike_mps2 within spike_hold_s, s; NaN when there is none
  /// (or the evidence was built without it). The state machine ignores a spike older than a
  /// lift-off the range has seen since: it belongs to the contact that ended.
  double last_spike_s = std::numeric_limits<double>::quiet_NaN();
  double thrust_ratio = 1.0;  ///< mean thrust / hover over thrust_window_s
  /// An accelerometer and a thrust sample have both been accepted at least once (the sources are
  /// wired in); what landing.touchdown_confirmation: auto decides on.
  bool wired = false;
  /// Both sources present and fresh.
  bool available() const { return imu_ok && thrust_ok; }
  /// Spike and thrust fall together.
  bool contact() const { return spike && thrust_low; }
  /// What the evidence says, for logs ("no accelerometer spike (peak 0.8 m/s^2), thrust 0.97 of
  /// hover", "accelerometer stale", ...).
  std::string describe() const;
};

enum class TouchdownVerdict {
  kNoContact,     ///< nothing to confirm yet (or the range below the cut without contact)
  kContact,       ///< contact evidence and the range at most range_agree_m: the cut may go on
  kDisagreement,  ///< contact evidence, the range says higher than range_agree_m (or unusable)
  kUnavailable,   ///< accelerometer or thrust missing or stale
};
const char* toString(TouchdownVerdict verdict);

/// Combine the evidence with the range filter's height. Pure.
/// \param range_ok the range estimate is usable; rel_height_m its height above the deck, m
TouchdownVerdict touchdownVerdict(const TouchdownEvidence& evidence, bool range_ok,
                                  double rel_height_m, const TouchdownDetectorConfig& config);

/// Keeps the recent accelerometer and thrust samples and says what they show.
class TouchdownDetector {
 public:
  /// Throws InputError when the config does not validate.
  explicit TouchdownDetector(const TouchdownDetectorConfig& config = {});

  /// An accelerometer sample: specific force in base_link, m/s^2. False (and ignored) when not
  /// finite or older than the previous sample.
  bool addImu(double stamp_s, const Eigen::Vector3d& specific_force_b);
  /// A collective-thrust sample relative to hover (1 = hover), in [0, 10]. False (and ignored)
  /// when not finite, out of range or older than the previous sample.
  bool addThrust(double stamp_s, double thrust_ratio);

  /// The evidence at now_s (samples after now_s are not used).
  TouchdownEvidence evidence(double now_s) const;

  /// Samples accepted so far.
  std::size_t imuCount() const { return imu_count_; }
  std::size_t thrustCount() const { return thrust_count_; }
  const TouchdownDetectorConfig& config() const { return config_; }

 private:
  struct Sample {
    double stamp_s;
    double value;
  };
  void trim(std::deque<Sample>& q, double keep_s);

  TouchdownDetectorConfig config_;
  std::deque<Sample> imu_;     ///< | |f| - g |
  std::deque<Sample> thrust_;  ///< thrust ratio
  std::size_t imu_count_ = 0, thrust_count_ = 0;
};

}  // namespace deckland
