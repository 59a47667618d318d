#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>

#include "SimTestUtil.h"
#include "deckland/perception/camera_model.h"
#include "deckland/guidance.h"
#include "deckland/input_error.h"
#include "deckland/perception/pad_layout.h"
#include "deckland_sim/scenario.h"

using namespace deckland::sim;
using deckland::InputError;

namespace {
const std::string& cfg() {
  static const std::string dir = test::makeConfigDir("scenario");
  return dir;
}

// The error of parsing `text`, or "" when it parsed.
InputError errorOf(const std::string& text) {
  try {
    test::scenarioFromText(text, cfg());
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return InputError("", 0, "", "");
}
}  // namespace

TEST(ScenarioTest, EmptyFileIsThePapersDefaultScenario) {
  const Scenario s = test::scenarioFromText("", cfg());
  EXPECT_EQ(s.seed, 1u);
  EXPECT_DOUBLE_EQ(s.time_limit_s, 240);
  EXPECT_DOUBLE_EQ(s.sea.wind_speed_mps, 7.0);
  EXPECT_DOUBLE_EQ(s.sea.band_radps[0], 0.4);
  EXPECT_DOUBLE_EQ(s.sea.band_radps[1], 1.3);
  EXPECT_DOUBLE_EQ(s.sea.heave_peak_to_peak_m, 0.5);
  EXPECT_DOUBLE_EQ(s.vessel.deck_height_m, 0.5);
  EXPECT_DOUBLE_EQ(s.camera_sim.rate_hz, 30);
  EXPECT_DOUBLE_EQ(s.rangefinder.max_m, 4.0);
  EXPECT_EQ(s.quad.start, Eigen::Vector3d(-6, 4, 0));
  EXPECT_EQ(s.pad, cfg() + "/pad.yaml");
  EXPECT_EQ(s.mission, cfg() + "/land.mission");
  EXPECT_TRUE(s.faults.occlusions_s.empty());
}

TEST(ScenarioTest, ShippedScenariosLoadWithTheirFeatures) {
  for (const char* name : {"paper", "calm", "rough", "moving", "faults"}) {
    SCOPED_TRACE(name);
    EXPECT_NO_THROW(loadScenario(cfg() + "/scenarios/" + name + ".yaml", cfg()));
  }
  EXPECT_DOUBLE_EQ(loadScenario(cfg() + "/scenarios/rough.yaml", cfg()).sea.heave_peak_to_peak_m,
                   1.0);
  EXPECT_DOUBLE_EQ(loadScenario(cfg() + "/scenarios/moving.yaml", cfg()).vessel.speed_mps, 1.5);
  const Scenario f = loadScenario(cfg() + "/scenarios/faults.yaml", cfg());
  EXPECT_GT(f.rangefinder.spike_prob, 0);
  EXPECT_GT(f.rangefinder.dropout_prob, 0);
  EXPECT_GT(f.faults.camera_drop_prob, 0);
  EXPECT_EQ(f.faults.occlusions_s.size(), 1u);
  EXPECT_GT(f.faults.latency_s, 0);
  EXPECT_GT(f.faults.gust_mps, 0);
  // Relative paths resolved against the scenario's folder.
  EXPECT_EQ(f.pad, cfg() + "/pad.yaml");
}

TEST(ScenarioTest, ReadsEveryContractKey) {
  const Scenario s = test::scenarioFromText(
      "seed: 7\ntime_limit_s: 100\nsea: {wind_speed_mps: 9, band_radps: [0.5, 1.2],"
      " heave_peak_to_peak_m: 0.8, roll_amplitude_deg: 4, pitch_amplitude_deg: 2}\n"
      "vessel: {speed_mps: 1.0, heading_deg: 45, pad_start: [1, 2], deck_height_m: 0.7}\n"
      "camera_rate_hz: 20\n"
      "rangefinder: {rate_hz: 25, noise_m: 0.02, min_m: 0.03, max_m: 3.5, spike_prob: 0.1,"
      " dropout_prob: 0.2}\nquad: {start: [1, 2, 0]}\n"
      "faults: {camera_drop_prob: 0.3, occlusions_s: [[1, 2], [5, 6]], range_dropouts_s: [[3, 4]],"
      " latency_s: 0.1, gust_mps: 2}\n",
      cfg());
  EXPECT_EQ(s.seed, 7u);
  EXPECT_DOUBLE_EQ(s.sea.band_radps[1], 1.2);
  EXPECT_DOUBLE_EQ(s.vessel.heading_deg, 45);
  EXPECT_EQ(s.vessel.pad_start, Eigen::Vector2d(1, 2));
  EXPECT_DOUBLE_EQ(s.camera_sim.rate_hz, 20);
  EXPECT_DOUBLE_EQ(s.rangefinder.dropout_prob, 0.2);
  ASSERT_EQ(s.faults.occlusions_s.size(), 2u);
  EXPECT_DOUBLE_EQ(s.faults.occlusions_s[1][0], 5);
  ASSERT_EQ(s.faults.range_dropouts_s.size(), 1u);
  EXPECT_DOUBLE_EQ(s.faults.range_dropouts_s[0][1], 4);
}

TEST(ScenarioTest, UnknownKeyIsRefusedWithKeyAndLine) {
  const InputError e = errorOf("seed: 2\nsea:\n  heave_pp: 0.5\n");
  EXPECT_EQ(e.field(), "sea.heave_pp");
  EXPECT_EQ(e.line(), 3);
}

TEST(ScenarioTest, WrongTypeIsRefused) {
  const InputError e = errorOf("time_limit_s: 10\nsea: {wind_speed_mps: fast}\n");
  EXPECT_EQ(e.field(), "sea.wind_speed_mps");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(errorOf("vessel: {pad_start: [1, 2, 3]}\n").field(), "vessel.pad_start");
}

TEST(ScenarioTest, OutOfRangeIsRefused) {
  EXPECT_EQ(errorOf("rangefinder: {spike_prob: 1.5}\n").field(), "rangefinder.spike_prob");
  EXPECT_EQ(errorOf("sea: {band_radps: [1.3, 0.4]}\n").field(), "sea.band_radps");
  EXPECT_EQ(errorOf("\n\ntime_limit_s: -1\n").line(), 3);
  EXPECT_EQ(errorOf("faults: {occlusions_s: [[5, 1]]}\n").field(), "faults.occlusions_s[0]");
  EXPECT_EQ(errorOf("faults: {range_dropouts_s: [[1, 2], [3]]}\n").field(),
            "faults.range_dropouts_s[1]");
  EXPECT_EQ(errorOf("faults: {range_dropouts_s: 2}\n").field(), "faults.range_dropouts_s");
  EXPECT_EQ(errorOf("state_estimate: {model: sonar}\n").field(), "state_estimate.model");
  EXPECT_EQ(errorOf("state_estimate: {model: gps, bias_model: third_order}\n").field(),
            "state_estimate.bias_model");
}

TEST(ScenarioTest, TheSonarsEffectsAreOffByDefaultAndReadWithTheirRanges) {
  const Scenario d = test::scenarioFromText("seed: 1\n", cfg());
  EXPECT_DOUBLE_EQ(d.rangefinder.max_incidence_deg, 90.0);
  EXPECT_DOUBLE_EQ(d.rangefinder.ping_period_s, 0.0);
  EXPECT_FALSE(d.rangefinder.time_of_flight);
  EXPECT_DOUBLE_EQ(d.rangefinder.multipath_prob, 0.0);
  EXPECT_DOUBLE_EQ(d.rangefinder.air_temperature_std_c, 0.0);
  const Scenario s = test::scenarioFromText(
      "rangefinder: {max_incidence_deg: 15, ping_period_s: 0.06, time_of_flight: true,"
      " multipath_prob: 0.3, air_temperature_c: 28, air_temperature_std_c: 5}\n",
      cfg());
  EXPECT_DOUBLE_EQ(s.rangefinder.max_incidence_deg, 15.0);
  EXPECT_DOUBLE_EQ(s.rangefinder.ping_period_s, 0.06);
  EXPECT_TRUE(s.rangefinder.time_of_flight);
  EXPECT_DOUBLE_EQ(s.rangefinder.multipath_prob, 0.3);
  EXPECT_DOUBLE_EQ(s.rangefinder.air_temperature_c, 28.0);
  EXPECT_DOUBLE_EQ(s.rangefinder.air_temperature_std_c, 5.0);
  EXPECT_EQ(errorOf("rangefinder: {max_incidence_deg: 0}\n").field(),
            "rangefinder.max_incidence_deg");
  EXPECT_EQ(errorOf("rangefinder: {ping_period_s: 2}\n").field(), "rangefinder.ping_period_s");
  EXPECT_EQ(errorOf("rangefinder: {time_of_flight: 3}\n").field(), "rangefinder.time_of_flight");
  EXPECT_EQ(errorOf("rangefinder: {air_temperature_c: 80}\n").field(),
            "rangefinder.air_temperature_c");
}

TEST(ScenarioTest, TheNavigationKeysAreReadAndCheckedAndOffByDefault) {
  const Scenario d = test::scenarioFromText("state_estimate: {model: gps}\n", cfg());
  EXPECT_EQ(d.state_estimate.delay_s, 0.0);
  EXPECT_EQ(d.state_estimate.glitch_rate_per_min, 0.0);
  EXPECT_EQ(d.state_estimate.baro_drift_m, 0.0);
  EXPECT_EQ(d.state_estimate.attitude_bias_deg, 0.0);
  EXPECT_EQ(d.state_estimate.yaw_bias_deg, 0.0);
  const Scenario s = test::scenarioFromText(
      "state_estimate: {model: gps, delay_s: 0.05, glitch_rate_per_min: 0.5, glitch_m: 1.2,"
      " glitch_absorb_s: 2, glitch_recover_s: 4, baro_drift_m: 0.3, baro_tau_s: 80,"
      " attitude_bias_deg: 0.5, yaw_bias_deg: 2}\n",
      cfg());
  const StateEstimateConfig& c = s.state_estimate;
  EXPECT_DOUBLE_EQ(c.delay_s, 0.05);
  EXPECT_DOUBLE_EQ(c.glitch_rate_per_min, 0.5);
  EXPECT_DOUBLE_EQ(c.glitch_m, 1.2);
  EXPECT_DOUBLE_EQ(c.glitch_absorb_s, 2);
  EXPECT_DOUBLE_EQ(c.glitch_recover_s, 4);
  EXPECT_DOUBLE_EQ(c.baro_drift_m, 0.3);
  EXPECT_DOUBLE_EQ(c.baro_tau_s, 80);
  EXPECT_DOUBLE_EQ(c.attitude_bias_deg, 0.5);
  EXPECT_DOUBLE_EQ(c.yaw_bias_deg, 2);
  const InputError e = errorOf("seed: 1\nstate_estimate:\n  model: gps\n  delay_s: 2\n");
  EXPECT_EQ(e.field(), "state_estimate.delay_s");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(errorOf("state_estimate: {glitch_rate_per_min: -1}\n").field(),
            "state_estimate.glitch_rate_per_min");
  EXPECT_EQ(errorOf("state_estimate: {glitch_absorb_s: 0}\n").field(),
            "state_estimate.glitch_absorb_s");
  EXPECT_EQ(errorOf("state_estimate: {baro_tau_s: 0}\n").field(), "state_estimate.baro_tau_s");
  EXPECT_EQ(errorOf("state_estimate: {yaw_bias_deg: 45}\n").field(), "state_estimate.yaw_bias_deg");
  EXPECT_EQ(errorOf("state_estimate: {glitch_step_m: 1}\n").field(),
            "state_estimate.glitch_step_m");
}

TEST(ScenarioTest, TheTurbulenceIsOffByDefaultAndItsKeysAreChecked) {
  for (const char* name : {"paper", "calm", "rough", "moving", "faults"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(loadScenario(cfg() + "/scenarios/" + name + ".yaml", cfg()).turbulence.model, "none");
  }
  const Scenario d = test::scenarioFromText("", cfg());
  EXPECT_EQ(d.turbulence.model, "none");
  EXPECT_EQ(d.turbulence.wind_20ft_mps, 0.0);
  EXPECT_DOUBLE_EQ(d.turbulence.min_airspeed_mps, 1.0);
  // W20 defaults to the steady wind's speed.
  const Scenario w =
      test::scenarioFromText("faults: {wind_mps: [3, 4]}\nturbulence: {model: dryden}\n", cfg());
  EXPECT_EQ(w.turbulence.model, "dryden");
  EXPECT_DOUBLE_EQ(w.turbulence.wind_20ft_mps, 5.0);
  const Scenario s = test::scenarioFromText(
      "turbulence: {model: dryden, wind_20ft_mps: 8, min_airspeed_mps: 2.5}\n", cfg());
  EXPECT_DOUBLE_EQ(s.turbulence.wind_20ft_mps, 8.0);
  EXPECT_DOUBLE_EQ(s.turbulence.min_airspeed_mps, 2.5);
  const InputError e = errorOf("seed: 1\nturbulence:\n  model: von_karman\n");
  EXPECT_EQ(e.field(), "turbulence.model");
  EXPECT_EQ(e.line(), 3);
  EXPECT_NE(std::string(e.what()).find("dryden"), std::string::npos);
  EXPECT_EQ(errorOf("turbulence: {model: dryden, wind_20ft_mps: -1}\n").field(),
            "turbulence.wind_20ft_mps");
  EXPECT_EQ(errorOf("turbulence: {wind_20ft_mps: 41}\n").field(), "turbulence.wind_20ft_mps");
  EXPECT_EQ(errorOf("turbulence: {wind_20ft_mps: fast}\n").field(), "turbulence.wind_20ft_mps");
  EXPECT_EQ(errorOf("turbulence: {model: dryden, wind_20ft_mps: 0}\n").field(),
            "turbulence.wind_20ft_mps");
  // No W20 and no steady wind: nothing would set the intensities.
  const InputError none = errorOf("turbulence: {model: dryden}\n");
  EXPECT_EQ(none.field(), "turbulence.wind_20ft_mps");
  EXPECT_NE(std::string(none.what()).find("faults.wind_mps"), std::string::npos);
  EXPECT_EQ(errorOf("turbulence: {min_airspeed_mps: 0}\n").field(), "turbulence.min_airspeed_mps");
  EXPECT_EQ(errorOf("turbulence: {model: dryden, wind_20ft_mps: 8, sigma_mps: 1}\n").field(),
            "turbulence.sigma_mps");
  EXPECT_EQ(errorOf("turbulence: dryden\n").field(), "turbulence");
  // The bench's rough sea in Dryden air loads.
  const Scenario b =
      loadScenario(std::string(DECKLAND_SOURCE_DIR) + "/bench/turbulence_rough.yaml", cfg());
  EXPECT_EQ(b.turbulence.model, "dryden");
  EXPECT_DOUBLE_EQ(b.turbulence.wind_20ft_mps, 8.0);
  EXPECT_EQ(b.faults.gust_mps, 0.0);
}

TEST(ScenarioTest, MissingFileIsRefused) {
  const InputError e = errorOf("seed: 1\npad: no_such_pad.yaml\n");
  EXPECT_EQ(e.field(), "pad");
  EXPECT_EQ(e.line(), 2);
  EXPECT_NE(e.message().find("no_such_pad.yaml"), std::string::npos);
  EXPECT_THROW(loadScenario(cfg() + "/scenarios/none.yaml", cfg()), InputError);
}

TEST(ScenarioTest, AFileNameTheSystemRefusesIsABadField) {
  // Found by the scenario fuzz target: a 300-byte mission name made std::filesystem throw
  // filesystem_error ("File name too long") out of the parser instead of an InputError.
  const InputError e = errorOf("seed: 1\nmission: " + std::string(300, 'm') + "\n");
  EXPECT_EQ(e.field(), "mission");
  EXPECT_NE(e.message().find("unusable file path"), std::string::npos) << e.message();
}

// The same hole in the loaders themselves: a file path the OS refuses (ENAMETOOLONG) given on the
// command line is an InputError naming it ("cannot open"), for every file kind.
TEST(ScenarioTest, EveryLoaderRefusesAPathTheSystemRefuses) {
  const std::string name =
      (std::filesystem::temp_directory_path() / (std::string(300, 'x') + ".yaml")).string();
  auto expectCannotOpen = [&](const std::function<void()>& load, const char* what) {
    try {
      load();
      ADD_FAILURE() << what << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), name) << what;
      EXPECT_NE(e.message().find("cannot open"), std::string::npos) << what << ": " << e.message();
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": not an InputError: " << e.what();
    }
  };
  expectCannotOpen([&] { loadScenario(name, cfg()); }, "scenario");
  expectCannotOpen([&] { deckland::loadLandingConfig(name); }, "landing config");
  expectCannotOpen([&] { deckland::loadMission(name); }, "mission");
  expectCannotOpen([&] { deckland::loadPadLayout(name); }, "pad layout");
  expectCannotOpen([&] { deckland::loadCameraModel(name); }, "camera");
}

TEST(ScenarioTest, SyntaxErrorNamesTheLine) {
  const InputError e = errorOf("seed: 1\nsea: [1, 2\n");
  EXPECT_GT(e.line(), 0);
}

// lost_pad.yaml (search after a loss): a vessel under way and turning, the camera blind for several
// seconds at a time the vehicle tracks the pad (docs/simulation.md, docs/results.md "Search").
TEST(ScenarioTest, LostPadScenarioLosesThePadOnAVesselUnderWay) {
  const Scenario s = loadScenario(cfg() + "/scenarios/lost_pad.yaml", cfg());
  EXPECT_GE(s.vessel.speed_mps, 1.5);
  EXPECT_LE(s.vessel.speed_mps, 2.0);
  EXPECT_GT(std::abs(s.vessel.turn_rate_dps), 0.0);
  EXPECT_GT(s.vessel.gps_rate_hz, 0.0);  // the approximate pad is a live input
  ASSERT_EQ(s.faults.occlusions_s.size(), 1u);
  const auto& w = s.faults.occlusions_s[0];
  EXPECT_GE(w[1] - w[0], 3.0);
  EXPECT_LE(w[1] - w[0], 6.0);
  EXPECT_GT(w[0], 33.5);  // after the pad is first seen on this mission (30-33 s)
  EXPECT_LT(w[1], s.time_limit_s);
  EXPECT_EQ(s.pad, cfg() + "/pad.yaml");
  EXPECT_EQ(s.mission, cfg() + "/land.mission");
}
