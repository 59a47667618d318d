// Touchdown confirmation in the closed loop: the simulated accelerometer and thrust reach the
// library's pilot, and with landing.touchdown_confirmation: multi_sensor it lands on a fixed seed,
// the motor cut confirmed by the contact.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "LandingRecord.h"
#include "SimTestUtil.h"
#include "deckland_sim/library_pilot.h"
#include "deckland/input_error.h"
#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"

using namespace deckland::sim;

namespace {
const std::string& cfg() {
  static const std::string dir = test::makeConfigDir("touchdown");
  return dir;
}

// The library's pilot, remembering the last reason of its landing state machine and how many
// accelerometer and thrust samples reached it.
struct Seen {
  std::string reason;
  std::size_t imu = 0, thrust = 0;
};
class WatchedPilot : public LibraryPilot {
 public:
  WatchedPilot(const PilotContext& ctx, const std::string& landing, Seen* seen)
      : LibraryPilot(ctx, landing, ""), seen_(seen) {}
  deckland::Setpoint step(const SensorFrame& in) override {
    const deckland::Setpoint sp = LibraryPilot::step(in);
    const auto record = deckland_test::mergedRecord(pipeline().sequencer().landing());
    seen_->reason = record.empty() ? "" : record.back().reason;
    seen_->imu = pipeline().touchdownDetector().imuCount();
    seen_->thrust = pipeline().touchdownDetector().thrustCount();
    return sp;
  }

 private:
  Seen* seen_;
};

Outcome land(const std::string& scenario_text, const std::string& confirmation, Seen* seen) {
  const std::string landing =
      test::writeFile(cfg() + "/landing_" + confirmation + ".yaml",
                      "landing: {touchdown_confirmation: " + confirmation + "}\n");
  const Scenario sc = test::scenarioFromText(scenario_text, cfg());
  RunOptions ro;
  ro.plots = false;
  ro.write_trajectory = false;
  return runLanding(
      sc,
      [landing, seen](const PilotContext& ctx) -> std::unique_ptr<Pilot> {
        return std::make_unique<WatchedPilot>(ctx, landing, seen);
      },
      ro);
}

// The paper's scenario (the defaults are its sea, pad, camera and mission), a fixed seed.
std::string paperScenario() {
  return "seed: 3\ntime_limit_s: 120\nquad: {start: [-6.0, 4.0, 0.0]}\n";
}
}  // namespace

TEST(SimRunTouchdown, LandsWithMultiSensorConfirmationOnAFixedSeed) {
  Seen seen;
  const Outcome o = land(paperScenario(), "multi_sensor", &seen);
  std::string problems;
  for (const std::string& p : o.problems) problems += p + "; ";
  ASSERT_TRUE(o.landed) << o.end_reason << " / " << problems << " / " << seen.reason;
  EXPECT_FALSE(o.unsafe);
  EXPECT_TRUE(o.touched_deck);
  ASSERT_TRUE(o.touchdown_rel_vz_mps.has_value());
  EXPECT_LT(std::abs(*o.touchdown_rel_vz_mps), 0.6);
  EXPECT_NE(seen.reason.find("contact confirmed"), std::string::npos) << seen.reason;
  // 200 Hz accelerometer, 50 Hz thrust over the whole run.
  EXPECT_GT(seen.imu, static_cast<std::size_t>(150 * o.sim_time_s));
  EXPECT_GT(seen.thrust, static_cast<std::size_t>(40 * o.sim_time_s));
  // The cut came after the spike and the thrust fall, the quad on the deck under power.
  EXPECT_NE(seen.reason.find("accelerometer spike"), std::string::npos) << seen.reason;
  EXPECT_NE(seen.reason.find("weight on the deck"), std::string::npos) << seen.reason;
}

TEST(SimRunTouchdown, ImuAndRangeGlitchScenarioKeysAreReadAndChecked) {
  const Scenario sc =
      loadScenario(std::string(DECKLAND_SOURCE_DIR) + "/config/scenarios/range_glitch.yaml");
  EXPECT_DOUBLE_EQ(sc.faults.range_glitch_below_m, 0.45);
  EXPECT_DOUBLE_EQ(sc.faults.range_glitch_m, 0.3);
  EXPECT_DOUBLE_EQ(sc.faults.range_glitch_ramp_s, 1.0);
  EXPECT_DOUBLE_EQ(sc.imu.rate_hz, 200.0);  // default
  const Scenario s =
      test::scenarioFromText("imu: {rate_hz: 400, noise_mps2: 0.5, bias_mps2: 0.0}\n", cfg());
  EXPECT_DOUBLE_EQ(s.imu.rate_hz, 400.0);
  EXPECT_DOUBLE_EQ(s.imu.noise_mps2, 0.5);
  EXPECT_DOUBLE_EQ(s.faults.range_glitch_below_m, 0.0);  // off unless asked for
  EXPECT_THROW(test::scenarioFromText("imu: {rate_hz: 0}\n", cfg()), deckland::InputError);
  EXPECT_THROW(test::scenarioFromText("imu: {gyro: 1}\n", cfg()), deckland::InputError);
  EXPECT_THROW(test::scenarioFromText("faults: {range_glitch_m: -0.1}\n", cfg()),
               deckland::InputError);
}
