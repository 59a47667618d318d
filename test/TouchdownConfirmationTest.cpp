// The landing state machine's touchdown confirmation (landing.touchdown_confirmation:
// multi_sensor): range glitches vetoed, contact confirmed, spikes before a lift-off, the press.
#include <gtest/gtest.h>

#include "StateMachineRig.h"

// --- touchdown confirmation (landing.touchdown_confirmation: multi_sensor)
// ------------------------

namespace {
deckland::TouchdownEvidence airEvidence() {
  deckland::TouchdownEvidence e;
  e.imu_ok = e.thrust_ok = true;
  e.peak_spike_mps2 = 0.5;
  e.thrust_ratio = 1.0;
  return e;
}
deckland::TouchdownEvidence deckEvidence() {
  deckland::TouchdownEvidence e = airEvidence();
  e.spike = e.thrust_low = true;
  e.peak_spike_mps2 = 30.0;
  e.thrust_ratio = 0.6;
  return e;
}
LandingConfig multiSensor() {
  LandingConfig c;
  c.landing.touchdown_confirmation = deckland::TouchdownConfirmation::kMultiSensor;
  return c;
}
}  // namespace

TEST(StateMachineTouchdown, RangeGlitchNearTheDeckCutsWithRangeOnlyAndIsVetoedWithMultiSensor) {
  // range: the paper's cut on the range alone: a 0.03 m glitch at 0.3 m cuts the motors in the air.
  Rig paper;
  toLanding(paper);
  paper.in.touchdown = airEvidence();
  paper.range(0.03, -0.2);
  paper.step();
  EXPECT_TRUE(paper.out.setpoint.motor_cut);
  // multi_sensor: the same glitch, the accelerometer and the thrust say the vehicle flies.
  Rig r(multiSensor());
  toLanding(r);
  r.in.touchdown = airEvidence();
  r.range(0.03, -0.2);
  const double z0 = r.in.vehicle.position_w.z();
  const double t0 = r.t;
  bool aborted = false;
  double lowest_sp = z0;
  while (r.t - t0 < r.cfg.touchdown.confirm_timeout_s + 0.5) {
    r.step();
    ASSERT_FALSE(r.out.setpoint.motor_cut);
    ASSERT_FALSE(r.out.landed);
    if (r.state() != LandingState::kLanding) {
      aborted = true;
      break;
    }
    lowest_sp = std::min(lowest_sp, r.out.setpoint.position_w.z());
  }
  ASSERT_TRUE(aborted);
  EXPECT_GE(r.t - t0, r.cfg.touchdown.confirm_timeout_s);  // waited for the contact...
  EXPECT_LT(lowest_sp, z0);                                // ...going on down gently meanwhile
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.sm->aborts(), 1);
  EXPECT_NE(r.last().reason.find("touchdown vetoed"), std::string::npos) << r.last().reason;
  EXPECT_NE(r.last().reason.find("no accelerometer spike"), std::string::npos) << r.last().reason;
  for (int k = 0; k < 20; ++k) {
    r.step();
    EXPECT_FALSE(r.out.setpoint.motor_cut);
  }
}

TEST(StateMachineTouchdown, AutoCutsOnTheRangeWithoutTheSourcesAndWaitsForContactOnceWired) {
  // auto (the default): no accelerometer or thrust ever received, the paper's cut on the range.
  Rig unwired;
  ASSERT_EQ(unwired.cfg.landing.touchdown_confirmation, deckland::TouchdownConfirmation::kAuto);
  toLanding(unwired);
  unwired.in.touchdown = deckland::TouchdownEvidence{};
  unwired.range(0.06, -0.15);
  unwired.step();
  EXPECT_TRUE(unwired.out.setpoint.motor_cut);
  // Both sources wired in: the same reading waits for the contact, then cuts.
  Rig r;
  toLanding(r);
  r.in.touchdown = airEvidence();
  r.in.touchdown.wired = true;
  r.range(0.06, -0.15);
  r.step();
  EXPECT_FALSE(r.out.setpoint.motor_cut);
  EXPECT_EQ(r.state(), LandingState::kLanding);
  r.in.touchdown = deckEvidence();
  r.in.touchdown.wired = true;
  r.step();
  EXPECT_TRUE(r.out.setpoint.motor_cut);
  EXPECT_NE(r.out.reason.find("contact confirmed"), std::string::npos) << r.out.reason;
  // Wired, then the accelerometer goes stale: no silent fallback to the range, the cut is vetoed.
  Rig stale;
  toLanding(stale);
  stale.in.touchdown = deckland::TouchdownEvidence{};
  stale.in.touchdown.wired = true;
  stale.in.touchdown.thrust_ok = true;
  stale.range(0.06, -0.15);
  const double t0 = stale.t;
  while (stale.state() == LandingState::kLanding &&
         stale.t - t0 < stale.cfg.touchdown.confirm_timeout_s + 0.5) {
    stale.step();
    ASSERT_FALSE(stale.out.setpoint.motor_cut);
  }
  EXPECT_EQ(stale.state(), LandingState::kHolding);
}

TEST(StateMachineTouchdown, ShortGlitchOnlyDelaysAndConfirmedContactCuts) {
  Rig r(multiSensor());
  toLanding(r);
  r.in.touchdown = airEvidence();
  r.range(0.03, -0.2);  // a glitch shorter than the timeout
  for (int k = 0; k < 10; ++k) {
    r.step();
    ASSERT_FALSE(r.out.setpoint.motor_cut);
  }
  r.range(0.25, -0.15);  // the range recovers: the descent goes on
  for (int k = 0; k < 10; ++k) {
    r.step();
    ASSERT_EQ(r.state(), LandingState::kLanding);
  }
  r.range(0.06, -0.15);  // below the cut height, no contact yet
  r.step();
  EXPECT_FALSE(r.out.setpoint.motor_cut);
  EXPECT_EQ(r.state(), LandingState::kLanding);
  r.in.touchdown = deckEvidence();  // the feet touch: spike, the thrust falls
  r.step();
  EXPECT_TRUE(r.out.setpoint.motor_cut);
  EXPECT_TRUE(r.out.landed);
  EXPECT_EQ(r.sm->aborts(), 0);
  EXPECT_NE(r.out.reason.find("contact confirmed"), std::string::npos) << r.out.reason;
}

TEST(StateMachineTouchdown, ContactWithTheRangeAtTheSonarsHeightOnTheDeckCuts) {
  // The feet on the deck, the sonar reads about its own height above them (0.11 m, over the
  // 0.10 m cut height): spike, thrust fall and a range under range_agree_m agree: the cut.
  Rig r(multiSensor());
  toLanding(r);
  r.in.touchdown = deckEvidence();
  r.range(0.11, -0.05);
  r.step();
  EXPECT_TRUE(r.out.setpoint.motor_cut);
  EXPECT_NE(r.out.reason.find("contact confirmed"), std::string::npos) << r.out.reason;
  // The same without the contact evidence: no cut, the descent goes on.
  Rig air(multiSensor());
  toLanding(air);
  air.in.touchdown = airEvidence();
  air.range(0.11, -0.05);
  air.step();
  EXPECT_FALSE(air.out.setpoint.motor_cut);
  EXPECT_EQ(air.state(), LandingState::kLanding);
}

TEST(StateMachineTouchdown, ContactWithoutTheRangeAgreeingIsVetoed) {
  Rig r(multiSensor());
  toLanding(r);
  r.in.touchdown = deckEvidence();  // e.g. the gear hits an obstacle 0.3 m above the deck
  r.range(0.3, -0.2);
  r.step();
  EXPECT_FALSE(r.out.setpoint.motor_cut);
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_NE(r.last().reason.find("range says 0.3 m"), std::string::npos) << r.last().reason;
  EXPECT_NE(r.last().reason.find("accelerometer spike"), std::string::npos) << r.last().reason;
}

TEST(StateMachineTouchdown, ASpikeFromBeforeALiftOffNeitherVetoesNorConfirms) {
  // The feet bump the deck (a spike; the cut not taken), the quad climbs off it: the range sees
  // the lift-off. Stopping the climb lowers the thrust while the old spike is still held
  // (spike_hold_s): that must not veto the descent that follows (faults.yaml seed 5)...
  Rig r(multiSensor());
  toLanding(r);
  r.in.touchdown = airEvidence();
  r.range(0.2, -0.1);  // at most range_agree_m: low
  r.step();
  r.in.touchdown.spike = true;  // the bump, thrust still at hover: no contact
  r.in.touchdown.peak_spike_mps2 = 17.0;
  r.in.touchdown.last_spike_s = r.t + kDt;
  r.step();
  ASSERT_EQ(r.state(), LandingState::kLanding);
  r.range(0.4, 0.3);  // lifted off
  r.in.touchdown.thrust_low = true;
  r.in.touchdown.thrust_ratio = 0.8;
  for (int k = 0; k < 10; ++k) {
    r.step();
    ASSERT_EQ(r.state(), LandingState::kLanding) << r.last().reason;
  }
  EXPECT_EQ(r.sm->aborts(), 0);
  // ...nor confirm a touchdown: below the cut height, only a new spike cuts.
  r.range(0.06, -0.15);
  r.step();
  EXPECT_FALSE(r.out.setpoint.motor_cut);
  EXPECT_EQ(r.state(), LandingState::kLanding);
  r.in.touchdown.last_spike_s = r.t + kDt;
  r.step();
  EXPECT_TRUE(r.out.setpoint.motor_cut);
  EXPECT_NE(r.out.reason.find("contact confirmed"), std::string::npos) << r.out.reason;
  // A spike after the lift-off with the range high still disagrees: the veto.
  Rig v(multiSensor());
  toLanding(v);
  v.in.touchdown = airEvidence();
  v.range(0.2, -0.1);
  v.step();
  v.range(0.4, 0.3);
  v.step();
  v.in.touchdown = deckEvidence();
  v.in.touchdown.last_spike_s = v.t + kDt;
  v.step();
  EXPECT_EQ(v.state(), LandingState::kHolding);
  EXPECT_NE(v.last().reason.find("touchdown vetoed"), std::string::npos) << v.last().reason;
}

TEST(StateMachineTouchdown, MultiSensorStillNeedsEveryLandingCondition) {
  Rig r(multiSensor());
  toLanding(r);
  r.in.touchdown = deckEvidence();
  r.range(0.05, -0.2);
  r.in.pad.deck_roll_rad = r.cfg.landing.max_deck_roll_rad + 0.01;  // deck not level
  r.step();
  EXPECT_FALSE(r.out.setpoint.motor_cut);
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_NE(r.last().reason.find("deck not level"), std::string::npos) << r.last().reason;
}

TEST(StateMachineTouchdown, MissingAccelerometerAndThrustNeverCut) {
  Rig r(multiSensor());
  toLanding(r);
  r.in.touchdown = deckland::TouchdownEvidence{};  // unavailable
  r.range(0.05, -0.1);
  bool aborted = false;
  for (int k = 0; k < 200 && !aborted; ++k) {
    r.step();
    ASSERT_FALSE(r.out.setpoint.motor_cut);
    aborted = r.state() != LandingState::kLanding;
  }
  ASSERT_TRUE(aborted);
  EXPECT_NE(r.last().reason.find("accelerometer missing or stale"), std::string::npos)
      << r.last().reason;
}

// touchdown.press_speed_mps: a soft touchdown (a spike, the thrust still near hover, the sonar
// reading its height above the feet, over the cut height) is pressed down at that speed relative
// to the deck until the thrust confirms the contact; the veto still comes without it. No press
// above press_max_height_m, nor while the calm window's wait has not begun its final approach
// (faults.yaml seed 5 with the low wait: the pad aged past landing_pad_timeout_s first).
TEST(StateMachineTouchdown, PressSpeedPressesASoftTouchdownUntilTheThrustConfirmsIt) {
  auto soft = [](double stamp_s) {
    deckland::TouchdownEvidence e = airEvidence();
    e.spike = true;
    e.peak_spike_mps2 = 9.7;
    e.last_spike_s = stamp_s;
    e.thrust_ratio = 0.95;  // not low: the weight not yet on the deck
    return e;
  };
  // The lowest vertical command over 0.5 s on the deck after the spike, at a range of range_m.
  auto lowestCommand = [&](double press_mps, double range_m, bool calm_window) {
    LandingConfig c = multiSensor();
    c.touchdown.press_speed_mps = press_mps;
    c.landing.max_touchdown_speed_mps = 1.0;  // the press at most this fast (0.8 below)
    Rig r(c);
    if (calm_window) {
      toCalmWindowLanding(r);
    } else {
      toLanding(r);
    }
    r.range(range_m, 0.0);
    r.in.touchdown = soft(r.t + kDt);
    double lowest = 1e9;
    for (double t0 = r.t; r.t - t0 < 0.5;) {
      r.step();
      EXPECT_EQ(r.state(), LandingState::kLanding) << r.last().reason;
      EXPECT_FALSE(r.out.setpoint.motor_cut);
      lowest = std::min(lowest, r.out.setpoint.velocity_ff_w.z());
    }
    return lowest;
  };
  const double off = lowestCommand(0.0, 0.11, false);
  EXPECT_GT(off, -0.5);                                      // eq. (5) so near the cut
  EXPECT_NEAR(lowestCommand(0.8, 0.11, false), -0.8, 0.02);  // pressed (no deck motion fed forward)
  EXPECT_NEAR(lowestCommand(0.8, 0.2, false), lowestCommand(0.0, 0.2, false), 1e-9);  // too high
  EXPECT_NEAR(lowestCommand(0.8, 0.11, true), lowestCommand(0.0, 0.11, true), 1e-9);  // waiting
  EXPECT_THROW(
      {
        LandingConfig bad = multiSensor();
        bad.touchdown.press_speed_mps = -0.1;
        bad.validate();
      },
      deckland::InputError);
  EXPECT_THROW(
      {
        LandingConfig bad = multiSensor();
        bad.touchdown.press_max_height_m = 0.0;
        bad.validate();
      },
      deckland::InputError);

  // Pressed, the thrust falls: the cut, contact confirmed.
  LandingConfig c = multiSensor();
  c.touchdown.press_speed_mps = 0.6;
  Rig r(c);
  toLanding(r);
  r.range(0.11, 0.0);
  r.in.touchdown = soft(r.t + kDt);
  for (int k = 0; k < 5; ++k) r.step();
  ASSERT_FALSE(r.out.setpoint.motor_cut);
  r.in.touchdown.thrust_low = true;
  r.in.touchdown.thrust_ratio = 0.8;
  r.step();
  EXPECT_TRUE(r.out.setpoint.motor_cut);
  EXPECT_NE(r.out.reason.find("contact confirmed"), std::string::npos) << r.out.reason;
  // Pressed, the thrust never falls: vetoed after confirm_timeout_s, no cut.
  Rig v(c);
  toLanding(v);
  v.range(0.11, 0.0);
  v.in.touchdown = soft(v.t + kDt);
  const double t0 = v.t;
  while (v.state() == LandingState::kLanding && v.t - t0 < c.touchdown.confirm_timeout_s + 0.5) {
    v.step();
    ASSERT_FALSE(v.out.setpoint.motor_cut);
  }
  EXPECT_GE(v.t - t0, c.touchdown.confirm_timeout_s);
  EXPECT_EQ(v.state(), LandingState::kHolding);
  EXPECT_NE(v.last().reason.find("touchdown vetoed"), std::string::npos) << v.last().reason;
}
