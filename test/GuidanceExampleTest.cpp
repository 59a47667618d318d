// Compiles and runs the C++ example of docs/guidance.md (extracted from it by CMake).
#include <gtest/gtest.h>

#include "guidance_example.inc"

TEST(GuidanceExample, TheDocumentedApplicationFliesTheDefaultMission) {
  Lander lander(DECKLAND_SOURCE_DIR "/config/landing.yaml",
                DECKLAND_SOURCE_DIR "/config/land.mission");
  deckland::VehicleState vehicle;
  vehicle.position_w = Eigen::Vector3d(-6, 4, 0);
  const double dt = 0.02, tau = 0.5;
  std::string first_phase;
  double max_z = 0;
  for (int k = 1; k <= 2500; ++k) {
    const double t = k * dt;
    vehicle.stamp_s = t;
    if (k % 2 == 0) lander.onRange(t, vehicle.position_w.z() - 0.5, vehicle.q_wb);
    const deckland::Setpoint sp = lander.onControlTick(t, vehicle);
    ASSERT_TRUE(sp.position_w.allFinite());
    ASSERT_FALSE(sp.motor_cut);  // no pad ever seen: never a motor cut
    if (first_phase.empty()) first_phase = lander.phase();
    vehicle.velocity_w = (sp.position_w - vehicle.position_w) / tau;
    vehicle.position_w += vehicle.velocity_w * dt;
    max_z = std::max(max_z, vehicle.position_w.z());
  }
  EXPECT_EQ(first_phase, "takeoff");
  // The camera never reports the pad here: the landing ends up searching at 4 m above the deck.
  EXPECT_EQ(lander.phase(), "inspection");
  EXPECT_NEAR(max_z, 4.5, 0.05);
}
