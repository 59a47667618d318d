#pragma once
/// \file
/// \brief The simulated world of one landing: the scenario YAML of docs/architecture.md, typed.
///
/// Every key has a default (given here, in docs/simulation.md and below), so an empty file is the
/// default scenario: the paper's sea (Pierson-Moskowitz, 7 m/s wind, 0.4-1.3 rad/s, 0.5 m peak to
/// peak), its 70 cm pad, a vessel at rest. Unknown keys, wrong types, values out of range and paths
/// that do not exist are refused with an InputError naming the file, line and key.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace deckland::sim {

/// Sea state driving the deck (Pierson-Moskowitz spectrum, band-limited).
struct SeaConfig {
  double wind_speed_mps = 7.0;                   ///< wind at 19.5 m, m/s, (0, 40]
  std::array<double, 2> band_radps{{0.4, 1.3}};  ///< frequencies kept, rad/s, 0 < lo < hi <= 10
  double heave_peak_to_peak_m = 0.5;  ///< highest minus lowest heave over the run, m, [0, 10]
  double roll_amplitude_deg = 3.0;    ///< peak roll over the run, deg, [0, 30]
  double pitch_amplitude_deg = 3.0;   ///< peak pitch over the run, deg, [0, 30]
  int components = 64;                ///< sinusoids in the sum, [1, 4096]
};

/// The vessel carrying the pad.
struct VesselConfig {
  double speed_mps = 0.0;  ///< forward speed along its heading, m/s, [0, 20]
  double heading_deg =
      0.0;  ///< heading of the bow (pad x axis), deg from map x (ENU), counter-clockwise
  /// Rate of turn, deg/s, [-30, 30] (positive: counter-clockwise): the heading, the pad's yaw and
  /// its velocity turn at it and the pad runs along a circle of radius speed / rate (the GPS too).
  double turn_rate_dps = 0.0;
  Eigen::Vector2d pad_start{0.0, 0.0};  ///< pad centre in the map frame at t = 0, m
  double deck_height_m =
      0.5;  ///< mean height of the pad surface above the map origin, m, [0.05, 20]
  Eigen::Vector2d deck_size_m{4.0, 3.0};  ///< deck extent around the pad (x bow, y port), m
  double gps_noise_m = 1.0;  ///< 1-sigma of the announced pad position (vessel GPS), m, [0, 20]
  double gps_rate_hz = 5.0;  ///< rate of the announced pad position, Hz, (0, 100]
  /// Constant error of the announced position (e.g. the GPS antenna is not at the pad), m.
  Eigen::Vector2d pad_offset_m{0.0, 0.0};
};

/// Ultrasonic rangefinder (HC-SR04-like), looking down along the body's -z.
struct RangefinderConfig {
  double rate_hz = 30.0;  ///< (0, 1000]
  double noise_m = 0.01;  ///< 1-sigma Gaussian noise, m, [0, 1]
  double min_m = 0.02;    ///< readings below are reported as min_m, m
  double max_m = 4.0;     ///< farthest echo, m; no echo reads `no_echo_m`
  double spike_prob =
      0.0;  ///< probability that a reading is a spike (uniform in [min, max]), [0, 1]
  double dropout_prob = 0.0;  ///< probability that a reading has no echo, [0, 1]
  double cone_deg = 15.0;     ///< full opening angle of the beam, deg, [0, 60]
  /// The reading when there is no echo: "max" (max_m, HC-SR04 timeout) or "zero".
  std::string no_echo = "max";
  /// Sensor in base_link, m: under the body, 0.10 m above the bottom of the landing gear, so that
  /// it reads about the paper's 10 cm motor-cut threshold when the gear touches the deck.
  Eigen::Vector3d position_b{0.0, 0.0, -0.02};
  /// A ray meeting a surface further than this from its normal gets no echo (the sound reflects
  /// away off a tilted deck), deg, (0, 90]; 90: every surface echoes.
  double max_incidence_deg = 90.0;
  /// The shortest time from one ping to the next (the HC-SR04's cycle: 0.06), s, [0, 1]; a tick
  /// of rate_hz sooner gives no reading. 0: every tick pings.
  double ping_period_s = 0.0;
  /// The reading is the range when the ping met the surface, d / c before its echo's return (the
  /// reading's stamp), not the range at its stamp.
  bool time_of_flight = false;
  /// Where the beam straddles an edge (some rays echo and some do not, or they echo more than
  /// 0.2 m apart), the probability that the reading is the farthest echo, [0, 1].
  double multipath_prob = 0.0;
  /// The air's temperature, degrees Celsius, [-30, 50], and its 1-sigma from run to run, [0, 20]:
  /// the sensor converts the echo's time at 20 C, so a warmer air reads short (about 0.17 % per
  /// degree).
  double air_temperature_c = 20.0;
  double air_temperature_std_c = 0.0;
};

/// The downward camera: intrinsics from the camera YAML, mounting and image effects here.
struct CameraSimConfig {
  double rate_hz = 30.0;  ///< camera_rate_hz, (0, 240]
  /// camera_optical origin in base_link, m: under the body's centre, so that the centre tag stays
  /// in view as long as possible on the final descent.
  Eigen::Vector3d position_b{0.0, 0.0, -0.06};
  /// Camera x (image right) is the body's -y and image down the body's -x (top of image forward).
  double noise_std = 0.0;      ///< Gaussian pixel noise, grey levels, [0, 100]
  double blur_sigma_px = 0.0;  ///< Gaussian blur, pixels, [0, 10]
  int save_frames = 4;         ///< camera frames saved as PNG per run (single runs), [0, 1000]
};

/// The autopilot's navigation estimate (navigation.h): what the pilot receives and what the
/// autopilot model controls on.
struct StateEstimateConfig {
  /// "mocap" (an indoor motion-capture / vision fix: sub-cm, no glitches, no baro) or "gps"
  /// (outdoor: an EKF fed by GPS); it sets the defaults of the keys below.
  std::string model = "mocap";
  double rate_hz = 50.0;  ///< (0, 1000]
  /// mocap: white noise 1-sigma (m, m/s). gps: white noise plus a slowly wandering position bias
  /// of 1-sigma `bias_m` with correlation time `bias_tau_s`.
  double position_noise_m = 0.002;
  double velocity_noise_mps = 0.01;
  double bias_m = 0.0;
  double bias_tau_s = 30.0;
  /// How the bias wanders. "second_order" (default): a first-order Gauss-Markov process low-passed
  /// once more with the same time constant, so the bias is smooth (its rate is about
  /// bias_m / bias_tau_s, 1.7 cm/s for the gps defaults), as the position of an EKF that fuses the
  /// IMU with GPS is. "first_order": the Gauss-Markov process itself, whose white increments make
  /// the position jump by 0.5 * sqrt(2 dt / tau) m per step (13 cm within 1 s for the gps
  /// defaults) while the velocity estimate stays unbiased: inconsistent, kept to reproduce the
  /// campaigns made with the first-order model (before 2026-12-14).
  std::string bias_model = "second_order";
  double attitude_noise_deg = 0.1;
  /// The estimate at t is of the truth at t - delay_s (the part of the EKF's delay its output
  /// predictor leaves), s, [0, 1]. 0: off.
  double delay_s = 0.0;
  /// GPS glitches (navigation_errors.h): onsets per minute (Poisson), [0, 60], 0: off; each a
  /// horizontal jump of the fix of glitch_m (m, [0, 20]) that the estimate follows over
  /// glitch_absorb_s (s, (0, 60]) and, the fix rejected, leaves again over glitch_recover_s
  /// (s, (0, 120]).
  double glitch_rate_per_min = 0.0;
  double glitch_m = 1.0;
  double glitch_absorb_s = 3.0;
  double glitch_recover_s = 5.0;
  /// The barometer's height drift: a smooth Gauss-Markov error of the estimate's z of 1-sigma
  /// baro_drift_m (m, [0, 20], 0: off) and correlation time baro_tau_s (s, (0, 1e5]).
  double baro_drift_m = 0.0;
  double baro_tau_s = 100.0;
  /// A per-run attitude bias, 1-sigma: roll and pitch attitude_bias_deg (deg, [0, 10]) and yaw
  /// yaw_bias_deg (deg, [0, 30]), about the world's axes. 0: off.
  double attitude_bias_deg = 0.0;
  double yaw_bias_deg = 0.0;
};

/// The quadrotor (3DR IRIS-class) and its autopilot model.
struct QuadConfig {
  Eigen::Vector3d start{-6.0, 4.0, 0.0};  ///< base of the landing gear at t = 0, map frame, m
  double start_yaw_deg = 0.0;
  double mass_kg = 1.5;        ///< [0.1, 20]
  double max_thrust_n = 30.0;  ///< all motors together, N (thrust to weight ~2), > m g
  double motor_tau_s = 0.03;   ///< first-order motor lag, s, [0, 1]
  double drag_coeff = 0.25;    ///< linear drag, N per m/s of air speed, [0, 10]
  double max_speed_mps = 3.0;  ///< horizontal speed limit of the position controller, m/s
  double max_tilt_deg = 30.0;  ///< attitude limit of the position controller, deg
  /// The airframe against the nominal values above, which the autopilot flies on (airframe.h):
  /// 1-sigma of the run's mass, thrust and drag as fractions, [0, 0.3]; 0: the nominal airframe.
  double mass_std_frac = 0.0;
  double thrust_std_frac = 0.0;
  double drag_std_frac = 0.0;
  /// The thrust lost by a drained battery, fraction, [0, 0.5], over battery_full_s, s, (0, 36000].
  double battery_sag_frac = 0.0;
  double battery_full_s = 900.0;
  /// Rotor radius for ground effect, m, [0, 0.5]; 0: no ground effect.
  double rotor_radius_m = 0.0;
};

/// The accelerometer of the autopilot's IMU (touchdown confirmation, docs/simulation.md): the
/// specific force in base_link from the Bullet body's velocity change over each sample period
/// (so a contact shows as a spike), plus a constant bias and white noise per axis.
struct ImuConfig {
  double rate_hz = 200.0;   ///< (0, 2000]
  double noise_mps2 = 0.2;  ///< 1-sigma white noise per axis, m/s^2, [0, 10]
  double bias_mps2 = 0.1;  ///< 1-sigma of the constant bias per axis (drawn per run), m/s^2, [0, 5]
  double thrust_rate_hz = 50.0;  ///< rate of the autopilot's thrust reports, Hz, (0, 1000]
};

/// Failures of the sensors and the weather.
struct FaultsConfig {
  double camera_drop_prob = 0.0;  ///< probability a frame is lost, [0, 1]
  std::vector<std::array<double, 2>>
      occlusions_s;  ///< [[t0, t1], ...], s: no image reaches the pilot
  /// [[t0, t1], ...], s: the rangefinder hears no echo (reads its `no_echo` value) in these windows
  std::vector<std::array<double, 2>> range_dropouts_s;
  double latency_s = 0.0;              ///< delay of camera and rangefinder data, s, [0, 2]
  double gust_mps = 0.0;               ///< 1-sigma of gusts around the wind, m/s, [0, 20]
  Eigen::Vector2d wind_mps{0.0, 0.0};  ///< steady wind at the quad, m/s (map x, y)
  /// A range glitch near the deck (the echo of an object above it under the sonar: a rope, a
  /// net, a railing): the first time the true range falls under range_glitch_below_m (after
  /// having been over twice it), for range_glitch_s seconds the readings fall short by
  /// range_glitch_m, the offset growing linearly over range_glitch_ramp_s. 0: off. m, [0, 10]
  double range_glitch_below_m = 0.0;
  double range_glitch_s = 2.0;       ///< s, (0, 30]
  double range_glitch_m = 0.3;       ///< m, [0, 5]
  double range_glitch_ramp_s = 0.4;  ///< s, [0, 10]
  /// A false echo held (a rope, a tether, a railing under the sonar; docs/simulation.md): from its
  /// trigger plus false_echo_delay_s, for false_echo_s seconds, every reading with an echo reads
  /// false_echo_m (false_echo_from: fixed), or the range of an object false_echo_m above the deck,
  /// true range - false_echo_m while that is above min_m (deck). 0: off. m, [0, 10]
  double false_echo_m = 0.0;
  double false_echo_s = 3.0;              ///< s, (0, 30]
  std::string false_echo_from = "fixed";  ///< fixed or deck
  /// The trigger, exactly one with false_echo_m > 0: the first control step the pilot reports
  /// this state (e.g. compensation), a time (s, >= 0; -1: none), or the first time the true range
  /// falls under false_echo_below_m after having been over twice it (m; 0: none).
  std::string false_echo_state;
  double false_echo_at_s = -1.0;
  double false_echo_below_m = 0.0;
  double false_echo_delay_s = 0.0;  ///< after the trigger, s, [0, 60]
};

/// Turbulence of the Dryden model (turbulence.h), added to the wind and gusts of `faults:`.
struct TurbulenceConfig {
  /// "none" (default: the wind is faults.wind_mps plus its gusts) or "dryden".
  std::string model = "none";
  /// W20, the wind speed at 20 ft (6.1 m) that sets the intensities (sigma_w = 0.1 W20), m/s,
  /// [0, 40]; when the file leaves it out, |faults.wind_mps|. Must be > 0 with model dryden.
  double wind_20ft_mps = 0.0;
  /// The floor of the speed V at which the frozen turbulence passes the quad (its speed through
  /// the mean air, faults.wind_mps), m/s, (0, 20].
  double min_airspeed_mps = 1.0;
};

/// One scenario file, resolved: paths are absolute, every value validated.
struct Scenario {
  std::uint64_t seed = 1;          ///< every random draw of the run derives from it
  double time_limit_s = 240.0;     ///< (0, 36000]
  double physics_rate_hz = 400.0;  ///< fixed Bullet step, Hz, [100, 5000]
  double control_rate_hz = 30.0;   ///< pilot steps (setpoints), Hz, (0, 1000]
  SeaConfig sea;
  VesselConfig vessel;
  std::string pad;      ///< absolute path of the pad YAML (default: <repo>/config/pad.yaml)
  std::string camera;   ///< absolute path of the camera YAML (default: config/camera.yaml)
  std::string mission;  ///< absolute path of the mission (default: config/land.mission)
  CameraSimConfig camera_sim;
  bool render = true;  ///< false: no images at all (faster, for pilots that do not need them)
  RangefinderConfig rangefinder;
  StateEstimateConfig state_estimate;
  QuadConfig quad;
  ImuConfig imu;
  FaultsConfig faults;
  TurbulenceConfig turbulence;
  /// `landing_config:` (optional): keys of config/landing.yaml, by section, set over the landing
  /// config the in-process pilot is given (e.g. {landing: {touchdown_confirmation: range}}), as
  /// YAML text;
  /// "" when none. The ROS landing node reads its own config.
  std::string landing_overrides;
  std::string source;  ///< the scenario file ("" when built in code)

  /// Ranges and consistency (also run by the loaders). Throws InputError naming the key.
  void validate() const;
};

/// The folder holding deckland's config/: the install's (share/deckland/config) for an installed
/// program, the source tree's for one run from its build tree.
std::string defaultConfigDir();
/// The folder holding the simulator's Python scripts (plot_run.py, campaigns.py), chosen the same
/// way.
std::string scriptsDir();

/// Read a scenario file; relative paths resolve against its folder; the pad, camera and mission
/// default to pad.yaml, camera.yaml and land.mission in `config_dir`. Throws InputError.
Scenario loadScenario(const std::string& path, const std::string& config_dir = defaultConfigDir());
/// The same from text; `dir` resolves relative paths, `name` stands for the file in messages.
Scenario parseScenario(const std::string& yaml_text, const std::string& dir,
                       const std::string& name = "<scenario>",
                       const std::string& config_dir = defaultConfigDir());

}  // namespace deckland::sim
