// The landing state machine waiting for the calm window: the wait height, the wait's gain, the
// wait's length on a confident heave, each entry into landing waiting anew.
#include <gtest/gtest.h>

#include "StateMachineRig.h"

namespace {
// In landing, `s` seconds at relative height `h` (still): the vertical velocity commanded then.
double landingCommandAfter(Rig& r, double h, double s) {
  r.range(h, 0.0);
  for (double k = 0; k < s; k += kDt) {
    r.step();
    EXPECT_EQ(r.state(), LandingState::kLanding) << r.last().reason;
  }
  return r.out.setpoint.velocity_ff_w.z();
}
}  // namespace

// calm_window.wait_height_m: waiting in landing for the calm window with the pad seen steadily
// (wait_height_settle_s, the error within wait_height_max_error_m), a vehicle above
// landing_height_m is brought down to the wait height (no faster than twice final_speed_mps: the
// command plus its Kp term), held there, pushed back up from below it. Seen 6 cm off (a gust), or
// seen for less than the settle time, it floats at landing_height_m as without the key; the pad
// unseen (past pad_timeout_s, within landing_pad_timeout_s: no abort), it goes back up towards
// landing_height_m, where the camera's view is wider. Without the key a vehicle above
// landing_height_m floats (no command), as it always did, and one under it is pulled back up.
TEST(StateMachineLanding, WaitHeightHoldsAWaitingVehicleLowWhileThePadIsSeenSteadily) {
  for (const double wait_m : {0.0, 0.25}) {
    LandingConfig c;
    c.calm_window.wait_height_m = wait_m;
    Rig r(c);
    toCalmWindowLanding(r);
    const double above = c.landing.landing_height_m + 0.05;
    r.seeWithError(Vector2d(c.calm_window.wait_height_max_error_m + 0.02, 0.0));
    EXPECT_NEAR(landingCommandAfter(r, above, 2.0), 0.0, 1e-6) << wait_m;  // off centre: floats
    r.seeWithError(Vector2d::Zero());
    const double settling = landingCommandAfter(r, above, 0.5 * c.calm_window.wait_height_settle_s);
    EXPECT_NEAR(settling, 0.0, 1e-6) << wait_m;  // not yet steady long enough
    const double at_landing_height =
        landingCommandAfter(r, above, c.calm_window.wait_height_settle_s);
    const double at_wait_height = landingCommandAfter(r, 0.25, 1.0);
    const double below = landingCommandAfter(r, 0.2, 1.0);
    if (wait_m > 0.0) {
      EXPECT_LT(at_landing_height, -0.3 * c.calm_window.final_speed_mps);
      EXPECT_GE(at_landing_height, -2.0 * c.calm_window.final_speed_mps - 1e-9);
      EXPECT_NEAR(at_wait_height, 0.0, 1e-6);
    } else {
      EXPECT_NEAR(at_landing_height, 0.0, 1e-6);
      EXPECT_GT(at_wait_height, 0.0);  // under landing_height_m: back up
    }
    EXPECT_GT(below, 0.0) << wait_m;
    // A gust at the wait height (seen 6 cm off): back up towards landing_height_m at once.
    r.seeWithError(Vector2d(c.calm_window.wait_height_max_error_m + 0.02, 0.0));
    EXPECT_GT(landingCommandAfter(r, 0.25, 0.3), 0.0) << wait_m;
    r.seeWithError(Vector2d::Zero());
    const double settled = landingCommandAfter(r, 0.25, 1.5);
    if (wait_m > 0.0) EXPECT_NEAR(settled, 0.0, 1e-6);  // steady again: held low again
    // Blind at the wait height: back up towards landing_height_m, with the key or without.
    r.blind();
    r.range(0.25, 0.0);
    const double blind_from = r.t;
    while (r.t - blind_from < c.landing.pad_timeout_s + 0.3) {
      r.step();
      ASSERT_EQ(r.state(), LandingState::kLanding) << r.last().reason;
    }
    EXPECT_GT(r.out.setpoint.velocity_ff_w.z(), 0.0) << wait_m;
    EXPECT_EQ(r.sm->aborts(), 0);
  }
}

// calm_window.wait_kp_velocity: waiting in landing for the calm window (floating above
// landing_height_m, where eq. (5)'s desired relative velocity is 0), the command's part that
// answers a relative velocity is the wait's own gain times it: falling at 0.1 m/s, each 0.5 of
// gain commands 0.05 m/s more upwards (the feed-forward, whatever it is, the same for all three).
TEST(StateMachineLanding, WaitKpVelocityIsTheGainOnTheRelativeVelocityInTheWait) {
  std::map<double, double> command;
  for (const double kp : {0.0, 0.5, 1.0}) {
    LandingConfig c;
    c.calm_window.wait_kp_velocity = kp;
    Rig r(c);
    toCalmWindowLanding(r);
    r.range(c.landing.landing_height_m + 0.05, -0.1);
    for (double k = 0; k < 1.0; k += kDt) {
      r.step();
      ASSERT_EQ(r.state(), LandingState::kLanding) << r.last().reason;
    }
    command[kp] = r.out.setpoint.velocity_ff_w.z();
  }
  EXPECT_NEAR(command[0.5] - command[0.0], 0.05, 1e-6);
  EXPECT_NEAR(command[1.0] - command[0.5], 0.05, 1e-6);
}

// calm_window.max_wait_confident_s: with the heave predicted with confidence (a steady rise the
// model follows) the wait for a window goes on to max_wait_confident_s; with a heave no model
// predicts (white noise seen in the deck's height) it ends at max_wait_s. No window is ever quiet
// enough here (the deck rolled 2.9 deg, J about 4). A max_wait_confident_s at or below max_wait_s
// changes nothing: max_wait_s ends every wait.
TEST(StateMachineLanding, MaxWaitConfidentWaitsLongerOnlyOnAConfidentHeave) {
  struct Case {
    bool predictable;
    double max_wait_confident_s, expected_s;
  };
  for (const Case& cs : {Case{true, 25.0, 25.0}, Case{false, 25.0, 15.0}, Case{true, 8.0, 15.0}}) {
    const bool predictable = cs.predictable;
    LandingConfig c;
    c.calm_window.max_wait_s = 15.0;
    c.calm_window.max_wait_confident_s = cs.max_wait_confident_s;
    c.landing.max_attempt_s = 200.0;
    Rig r(c);
    toCalmWindowLanding(r);
    const double z0 = r.in.vehicle.position_w.z(), t0 = r.t;
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.1);
    r.range(c.landing.landing_height_m, 0.0);
    double ended_s = -1.0, waited_s = -1.0;
    for (double k = 0; k < 30.0 && ended_s < 0.0; k += kDt) {
      const double heave = predictable ? 0.03 * (r.t - t0) : noise(rng);
      r.in.vehicle.position_w.z() = z0 + heave;  // the range constant: the deck moves with it
      r.pad_z = kDeckZ + heave;
      r.in.pad.deck_roll_rad = 0.05 + 0.005 * std::sin(r.t);
      r.in.pad.deck_pitch_rad = 0.005 * std::sin(1.3 * r.t);
      r.step();
      ASSERT_EQ(r.state(), LandingState::kLanding) << r.last().reason;
      for (const auto& l : r.record()) {
        const auto at = l.reason.find("calm window: none within ");
        if (at != std::string::npos) {
          ended_s = l.stamp_s - t0;
          waited_s = std::stod(l.reason.substr(at + 25));
        }
      }
    }
    EXPECT_NEAR(ended_s, cs.expected_s, 0.1) << predictable << " " << cs.max_wait_confident_s;
    EXPECT_DOUBLE_EQ(waited_s, cs.expected_s) << predictable << " " << cs.max_wait_confident_s;
  }
}

// The wait for the calm window (max_wait_s) starts anew with each entry into landing: a re-entry
// from compensation (misaligned in landing) waits max_wait_s from the re-entry.
TEST(StateMachineLanding, EachEntryIntoLandingWaitsAnew) {
  LandingConfig c;
  c.calm_window.max_wait_s = 3.0;
  Rig r(c);
  toCalmWindowLanding(r);
  r.range(r.cfg.landing.landing_height_m - 0.05, 0.0);
  for (double k = 0; k < 1.0; k += kDt) r.step();
  r.seeWithError(Vector2d(0.5, 0.0));  // a gust: misaligned, back to compensation
  ASSERT_TRUE(r.runUntilState(LandingState::kCompensation, 0.5));
  for (double k = 0; k < 0.5; k += kDt) r.step();
  r.see(r.in.vehicle.position_w.head<2>());
  ASSERT_TRUE(r.runUntilState(LandingState::kLanding, 1.0));
  const double reentry_s = r.t;
  double ended_s = -1.0;
  ASSERT_TRUE(r.runUntil(
      [&] {
        for (const auto& l : r.record()) {
          if (l.reason.find("calm window: none within") != std::string::npos) ended_s = l.stamp_s;
        }
        return ended_s >= 0.0;
      },
      c.calm_window.max_wait_s + 2.0));
  EXPECT_NEAR(ended_s - reentry_s, c.calm_window.max_wait_s, 0.05);
}
