// The landing state machine: names, predicates, every transition through the machine (both ways
// where there are two), the range hold, the parameters of the transitions.
#include <gtest/gtest.h>

#include "StateMachineRig.h"

// --- names
// ----------------------------------------------------------------------------------------

TEST(StateMachineNames, LowerCaseAndRoundTrip) {
  const char* expected[] = {"initialization", "inspection",   "holding", "descending",
                            "ascending",      "compensation", "landing"};
  ASSERT_EQ(deckland::allLandingStates().size(), 7u);
  for (std::size_t i = 0; i < 7; ++i) {
    const LandingState s = deckland::allLandingStates()[i];
    EXPECT_STREQ(deckland::toString(s), expected[i]);
    EXPECT_EQ(deckland::landingStateFromString(expected[i]), s);
  }
  EXPECT_FALSE(deckland::landingStateFromString("Holding").has_value());
  EXPECT_FALSE(deckland::landingStateFromString("").has_value());
}

// --- predicates
// -----------------------------------------------------------------------------------

TEST(StateMachinePredicates, AlignmentHasHysteresis) {
  const StateMachineParams p;
  EXPECT_TRUE(tr::aligned(seenAt(p.align_enter_m - 0.01, 2), p));
  EXPECT_FALSE(tr::aligned(seenAt(p.align_enter_m + 0.01, 2), p));
  EXPECT_FALSE(tr::misaligned(seenAt(p.align_exit_m - 0.01, 2), p));  // between: neither
  EXPECT_TRUE(tr::misaligned(seenAt(p.align_exit_m + 0.01, 2), p));
  Situation lost = seenAt(0.0, 2);
  lost.pad_seen = false;
  EXPECT_FALSE(tr::aligned(lost, p));
  EXPECT_FALSE(tr::misaligned(lost, p));
  EXPECT_TRUE(tr::padLost(lost, p));
  EXPECT_FALSE(tr::padSeen(lost, p));
}

TEST(StateMachinePredicates, Altitudes) {
  const StateMachineParams p;
  const double lo = p.min_tracking_altitude_m, tol = p.altitude_tolerance_m;
  EXPECT_TRUE(tr::aboveMinTrackingAltitude(seenAt(0, lo + tol + 0.01), p));
  EXPECT_TRUE(tr::atMinTrackingAltitude(seenAt(0, lo + tol - 0.01), p));
  EXPECT_TRUE(tr::atMaxTrackingAltitude(seenAt(0, p.max_tracking_altitude_m - tol + 0.01), p));
  EXPECT_FALSE(tr::atMaxTrackingAltitude(seenAt(0, p.max_tracking_altitude_m - tol - 0.01), p));
  EXPECT_TRUE(tr::holdingToDescending(seenAt(0.05, 3.0), p));
  Situation climbing = seenAt(0.05, 1.2);
  climbing.hold_altitude_m = lo + p.abort_backoff_m;  // backing off after an abort
  EXPECT_FALSE(tr::atHoldAltitude(climbing, p));
  EXPECT_FALSE(tr::holdingToDescending(climbing, p));
  climbing.altitude_m = climbing.hold_altitude_m;
  EXPECT_TRUE(tr::holdingToDescending(climbing, p));
  EXPECT_FALSE(tr::holdingToDescending(seenAt(0.05, lo), p));
  EXPECT_FALSE(tr::holdingToDescending(seenAt(0.2, 3.0), p));
  EXPECT_TRUE(tr::holdingToCompensation(seenAt(0.05, lo), p));
  Situation backing_off = seenAt(0.05, lo);
  backing_off.hold_altitude_m = lo + p.abort_backoff_m;  // after an abort: climb first
  EXPECT_FALSE(tr::holdingToCompensation(backing_off, p));
  Situation no_range = seenAt(0.05, lo);
  no_range.range_ok = false;
  EXPECT_FALSE(tr::holdingToCompensation(no_range, p));
  EXPECT_FALSE(tr::rangeUsable(no_range, p));
}

TEST(StateMachinePredicates, InitialPointAndAscendTimeout) {
  const StateMachineParams p;
  Situation s = seenAt(0, p.max_tracking_altitude_m);
  s.distance_to_target_m = p.position_tolerance_m - 0.01;
  EXPECT_TRUE(tr::reachedInitialPoint(s, p));
  s.distance_to_target_m = p.position_tolerance_m + 0.01;
  EXPECT_FALSE(tr::reachedInitialPoint(s, p));
  s.distance_to_target_m = 0;
  s.altitude_m = 2.0;
  EXPECT_FALSE(tr::reachedInitialPoint(s, p));
  s.pad_seen = false;
  s.time_in_state_s = p.ascend_timeout_s - 0.01;
  EXPECT_FALSE(tr::ascendTimedOut(s, p));
  s.time_in_state_s = p.ascend_timeout_s;
  EXPECT_TRUE(tr::ascendTimedOut(s, p));
}

TEST(StateMachinePredicates, LandingAndTouchdown) {
  const StateMachineParams p;
  Situation s = seenAt(0.05, 0.3);
  s.rel_height_m = p.landing_height_m - 0.01;
  EXPECT_TRUE(tr::closeToDeck(s, p));
  EXPECT_TRUE(tr::deckLevel(s, p));
  EXPECT_TRUE(tr::compensationToLanding(s, p));
  s.deck_roll_rad = p.max_deck_roll_rad + 0.01;
  EXPECT_FALSE(tr::deckLevel(s, p));
  EXPECT_FALSE(tr::compensationToLanding(s, p));
  s.deck_roll_rad = 0;
  s.deck_pitch_rad = -p.max_deck_pitch_rad - 0.01;
  EXPECT_FALSE(tr::compensationToLanding(s, p));
  s.deck_pitch_rad = std::nan("");  // unknown tilt is never level
  EXPECT_FALSE(tr::deckLevel(s, p));
  s.deck_pitch_rad = 0;
  s.rel_height_m = p.landing_height_m + 0.01;
  EXPECT_FALSE(tr::compensationToLanding(s, p));

  s.rel_height_m = p.cut_height_m - 0.01;
  s.rel_velocity_mps = -0.2;
  EXPECT_TRUE(tr::touchdownCheck(s, p).all());
  EXPECT_EQ(tr::touchdownCheck(s, p).failed(), "");
  s.rel_velocity_mps = -p.max_touchdown_speed_mps - 0.01;
  EXPECT_FALSE(tr::touchdownCheck(s, p).all());
  EXPECT_EQ(tr::touchdownCheck(s, p).failed(), "too fast");
  // The last observation counts while recent, even when no longer seen, and older than the
  // final descent takes it (touchdown_pad_age_s): on the deck, the cut is the safe end ...
  s.rel_velocity_mps = -0.2;
  s.pad_seen = false;
  s.pad_age_s = p.touchdown_pad_age_s;
  EXPECT_TRUE(tr::padFreshForTouchdown(s, p));
  s.pad_age_s = p.touchdown_pad_age_s + 0.1;
  EXPECT_FALSE(tr::padFreshForTouchdown(s, p));
  EXPECT_TRUE(tr::touchdownCheck(s, p).all());
  // ... but not once it is older than landing_pad_timeout_s: the refusal names the pad's age,
  // not the alignment and the tilt, which cannot be judged on a lost pad.
  s.pad_recent = false;
  s.pad_age_s = p.landing_pad_timeout_s + 0.4;
  EXPECT_FALSE(tr::touchdownCheck(s, p).all());
  EXPECT_EQ(tr::touchdownCheck(s, p).failed(), "pad unseen for 2.9 s");
  s.rel_velocity_mps = -p.max_touchdown_speed_mps - 0.01;
  EXPECT_EQ(tr::touchdownCheck(s, p).failed(), "pad unseen for 2.9 s, too fast");
  s.pad_age_s = std::nan("");  // never seen
  EXPECT_EQ(tr::touchdownCheck(s, p).failed(), "pad unseen, too fast");
  // Recent again, off the pad and on a tilted deck: both named.
  s.pad_recent = true;
  s.pad_age_s = 0.0;
  s.rel_velocity_mps = -0.2;
  s.horizontal_error_m = Eigen::Vector2d(p.touchdown_align_m + 0.01, 0.0);
  s.deck_roll_rad = p.max_deck_roll_rad + 0.01;
  EXPECT_EQ(tr::touchdownCheck(s, p).failed(), "not aligned, deck not level");
}

TEST(StateMachineTransitions, LandingGoesOnOnTheLastObservationWhenTheCameraIsTooClose) {
  Rig r;
  toLanding(r);
  // The camera stops seeing the pad (too close); within landing_pad_timeout_s the descent goes
  // on, and the cut comes when the range says so, aligned by the last observation.
  r.blind();
  const double seen_at = r.in.pad.stamp_s;
  r.range(0.2, -0.2);
  while (r.t + kDt < seen_at + r.cfg.landing.pad_timeout_s + 0.2) r.step();
  EXPECT_EQ(r.state(), LandingState::kLanding);  // past pad_timeout_s, still landing
  r.range(0.08, -0.2);
  r.step();
  EXPECT_TRUE(r.out.setpoint.motor_cut) << r.last().reason;
}

// Lost in landing: with reacquire_climb, back to compensation after touchdown_pad_age_s, whose
// own timeout aborts; without it, landing waits until landing_pad_timeout_s aborts.
TEST(StateMachineTransitions, LandingAbortsWhenThePadStaysLostTooLong) {
  for (const bool climb : {false, true}) {
    SCOPED_TRACE(climb ? "reacquire_climb" : "wait");
    LandingConfig c;
    c.landing.reacquire_climb = climb;
    Rig r(c);
    toLanding(r);
    r.follow = false;
    r.blind();
    const double seen_at = r.in.pad.stamp_s;
    r.range(0.25, -0.1);
    const double landing_until =
        seen_at + (climb ? c.landing.touchdown_pad_age_s : c.landing.landing_pad_timeout_s);
    while (r.t + kDt <= landing_until) {
      r.step();
      ASSERT_EQ(r.state(), LandingState::kLanding) << "at " << r.t - seen_at << " s blind";
    }
    if (climb) {
      r.step();
      r.step();
      EXPECT_EQ(r.state(), LandingState::kCompensation);
      while (r.t + kDt <= seen_at + c.landing.compensation_pad_timeout_s) r.step();
    }
    r.step();
    r.step();
    EXPECT_EQ(r.state(), LandingState::kAscending);
    EXPECT_NE(r.last().reason.find(climb ? "pad lost in compensation" : "pad lost in landing"),
              std::string::npos)
        << r.last().reason;
    EXPECT_FALSE(r.out.setpoint.motor_cut);
    EXPECT_EQ(r.sm->aborts(), 1);
  }
}

// --- transitions, through the machine
// -------------------------------------------------------------

TEST(StateMachineTransitions, InitializationClimbsThenInspectsWhenPadUnseen) {
  Rig r;
  r.start(Vector3d(-3.0, 2.0, 1.0));
  // Climbing and flying to the approximate pad: stays in initialization until there.
  r.step();
  EXPECT_EQ(r.state(), LandingState::kInitialization);
  EXPECT_GT(r.out.setpoint.position_w.z(), 1.0);
  ASSERT_TRUE(r.runUntilState(LandingState::kInspection, 30.0));
  EXPECT_EQ(r.last().from, LandingState::kInitialization);
  EXPECT_NEAR(r.altitude(), r.cfg.landing.max_tracking_altitude_m,
              r.cfg.landing.altitude_tolerance_m);
  EXPECT_LE(r.sm->situation().distance_to_target_m, r.cfg.landing.position_tolerance_m);
}

TEST(StateMachineTransitions, InitializationCatchesUpWithAVesselAsFastAsTheTransitSpeed) {
  // The announced pad moves at transit_speed_mps, updated at 5 Hz (the vessel's GPS), starting
  // 10 m ahead: the setpoint is carried along with its estimated velocity and closes the distance.
  Rig r;
  const double v = r.cfg.landing.transit_speed_mps;
  r.start(Vector3d(-10.0, 0.0, 1.0));
  Vector2d pad = Vector2d::Zero();
  int k = 0;
  const bool reached = r.runUntil(
      [&] {
        if (++k % 10 == 0) r.sm->setApproximatePad(pad = Vector2d(v * r.t, 0.0));  // 5 Hz at kDt
        return r.state() == LandingState::kInspection;
      },
      40.0);
  ASSERT_TRUE(reached) << "still " << (pad - r.in.vehicle.position_w.head<2>()).norm()
                       << " m behind";
  EXPECT_LE(r.sm->situation().distance_to_target_m, r.cfg.landing.position_tolerance_m);
  EXPECT_LT(r.t, 25.0);  // 10 m closed at about transit_speed_mps, after the climb
}

TEST(StateMachineTransitions, InitializationToHoldingWhenPadSeen) {
  Rig r;
  r.start(Vector3d(-3.0, 2.0, 1.0));
  r.step();
  r.see(Vector2d(-2.5, 2.0));
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.record()[1].from, LandingState::kInitialization);
  EXPECT_EQ(r.record()[1].reason, "pad seen");
}

TEST(StateMachineTransitions, InspectionCirclesAtFixedHeightUntilSeen) {
  Rig r;
  toInspection(r);
  double prev_r = 0;
  for (int k = 0; k < 1500; ++k) {
    r.step();
    ASSERT_EQ(r.state(), LandingState::kInspection);
    EXPECT_NEAR(r.out.setpoint.position_w.z(), kDeckZ + r.cfg.landing.max_tracking_altitude_m,
                1e-9);
    const double radius = r.out.setpoint.position_w.head<2>().norm();
    EXPECT_GE(radius, prev_r - 1e-9);  // circles of growing radius around the approximate pad
    prev_r = radius;
  }
  EXPECT_GT(prev_r, r.cfg.inspection.start_radius_m + r.cfg.inspection.radius_step_m);
  r.see(Vector2d(3.0, 1.0));
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().from, LandingState::kInspection);
}

TEST(StateMachineTransitions, HoldingToDescendingAndBack) {
  Rig r;
  toHolding(r, 3.0);
  // Misaligned (0.5 m): holding tracks, does not descend.
  for (int k = 0; k < 5; ++k) {
    r.seeWithError(Vector2d(0.5, 0.0));
    r.step();
    EXPECT_EQ(r.state(), LandingState::kHolding);
  }
  r.seeWithError(Vector2d(0.05, 0.0));
  r.step();
  EXPECT_EQ(r.state(), LandingState::kDescending);
  EXPECT_EQ(r.last().reason, "aligned above the minimum tracking altitude");
  // Descending moves the altitude waypoint down while tracking...
  const double z0 = r.in.vehicle.position_w.z();
  for (int k = 0; k < 10; ++k) {
    r.seeWithError(Vector2d(0.05, 0.0));
    r.step();
  }
  EXPECT_LT(r.in.vehicle.position_w.z(), z0);
  // ...and misaligned goes back to holding.
  r.seeWithError(Vector2d(0.0, r.cfg.landing.align_exit_m + 0.05));
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().from, LandingState::kDescending);
  EXPECT_NE(r.last().reason.find("misaligned"), std::string::npos);
  EXPECT_EQ(r.sm->aborts(), 0);  // not an abort: the landing attempt had not started
}

TEST(StateMachineTransitions, DescendingEndsInHoldingAtMinimumAltitude) {
  Rig r;
  toDescending(r);
  ASSERT_TRUE(r.runUntilState(LandingState::kHolding, 20.0));
  EXPECT_EQ(r.last().reason, "reached the minimum tracking altitude");
  EXPECT_NEAR(r.altitude(), r.cfg.landing.min_tracking_altitude_m,
              r.cfg.landing.altitude_tolerance_m + 1e-9);
  // Without a usable range it holds there, tracking.
  for (int k = 0; k < 100; ++k) r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_NEAR(r.altitude(), r.cfg.landing.min_tracking_altitude_m, 1e-6);
}

TEST(StateMachineTransitions, DescendingToAscendingWhenLost) {
  Rig r;
  toDescending(r);
  r.blind();
  ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kDescending; }, 2.0));
  EXPECT_EQ(r.state(), LandingState::kAscending);
  EXPECT_EQ(r.last().reason, "pad lost");
  EXPECT_GT(r.sm->situation().pad_age_s, r.cfg.landing.pad_timeout_s);
}

TEST(StateMachineTransitions, HoldingToAscendingAndBack) {
  Rig r;
  toAscending(r);
  EXPECT_EQ(r.last().from, LandingState::kHolding);
  const double z0 = r.in.vehicle.position_w.z();
  for (int k = 0; k < 50; ++k) r.step();
  EXPECT_GT(r.in.vehicle.position_w.z(), z0);  // back up towards the maximum tracking altitude
  r.seeWithError(Vector2d(0.4, 0.0));
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().reason, "pad seen again");
}

TEST(StateMachineTransitions, AscendingToInspectionAfterTimeout) {
  Rig r;
  toAscending(r);
  const double entered = r.last().stamp_s;
  ASSERT_TRUE(r.runUntilState(LandingState::kInspection, 30.0));
  EXPECT_NEAR(r.last().stamp_s - entered, r.cfg.landing.ascend_timeout_s, 2 * kDt);
  EXPECT_EQ(r.last().from, LandingState::kAscending);
}

TEST(StateMachineTransitions, HoldingToCompensationAndBack) {
  LandingConfig c;
  c.landing.misalign_timeout_s =
      0.0;  // the paper's immediate abort (MisalignmentWithinItsTimeout...)
  Rig r(c);
  toHolding(r, r.cfg.landing.min_tracking_altitude_m);
  r.seeWithError(Vector2d(0.02, 0.0));
  // Aligned at the minimum altitude but no range: holding.
  for (int k = 0; k < 10; ++k) r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  r.range(1.0);
  r.step();
  EXPECT_EQ(r.state(), LandingState::kCompensation);
  EXPECT_EQ(r.last().reason, "aligned at the minimum tracking altitude with a usable range");
  // Misaligned in compensation: back up to holding, an abort.
  r.seeWithError(Vector2d(r.cfg.landing.align_exit_m + 0.1, 0.0));
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().from, LandingState::kCompensation);
  EXPECT_EQ(r.sm->aborts(), 1);
  EXPECT_EQ(r.last().reason.rfind("abort 1: misaligned in compensation", 0), 0u);
  // The hold altitude is above the minimum by the back-off: it climbs (the pad kept between
  // aligned and misaligned, so that it holds).
  const double z0 = r.in.vehicle.position_w.z();
  for (int k = 0; k < 200; ++k) {
    r.seeWithError(Vector2d(0.5 * (r.cfg.landing.align_enter_m + r.cfg.landing.align_exit_m), 0));
    r.step();
    ASSERT_EQ(r.state(), LandingState::kHolding);
  }
  EXPECT_NEAR(r.altitude(), r.cfg.landing.min_tracking_altitude_m + r.cfg.landing.abort_backoff_m,
              1e-6);
  EXPECT_GT(r.in.vehicle.position_w.z(), z0);
}

TEST(StateMachineTransitions, CompensationToAscendingWhenLost) {
  // The paper's immediate abort: compensation_pad_timeout_s = pad_timeout_s (and so no
  // reacquire_climb).
  LandingConfig c;
  c.landing.compensation_pad_timeout_s = c.landing.pad_timeout_s;
  c.landing.reacquire_climb = false;
  Rig r(c);
  toCompensation(r);
  r.blind();
  ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kCompensation; }, 2.0));
  EXPECT_EQ(r.state(), LandingState::kAscending);
  EXPECT_EQ(r.sm->aborts(), 1);
  EXPECT_EQ(r.last().reason, "abort 1: pad lost in compensation");
  EXPECT_NEAR(r.t - r.in.pad.stamp_s, c.landing.pad_timeout_s, 2 * kDt);
}

TEST(StateMachineTransitions, CompensationRidesOutAShortOcclusionHoldingItsHeight) {
  LandingConfig c;
  c.landing.compensation_pad_timeout_s = 2.0;
  c.landing.reacquire_climb = false;  // holding the height (the climb: the test below)
  Rig r(c);
  const double grace = r.cfg.landing.compensation_pad_timeout_s;
  ASSERT_GT(grace, r.cfg.landing.pad_timeout_s);
  toCompensation(r);
  r.follow = false;
  r.range(0.8, 0.0);
  r.blind();
  // Blind for less than the grace: still compensating, no abort, and not descending (eq. (5)
  // with a zero desired relative velocity above landing_height_m: the vertical command holds).
  for (double s = 0; s < grace - 0.2; s += kDt) {
    r.step();
    ASSERT_EQ(r.state(), LandingState::kCompensation) << "at " << s << " s blind";
    // (after the command's rate limit has taken the descent back: max_accel_mps2)
    if (s > 1.0) EXPECT_GE(r.out.setpoint.velocity_ff_w.z(), -1e-9) << "at " << s << " s blind";
  }
  EXPECT_EQ(r.sm->aborts(), 0);
  // Seen again: compensation goes on and descends again.
  r.seeWithError(Vector2d(0.02, 0.0));
  for (int k = 0; k < 20; ++k) r.step();
  EXPECT_EQ(r.state(), LandingState::kCompensation);
  EXPECT_LT(r.out.setpoint.velocity_ff_w.z(), 0.0);
  // Blind for longer than the grace: the abort, to ascending.
  r.blind();
  ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kCompensation; }, grace + 1.0));
  EXPECT_EQ(r.state(), LandingState::kAscending);
  EXPECT_EQ(r.sm->aborts(), 1);
  EXPECT_EQ(r.last().reason.rfind("abort 1: pad lost in compensation for over", 0), 0u);
  EXPECT_NEAR(r.t - r.in.pad.stamp_s, grace, 2 * kDt);
}

TEST(StateMachineParams, CompensationPadTimeoutIsCheckedAgainstTheOtherTimeouts) {
  LandingConfig c;
  c.landing.compensation_pad_timeout_s = c.landing.pad_timeout_s - 0.1;
  EXPECT_THROW(c.validate(), deckland::InputError);
  c.landing.compensation_pad_timeout_s = c.landing.landing_pad_timeout_s + 0.1;
  EXPECT_THROW(c.validate(), deckland::InputError);
  try {
    deckland::parseLandingConfig("landing:\n  compensation_pad_timeout_s: 9\n", "landing.yaml");
    ADD_FAILURE() << "9 s accepted";
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(e.field(), "landing.compensation_pad_timeout_s");
  }
}

TEST(StateMachineTransitions, CompensationDescendsWithEq5AndLands) {
  Rig r;
  toCompensation(r);
  r.follow = false;
  r.range(0.8, -0.2);
  const double v_eq5 = deckland::verticalVelocity(r.cfg.vertical, 0.8, -0.2).velocity_mps;
  // v*_z moves from the vehicle's own vertical speed at most max_accel_mps2 to eq. (5)'s value,
  // and eq. (6) integrates it into the setpoint.
  const double dv = r.cfg.vertical.max_accel_mps2 * kDt;
  double prev_v = r.out.setpoint.velocity_ff_w.z();
  double prev_sp = r.out.setpoint.position_w.z();
  for (int k = 0; k < 100; ++k) {
    r.step();
    ASSERT_EQ(r.state(), LandingState::kCompensation);
    const double v = r.out.setpoint.velocity_ff_w.z();
    EXPECT_LE(std::abs(v - prev_v), dv + 1e-12);
    EXPECT_NEAR(
        r.out.setpoint.position_w.z(),
        deckland::verticalSetpoint(r.cfg.vertical, prev_sp, r.in.vehicle.position_w.z(), v, kDt),
        1e-12);
    prev_v = v;
    prev_sp = r.out.setpoint.position_w.z();
  }
  EXPECT_NEAR(r.out.setpoint.velocity_ff_w.z(), v_eq5, 1e-12);
  // The vehicle does not move here: the setpoint ran ahead down to the lead bound.
  EXPECT_NEAR(r.out.setpoint.position_w.z(),
              r.in.vehicle.position_w.z() - r.cfg.vertical.max_lead_m, 1e-12);
  // Deck tilted: close to the deck it waits at landing_height_m instead of landing.
  r.in.pad.deck_roll_rad = r.cfg.landing.max_deck_roll_rad + 0.05;
  r.range(r.cfg.landing.landing_height_m - 0.1, 0.0);
  for (int k = 0; k < 100; ++k) r.step();
  EXPECT_EQ(r.state(), LandingState::kCompensation);
  EXPECT_GT(r.out.setpoint.velocity_ff_w.z(), 0.0);  // back up to landing_height_m
  // ...from the vehicle's height: the lead the descent built below it is gone.
  EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z());
  // Level again: landing.
  r.in.pad.deck_roll_rad = 0.0;
  r.step();
  EXPECT_EQ(r.state(), LandingState::kLanding);
  EXPECT_EQ(r.last().reason, "close to the deck, deck level, aligned");
  // Below the cut height with everything in order: motor cut.
  r.range(0.08, -0.25);
  r.step();
  EXPECT_TRUE(r.out.setpoint.motor_cut);
  EXPECT_TRUE(r.out.landed);
  EXPECT_EQ(r.last().reason.rfind("motor cut", 0), 0u);
  // Latched, whatever comes next.
  r.blind();
  r.noRange();
  for (int k = 0; k < 50; ++k) EXPECT_TRUE(r.step().setpoint.motor_cut);
}

TEST(StateMachineTransitions, CompensationAbortsWhenRangeGoesStale) {
  LandingConfig c;
  c.landing.range_timeout_s = 0.0;  // the paper's immediate abort
  Rig r(c);
  toCompensation(r);
  r.noRange();
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().reason, "abort 1: range stale or invalid in compensation");
}

// landing.range_timeout_s: a range lost in compensation holds on the deck's height from vision
// (the pad seen, no heave model yet) without descending, resumes when the range returns, and
// aborts when it stays lost longer; the same in landing, where nothing is cut meanwhile.
TEST(StateMachineTransitions, RangeLossIsHeldOnThePadSeenWithinRangeTimeout) {
  LandingConfig c;
  c.landing.range_timeout_s = 1.0;
  Rig r(c);
  toCompensation(r);
  r.follow = false;
  r.range(0.8, 0.0);
  for (int k = 0; k < 30; ++k) r.step();  // the rangefinder's offset to the pad learned
  ASSERT_EQ(r.state(), LandingState::kCompensation);
  r.noRange();
  const double lost_at = r.t;
  for (double s = 0; s < 0.9; s += kDt) {
    r.step();
    ASSERT_EQ(r.state(), LandingState::kCompensation) << "at " << s << " s without range";
    if (s > 0.5) {  // after the command's rate limit: no descent, no lead below the vehicle
      EXPECT_GE(r.out.setpoint.velocity_ff_w.z(), -1e-9) << "at " << s << " s";
      EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 1e-9);
    }
  }
  EXPECT_EQ(r.sm->aborts(), 0);
  r.range(0.8, 0.0);  // back: the descent resumes
  for (int k = 0; k < 30; ++k) r.step();
  EXPECT_EQ(r.state(), LandingState::kCompensation);
  EXPECT_LT(r.out.setpoint.velocity_ff_w.z(), 0.0);
  r.noRange();  // lost for longer than range_timeout_s: the abort
  ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kCompensation; }, 2.0));
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().reason, "abort 1: range stale or invalid in compensation for over 1 s");
  EXPECT_GT(r.t - lost_at, 1.0);
  // In landing: lost, held there (no abort), and nothing is cut on the held height.
  toLanding(r);
  for (int k = 0; k < 30; ++k) r.step();
  ASSERT_EQ(r.state(), LandingState::kLanding);
  const int aborts = r.sm->aborts();
  r.noRange();
  for (double s = 0; s < 0.8; s += kDt) {
    r.step();
    ASSERT_FALSE(r.out.setpoint.motor_cut) << "at " << s << " s without range";
    ASSERT_EQ(r.state(), LandingState::kLanding) << "at " << s << " s without range";
  }
  EXPECT_EQ(r.sm->aborts(), aborts);
}

TEST(StateMachineTransitions, RangeLossWithNeitherTheHeaveNorThePadAborts) {
  LandingConfig c;
  c.landing.range_timeout_s = 1.0;
  c.landing.compensation_pad_timeout_s = 2.0;
  Rig r(c);
  toCompensation(r);
  r.follow = false;
  r.range(0.8, 0.0);
  for (int k = 0; k < 30; ++k) r.step();
  r.blind();
  r.noRange();
  ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kCompensation; }, 1.5));
  // (to holding, and on to ascending in the same step: the pad is lost too)
  const auto& log = r.record();
  ASSERT_GE(log.size(), 2u);
  EXPECT_EQ(log[log.size() - 2].to, LandingState::kHolding);
  EXPECT_EQ(log[log.size() - 2].reason,
            "abort 1: range stale or invalid in compensation (not held: neither a heave model nor "
            "the pad seen)");
  // Within pad_timeout_s the pad still counts as seen: the hold lasted that long.
  EXPECT_NEAR(r.t - r.in.pad.stamp_s, r.cfg.landing.pad_timeout_s, 2 * kDt);
}

// landing.reacquire_climb: blind in landing and not aligned for touchdown, back to compensation
// (not an abort), which climbs while the pad is unseen and descends again once it has been seen
// for pad_timeout_s; the attempt's clock runs on across the switch. Without it, landing waits blind
// until landing_pad_timeout_s aborts.
TEST(StateMachineTransitions, BlindAndNotAlignedInLandingClimbsToSeeThePadAgain) {
  for (const bool climb : {false, true}) {
    SCOPED_TRACE(climb ? "reacquire_climb" : "wait");
    LandingConfig c;
    c.landing.compensation_pad_timeout_s = 2.5;
    c.landing.reacquire_climb = climb;
    c.landing.max_attempt_s = 3.0;
    Rig r(c);
    toCompensation(r);
    const double attempt_from = r.t;
    r.follow = false;
    r.range(r.cfg.landing.landing_height_m - 0.05, 0.0);
    r.step();
    ASSERT_EQ(r.state(), LandingState::kLanding);
    const Vector2d off(0.14, 0.0);  // aligned for landing (0.15), not for touchdown (0.12)
    r.seeWithError(off);
    for (int k = 0; k < 5; ++k) r.step();
    r.blind();
    const double blind_from = r.in.pad.stamp_s;
    if (!climb) {
      for (double s = 0; s < 1.0; s += kDt) {
        r.step();
        ASSERT_EQ(r.state(), LandingState::kLanding) << "at " << s << " s blind";
      }
      continue;
    }
    ASSERT_TRUE(r.runUntilState(LandingState::kCompensation, 1.0));
    EXPECT_NEAR(r.t - blind_from, c.landing.pad_timeout_s, 2 * kDt);
    EXPECT_EQ(r.last().reason.rfind("pad unseen and not aligned for touchdown (0.14 m)", 0), 0u);
    EXPECT_EQ(r.sm->aborts(), 0);
    for (int k = 0; k < 25; ++k) r.step();  // after the command's rate limit: climbing
    ASSERT_EQ(r.state(), LandingState::kCompensation);
    EXPECT_GT(r.out.setpoint.velocity_ff_w.z(), 0.05);
    // Seen again (aligned, above landing_height_m): no descent for pad_timeout_s, then eq. (5).
    r.range(0.6, 0.0);
    r.seeWithError(Vector2d(0.02, 0.0));
    for (double s = 0; s < c.landing.pad_timeout_s - 0.1; s += kDt) {
      r.step();
      ASSERT_EQ(r.state(), LandingState::kCompensation);
      EXPECT_GE(r.out.setpoint.velocity_ff_w.z(), -1e-9) << "at " << s << " s seen again";
    }
    for (int k = 0; k < 30; ++k) r.step();
    EXPECT_LT(r.out.setpoint.velocity_ff_w.z(), -0.05);
    r.blind();
    // The attempt began at the first entry into compensation: max_attempt_s from there.
    ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kCompensation; }, 2.0));
    EXPECT_EQ(r.sm->aborts(), 1);
    EXPECT_EQ(r.record()[r.record().size() - 2].reason.rfind("abort 1: no landing within 3 s", 0),
              0u);
    EXPECT_NEAR(r.t - attempt_from, c.landing.max_attempt_s, 2 * kDt);
  }
}

// An abort's back-off is flown even when the pad flickers right after it (holding -> ascending ->
// holding close to the deck): no new attempt until the vehicle was back up at
// min_tracking_altitude_m + abort_backoff_m and descended again.
TEST(StateMachineTransitions, AbortBackoffSurvivesAFlickeringPad) {
  LandingConfig c;
  c.landing.misalign_timeout_s =
      0.0;  // the paper's immediate abort (MisalignmentWithinItsTimeout...)
  Rig r(c);
  toCompensation(r);
  r.follow = false;
  r.seeWithError(Vector2d(r.cfg.landing.align_exit_m + 0.05, 0.0));
  r.step();
  ASSERT_EQ(r.state(), LandingState::kHolding);
  ASSERT_EQ(r.sm->aborts(), 1);
  r.blind();
  ASSERT_TRUE(r.runUntilState(LandingState::kAscending, 1.0));
  r.see(r.in.vehicle.position_w.head<2>());  // seen again, aligned, still at the minimum
  r.step();
  ASSERT_EQ(r.state(), LandingState::kHolding);
  for (int k = 0; k < 50; ++k) {
    r.step();
    ASSERT_EQ(r.state(), LandingState::kHolding) << "step " << k;
  }
  r.follow = true;  // now it climbs to the back-off altitude, descends, and tries again
  ASSERT_TRUE(r.runUntilState(LandingState::kDescending, 10.0));
  EXPECT_GT(r.altitude(), r.cfg.landing.min_tracking_altitude_m + r.cfg.landing.abort_backoff_m -
                              r.cfg.landing.altitude_tolerance_m - 1e-6);
  EXPECT_TRUE(r.runUntilState(LandingState::kCompensation, 10.0));
}

TEST(StateMachineParams, ReacquireClimbNeedsACompensationPadTimeout) {
  try {
    deckland::parseLandingConfig(
        "landing:\n  reacquire_climb: true\n  compensation_pad_timeout_s: 0.5\n", "landing.yaml");
    ADD_FAILURE() << "accepted with compensation_pad_timeout_s = pad_timeout_s";
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(e.field(), "landing.reacquire_climb");
  }
  EXPECT_NO_THROW(deckland::parseLandingConfig(
      "landing:\n  reacquire_climb: true\n  compensation_pad_timeout_s: 2.0\n", "landing.yaml"));
}

namespace {
// A landing key parsed from YAML with an out-of-range value: refused, naming "landing.<key>".
void expectLandingKeyRefused(const std::string& key, const std::string& value) {
  try {
    deckland::parseLandingConfig("landing:\n  " + key + ": " + value + "\n", "landing.yaml");
    ADD_FAILURE() << key << ": " << value << " accepted";
  } catch (const deckland::InputError& e) {
    EXPECT_EQ(e.field(), "landing." + key);
  }
}
}  // namespace

TEST(StateMachineParams, MisalignTimeoutIsRefusedOutOfItsRange) {
  LandingConfig c;
  c.landing.misalign_timeout_s = -1.0;
  EXPECT_THROW(c.validate(), deckland::InputError);
  expectLandingKeyRefused("misalign_timeout_s", "31");
}

TEST(StateMachineParams, RangeTimeoutIsRefusedOutOfItsRange) {
  LandingConfig c;
  c.landing.range_timeout_s = -0.1;
  EXPECT_THROW(c.validate(), deckland::InputError);
  expectLandingKeyRefused("range_timeout_s", "6");
}
