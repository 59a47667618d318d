// The simulator's turning vessel (vessel.turn_rate_dps) and a landing on it with the library's
// pilot (pad_motion enabled, the default of config/landing.yaml), for a fixed seed.
#include <gtest/gtest.h>

#include <cmath>

#include "SimTestUtil.h"
#include "deckland/input_error.h"
#include "deckland_sim/library_pilot.h"
#include "deckland_sim/run.h"
#include "deckland_sim/sea.h"

using namespace deckland::sim;

namespace {
const std::string& cfg() {
  static const std::string dir = test::makeConfigDir("pad_motion");
  return dir;
}
}  // namespace

TEST(SimTurningVessel, HeadingYawAndVelocityTurn) {
  VesselConfig v;
  v.speed_mps = 2.0;
  v.heading_deg = 30.0;
  v.turn_rate_dps = 3.0;
  SeaConfig calm;
  calm.heave_peak_to_peak_m = 0.0;
  calm.roll_amplitude_deg = 0.0;
  calm.pitch_amplitude_deg = 0.0;
  const SeaMotion sea(calm, v, 60.0, 1);
  const double r_m = 2.0 / (3.0 * M_PI / 180);  // turning circle radius
  const Eigen::Vector2d p0 = sea.at(0.0).wMd.translation().head<2>();
  // The centre of the circle lies r to port of the start.
  const double psi0 = 30.0 * M_PI / 180;
  const Eigen::Vector2d centre = p0 + r_m * Eigen::Vector2d(-std::sin(psi0), std::cos(psi0));
  for (double t : {10.0, 30.0, 60.0}) {
    const DeckState d = sea.at(t);
    const double psi = psi0 + 3.0 * M_PI / 180 * t;
    const Eigen::Matrix3d R = d.wMd.linear();
    EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), std::atan2(std::sin(psi), std::cos(psi)), 1e-9);
    EXPECT_NEAR(d.velocity_w.head<2>().norm(), 2.0, 1e-9);
    EXPECT_NEAR(std::atan2(d.velocity_w.y(), d.velocity_w.x()),
                std::atan2(std::sin(psi), std::cos(psi)), 1e-9);
    EXPECT_NEAR((d.wMd.translation().head<2>() - centre).norm(), r_m, 1e-6);
    EXPECT_NEAR(d.angular_velocity_w.z(), 3.0 * M_PI / 180, 1e-12);
    // The velocity is the derivative of the position.
    const Eigen::Vector2d fd =
        (sea.at(t + 1e-4).wMd.translation() - sea.at(t - 1e-4).wMd.translation()).head<2>() / 2e-4;
    EXPECT_LT((fd - d.velocity_w.head<2>()).norm(), 1e-5);
  }
}

TEST(SimTurningVessel, ScenarioReadsTheTurnRateWithItsRange) {
  const Scenario sc =
      test::scenarioFromText("vessel: {speed_mps: 2.0, turn_rate_dps: -4.5}\n", cfg());
  EXPECT_DOUBLE_EQ(sc.vessel.turn_rate_dps, -4.5);
  EXPECT_DOUBLE_EQ(test::scenarioFromText("", cfg()).vessel.turn_rate_dps, 0.0);
  try {
    test::scenarioFromText("vessel:\n  turn_rate_dps: 45\n", cfg());
    FAIL() << "45 deg/s accepted";
  } catch (const deckland::InputError& e) {
    EXPECT_NE(e.field().find("turn_rate_dps"), std::string::npos) << e.what();
    EXPECT_EQ(e.line(), 2);
  }
  EXPECT_THROW(test::scenarioFromText("vessel: {turn_rate_dps: .nan}\n", cfg()),
               deckland::InputError);
}

TEST(SimTurningVessel, LandsOnAVesselAt2mpsTurning) {
  // The scenario and mission of the campaigns (config/), the guidance of config/landing.yaml.
  const Scenario sc =
      loadScenario(std::string(DECKLAND_SOURCE_DIR) + "/config/scenarios/turning.yaml");
  ASSERT_DOUBLE_EQ(sc.vessel.speed_mps, 2.0);
  ASSERT_GT(std::abs(sc.vessel.turn_rate_dps), 0.0);
  Scenario one = sc;
  one.seed = 1;
  RunOptions ro;
  ro.plots = false;
  ro.write_trajectory = false;
  ro.save_frames = 0;
  const Outcome o = runLanding(one, libraryPilotFactory(), ro);
  EXPECT_TRUE(o.landed) << o.end_reason << " in " << o.final_state;
  EXPECT_FALSE(o.unsafe);
  ASSERT_TRUE(o.touchdown_error_m.has_value());
  EXPECT_LT(*o.touchdown_error_m, 0.15);
}
