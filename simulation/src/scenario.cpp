#include "deckland_sim/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "deckland/config/yaml_fields.h"
#include "deckland/guidance/params.h"
#include "deckland/guidance/state_machine.h"
#include "deckland/input_error.h"

namespace deckland::sim {
namespace fs = std::filesystem;
using detail::FieldReader;

namespace {

// Range check of an already-read value, failing at its key.
void inRange(const FieldReader& r, const std::string& key, double v, double lo, double hi,
             bool lo_open = false) {
  const bool ok = (lo_open ? v > lo : v >= lo) && v <= hi;
  if (!ok) {
    std::ostringstream m;
    m << "expected a value in " << (lo_open ? "(" : "[") << lo << ", " << hi << "], got " << v;
    r.fail(r.has(key) ? key : "", m.str());
  }
}

double num(FieldReader& r, const std::string& key, double def, double lo, double hi,
           const std::string& what, bool lo_open = false) {
  const double v = r.number(key, def, what);
  inRange(r, key, v, lo, hi, lo_open);
  return v;
}

std::string path(FieldReader& r, const std::string& key, const std::string& def_abs,
                 const std::string& dir) {
  std::string p = def_abs;
  if (r.has(key)) {
    p = r.string(key, "a file path (relative to the scenario file)");
    fs::path fp(p);
    if (fp.is_relative()) fp = fs::path(dir) / fp;
    p = fp.lexically_normal().string();
  }
  // The error_code overload: a name the OS refuses (too long, ...) is a bad field, not an escaped
  // filesystem_error (found by the scenario fuzz target: a 300-byte mission name).
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    r.fail(r.has(key) ? key : "",
           (ec ? "unusable file path (" + ec.message() + "): " : "no such file: ") + p);
  }
  return p;
}

Eigen::Vector2d vec2(FieldReader& r, const std::string& key, const Eigen::Vector2d& def,
                     const std::string& what) {
  auto v = r.numbers(key, 2, {def.x(), def.y()}, what);
  return {v[0], v[1]};
}
Eigen::Vector3d vec3(FieldReader& r, const std::string& key, const Eigen::Vector3d& def,
                     const std::string& what) {
  auto v = r.numbers(key, 3, {def.x(), def.y(), def.z()}, what);
  return {v[0], v[1], v[2]};
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& dir,
                       const std::string& name, const std::string& config_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
  Scenario s;
  s.source = name;
  FieldReader r(root, name, "");
  const int seed = r.integer("seed", 1, "a non-negative integer");
  if (seed < 0) r.fail("seed", "expected a non-negative integer");
  s.seed = static_cast<std::uint64_t>(seed);
  s.time_limit_s = num(r, "time_limit_s", s.time_limit_s, 0, 36000, "seconds", true);
  s.physics_rate_hz = num(r, "physics_rate_hz", s.physics_rate_hz, 100, 5000, "Hz");
  s.control_rate_hz = num(r, "control_rate_hz", s.control_rate_hz, 0, 1000, "Hz", true);
  {
    FieldReader m = r.map("sea");
    SeaConfig& c = s.sea;
    c.wind_speed_mps = num(m, "wind_speed_mps", c.wind_speed_mps, 0, 40, "m/s", true);
    auto b = m.numbers("band_radps", 2, {c.band_radps[0], c.band_radps[1]}, "[low, high] rad/s");
    if (!(b[0] > 0 && b[1] > b[0] && b[1] <= 10))
      m.fail("band_radps", "expected 0 < low < high <= 10 rad/s");
    c.band_radps = {b[0], b[1]};
    c.heave_peak_to_peak_m = num(m, "heave_peak_to_peak_m", c.heave_peak_to_peak_m, 0, 10, "m");
    c.roll_amplitude_deg = num(m, "roll_amplitude_deg", c.roll_amplitude_deg, 0, 30, "degrees");
    c.pitch_amplitude_deg = num(m, "pitch_amplitude_deg", c.pitch_amplitude_deg, 0, 30, "degrees");
    c.components = m.integer("components", c.components, "an integer");
    inRange(m, "components", c.components, 1, 4096);
    m.finish();
  }
  {
    FieldReader m = r.map("vessel");
    VesselConfig& c = s.vessel;
    c.speed_mps = num(m, "speed_mps", c.speed_mps, 0, 20, "m/s");
    c.heading_deg = num(m, "heading_deg", c.heading_deg, -360, 360, "degrees");
    c.turn_rate_dps = num(m, "turn_rate_dps", c.turn_rate_dps, -30, 30, "deg/s");
    c.pad_start = vec2(m, "pad_start", c.pad_start, "[x, y] m in the map frame");
    c.deck_height_m = num(m, "deck_height_m", c.deck_height_m, 0.05, 20, "m");
    c.deck_size_m = vec2(m, "deck_size_m", c.deck_size_m, "[x, y] m");
    if (!(c.deck_size_m.x() >= 0.7 && c.deck_size_m.y() >= 0.7 && c.deck_size_m.maxCoeff() <= 200))
      m.fail("deck_size_m", "expected sides in [0.7, 200] m");
    c.gps_noise_m = num(m, "gps_noise_m", c.gps_noise_m, 0, 20, "m");
    c.gps_rate_hz = num(m, "gps_rate_hz", c.gps_rate_hz, 0, 100, "Hz", true);
    c.pad_offset_m = vec2(m, "pad_offset_m", c.pad_offset_m, "[x, y] m");
    m.finish();
  }
  const std::string& cfg = config_dir;
  s.pad = path(r, "pad", cfg + "/pad.yaml", dir);
  s.camera = path(r, "camera", cfg + "/camera.yaml", dir);
  s.mission = path(r, "mission", cfg + "/land.mission", dir);
  s.camera_sim.rate_hz = num(r, "camera_rate_hz", s.camera_sim.rate_hz, 0, 240, "Hz", true);
  s.render = r.boolean("render", s.render, "true or false");
  {
    FieldReader m = r.map("camera_sim");
    CameraSimConfig& c = s.camera_sim;
    c.position_b = vec3(m, "position_b", c.position_b, "[x, y, z] m in base_link");
    c.noise_std = num(m, "noise_std", c.noise_std, 0, 100, "grey levels");
    c.blur_sigma_px = num(m, "blur_sigma_px", c.blur_sigma_px, 0, 10, "pixels");
    c.save_frames = m.integer("save_frames", c.save_frames, "an integer");
    inRange(m, "save_frames", c.save_frames, 0, 1000);
    m.finish();
  }
  {
    FieldReader m = r.map("rangefinder");
    RangefinderConfig& c = s.rangefinder;
    c.rate_hz = num(m, "rate_hz", c.rate_hz, 0, 1000, "Hz", true);
    c.noise_m = num(m, "noise_m", c.noise_m, 0, 1, "m");
    c.min_m = num(m, "min_m", c.min_m, 0, 10, "m");
    c.max_m = num(m, "max_m", c.max_m, 0, 50, "m", true);
    if (c.max_m <= c.min_m) m.fail("max_m", "expected max_m > min_m");
    c.spike_prob = num(m, "spike_prob", c.spike_prob, 0, 1, "a probability");
    c.dropout_prob = num(m, "dropout_prob", c.dropout_prob, 0, 1, "a probability");
    c.cone_deg = num(m, "cone_deg", c.cone_deg, 0, 60, "degrees");
    c.no_echo = m.string("no_echo", c.no_echo, "\"max\" or \"zero\"");
    if (c.no_echo != "max" && c.no_echo != "zero")
      m.fail("no_echo", "expected \"max\" or \"zero\"");
    c.position_b = vec3(m, "position_b", c.position_b, "[x, y, z] m in base_link");
    c.max_incidence_deg = num(m, "max_incidence_deg", c.max_incidence_deg, 0, 90, "degrees", true);
    c.ping_period_s = num(m, "ping_period_s", c.ping_period_s, 0, 1, "s");
    c.time_of_flight = m.boolean("time_of_flight", c.time_of_flight, "true or false");
    c.multipath_prob = num(m, "multipath_prob", c.multipath_prob, 0, 1, "a probability");
    c.air_temperature_c = num(m, "air_temperature_c", c.air_temperature_c, -30, 50, "degrees C");
    c.air_temperature_std_c =
        num(m, "air_temperature_std_c", c.air_temperature_std_c, 0, 20, "degrees C");
    m.finish();
  }
  {
    FieldReader m = r.map("state_estimate");
    StateEstimateConfig& c = s.state_estimate;
    c.model = m.string("model", c.model, "\"mocap\" or \"gps\"");
    if (c.model == "gps") {  // outdoor defaults, overridable below
      c.position_noise_m = 0.05;
      c.velocity_noise_mps = 0.05;
      c.bias_m = 0.5;
    } else if (c.model != "mocap") {
      m.fail("model", "expected \"mocap\" or \"gps\"");
    }
    c.rate_hz = num(m, "rate_hz", c.rate_hz, 0, 1000, "Hz", true);
    c.position_noise_m = num(m, "position_noise_m", c.position_noise_m, 0, 10, "m");
    c.velocity_noise_mps = num(m, "velocity_noise_mps", c.velocity_noise_mps, 0, 10, "m/s");
    c.bias_m = num(m, "bias_m", c.bias_m, 0, 20, "m");
    c.bias_tau_s = num(m, "bias_tau_s", c.bias_tau_s, 0, 1e5, "s", true);
    c.bias_model = m.string("bias_model", c.bias_model, "\"second_order\" or \"first_order\"");
    if (c.bias_model != "second_order" && c.bias_model != "first_order") {
      m.fail("bias_model", "expected \"second_order\" or \"first_order\"");
    }
    c.attitude_noise_deg = num(m, "attitude_noise_deg", c.attitude_noise_deg, 0, 10, "degrees");
    c.delay_s = num(m, "delay_s", c.delay_s, 0, 1, "s");
    c.glitch_rate_per_min =
        num(m, "glitch_rate_per_min", c.glitch_rate_per_min, 0, 60, "onsets per minute");
    c.glitch_m = num(m, "glitch_m", c.glitch_m, 0, 20, "m");
    c.glitch_absorb_s = num(m, "glitch_absorb_s", c.glitch_absorb_s, 0, 60, "s", true);
    c.glitch_recover_s = num(m, "glitch_recover_s", c.glitch_recover_s, 0, 120, "s", true);
    c.baro_drift_m = num(m, "baro_drift_m", c.baro_drift_m, 0, 20, "m");
    c.baro_tau_s = num(m, "baro_tau_s", c.baro_tau_s, 0, 1e5, "s", true);
    c.attitude_bias_deg = num(m, "attitude_bias_deg", c.attitude_bias_deg, 0, 10, "degrees");
    c.yaw_bias_deg = num(m, "yaw_bias_deg", c.yaw_bias_deg, 0, 30, "degrees");
    m.finish();
  }
  {
    FieldReader m = r.map("quad");
    QuadConfig& c = s.quad;
    c.start = vec3(m, "start", c.start, "[x, y, z] m in the map frame");
    c.start_yaw_deg = num(m, "start_yaw_deg", c.start_yaw_deg, -360, 360, "degrees");
    c.mass_kg = num(m, "mass_kg", c.mass_kg, 0.1, 20, "kg");
    c.max_thrust_n = num(m, "max_thrust_n", c.max_thrust_n, 0, 1000, "N", true);
    if (c.max_thrust_n <= 1.2 * c.mass_kg * 9.81)
      m.fail("max_thrust_n", "expected more than 1.2 times the weight (mass_kg * 9.81 N)");
    c.motor_tau_s = num(m, "motor_tau_s", c.motor_tau_s, 0, 1, "s");
    c.drag_coeff = num(m, "drag_coeff", c.drag_coeff, 0, 10, "N s/m");
    c.max_speed_mps = num(m, "max_speed_mps", c.max_speed_mps, 0, 20, "m/s", true);
    c.max_tilt_deg = num(m, "max_tilt_deg", c.max_tilt_deg, 5, 60, "degrees");
    c.mass_std_frac = num(m, "mass_std_frac", c.mass_std_frac, 0, 0.3, "a fraction");
    c.thrust_std_frac = num(m, "thrust_std_frac", c.thrust_std_frac, 0, 0.3, "a fraction");
    c.drag_std_frac = num(m, "drag_std_frac", c.drag_std_frac, 0, 0.3, "a fraction");
    c.battery_sag_frac = num(m, "battery_sag_frac", c.battery_sag_frac, 0, 0.5, "a fraction");
    c.battery_full_s = num(m, "battery_full_s", c.battery_full_s, 0, 36000, "s", true);
    c.rotor_radius_m = num(m, "rotor_radius_m", c.rotor_radius_m, 0, 0.5, "m");
    m.finish();
  }
  {
    FieldReader m = r.map("imu");
    ImuConfig& c = s.imu;
    c.rate_hz = num(m, "rate_hz", c.rate_hz, 0, 2000, "Hz", true);
    c.noise_mps2 = num(m, "noise_mps2", c.noise_mps2, 0, 10, "m/s^2");
    c.bias_mps2 = num(m, "bias_mps2", c.bias_mps2, 0, 5, "m/s^2");
    c.thrust_rate_hz = num(m, "thrust_rate_hz", c.thrust_rate_hz, 0, 1000, "Hz", true);
    m.finish();
  }
  {
    FieldReader m = r.map("faults");
    FaultsConfig& c = s.faults;
    c.camera_drop_prob = num(m, "camera_drop_prob", c.camera_drop_prob, 0, 1, "a probability");
    auto windows = [&m](const char* key, std::vector<std::array<double, 2>>* out) {
      YAML::Node list = m.optional(key);
      if (!list || list.IsNull()) return;
      if (!list.IsSequence()) m.fail(key, "expected a list of [t0, t1] windows, s");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const std::string f = m.fieldPath(key) + "[" + std::to_string(i) + "]";
        const YAML::Node w = list[i];
        if (!w.IsSequence() || w.size() != 2) m.failAt(w, f, "expected [t0, t1], s");
        const double t0 = m.toNumber(w[0], f, "seconds"), t1 = m.toNumber(w[1], f, "seconds");
        if (!(t0 >= 0 && t1 > t0)) m.failAt(w, f, "expected 0 <= t0 < t1");
        out->push_back({t0, t1});
      }
    };
    windows("occlusions_s", &c.occlusions_s);
    windows("range_dropouts_s", &c.range_dropouts_s);
    c.latency_s = num(m, "latency_s", c.latency_s, 0, 2, "s");
    c.gust_mps = num(m, "gust_mps", c.gust_mps, 0, 20, "m/s");
    c.wind_mps = vec2(m, "wind_mps", c.wind_mps, "[x, y] m/s");
    if (c.wind_mps.norm() > 20) m.fail("wind_mps", "expected a wind of at most 20 m/s");
    c.range_glitch_below_m = num(m, "range_glitch_below_m", c.range_glitch_below_m, 0, 10, "m");
    c.range_glitch_s = num(m, "range_glitch_s", c.range_glitch_s, 0, 30, "s", true);
    c.range_glitch_m = num(m, "range_glitch_m", c.range_glitch_m, 0, 5, "m");
    c.range_glitch_ramp_s = num(m, "range_glitch_ramp_s", c.range_glitch_ramp_s, 0, 10, "s");
    c.false_echo_m = num(m, "false_echo_m", c.false_echo_m, 0, 10, "m");
    c.false_echo_s = num(m, "false_echo_s", c.false_echo_s, 0, 30, "s", true);
    c.false_echo_from = m.string("false_echo_from", c.false_echo_from, "fixed or deck");
    if (c.false_echo_from != "fixed" && c.false_echo_from != "deck")
      m.fail("false_echo_from", "expected fixed or deck, got '" + c.false_echo_from + "'");
    c.false_echo_state = m.string("false_echo_state", c.false_echo_state, "a landing state name");
    if (!c.false_echo_state.empty() && !landingStateFromString(c.false_echo_state))
      m.fail("false_echo_state",
             "expected a landing state (initialization, inspection, holding, "
             "descending, ascending, compensation, landing), got '" +
                 c.false_echo_state + "'");
    c.false_echo_at_s = m.number("false_echo_at_s", c.false_echo_at_s, "seconds");
    if (!(c.false_echo_at_s == -1.0 || (c.false_echo_at_s >= 0 && c.false_echo_at_s <= 36000)))
      m.fail("false_echo_at_s", "expected -1 (none) or a time in [0, 36000] s");
    c.false_echo_below_m = num(m, "false_echo_below_m", c.false_echo_below_m, 0, 10, "m");
    c.false_echo_delay_s = num(m, "false_echo_delay_s", c.false_echo_delay_s, 0, 60, "s");
    const int triggers = (c.false_echo_state.empty() ? 0 : 1) + (c.false_echo_at_s >= 0 ? 1 : 0) +
                         (c.false_echo_below_m > 0 ? 1 : 0);
    if (c.false_echo_m > 0 && triggers != 1)
      m.fail("false_echo_m",
             "expected exactly one trigger: false_echo_state, false_echo_at_s or "
             "false_echo_below_m");
    m.finish();
  }
  {
    FieldReader m = r.map("turbulence");
    TurbulenceConfig& c = s.turbulence;
    c.model = m.string("model", c.model, "\"none\" or \"dryden\"");
    if (c.model != "none" && c.model != "dryden")
      m.fail("model", "expected \"none\" or \"dryden\", got '" + c.model + "'");
    c.wind_20ft_mps = num(m, "wind_20ft_mps", s.faults.wind_mps.norm(), 0, 40, "m/s");
    if (c.model == "dryden" && !(c.wind_20ft_mps > 0))
      m.fail("wind_20ft_mps",
             m.has("wind_20ft_mps")
                 ? "expected > 0 m/s with model dryden"
                 : "expected > 0 m/s with model dryden: set it (it defaults to |faults.wind_mps|, "
                   "which is 0 here)");
    c.min_airspeed_mps = num(m, "min_airspeed_mps", c.min_airspeed_mps, 0, 20, "m/s", true);
    m.finish();
  }
  if (const YAML::Node l = r.optional("landing_config"); l && !l.IsNull()) {
    if (!l.IsMap()) r.fail("landing_config", "expected a mapping of config/landing.yaml sections");
    s.landing_overrides = YAML::Dump(l);
    // Refused here when a key is unknown or out of range, not when the pilot starts.
    parseLandingConfig(s.landing_overrides, name + ": landing_config");
  }
  r.finish();
  s.validate();
  return s;
}

Scenario loadScenario(const std::string& file, const std::string& config_dir) {
  // A directory opens as a stream and reads as empty, i.e. as the default scenario: refuse it.
  // The error_code overload: a path the OS refuses is "cannot open", not a filesystem_error.
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file, 0, "", "is a directory, not a file");
  std::ifstream in(file);
  if (!in) throw InputError(file, 0, "", "cannot open the scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string dir = fs::absolute(fs::path(file)).parent_path().string();
  return parseScenario(ss.str(), dir, file, config_dir);
}

void Scenario::validate() const {
  auto bad = [&](const std::string& field, const std::string& msg) {
    throw InputError(source, 0, field, msg);
  };
  if (!(time_limit_s > 0)) bad("time_limit_s", "expected > 0 s");
  if (!(sea.band_radps[0] > 0 && sea.band_radps[1] > sea.band_radps[0]))
    bad("sea.band_radps", "expected 0 < low < high");
  if (!(sea.wind_speed_mps > 0)) bad("sea.wind_speed_mps", "expected > 0 m/s");
  if (sea.components < 1) bad("sea.components", "expected >= 1");
  if (!(camera_sim.rate_hz > 0)) bad("camera_rate_hz", "expected > 0 Hz");
  if (!(rangefinder.rate_hz > 0)) bad("rangefinder.rate_hz", "expected > 0 Hz");
  if (!(rangefinder.max_m > rangefinder.min_m)) bad("rangefinder.max_m", "expected > min_m");
  if (!(quad.max_thrust_n > 1.2 * quad.mass_kg * 9.81)) bad("quad.max_thrust_n", "too weak to fly");
  if (!(physics_rate_hz >= 100)) bad("physics_rate_hz", "expected >= 100 Hz");
  if (!(control_rate_hz > 0)) bad("control_rate_hz", "expected > 0 Hz");
  if (turbulence.model != "none" && turbulence.model != "dryden")
    bad("turbulence.model", "expected \"none\" or \"dryden\"");
  if (turbulence.model == "dryden" && !(turbulence.wind_20ft_mps > 0))
    bad("turbulence.wind_20ft_mps", "expected > 0 m/s with model dryden");
  if (!(turbulence.min_airspeed_mps > 0)) bad("turbulence.min_airspeed_mps", "expected > 0 m/s");
}

}  // namespace deckland::sim
