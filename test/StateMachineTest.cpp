// The landing state machine: names, predicates, every transition (both ways where there are two),
// stale data in each state, the motor-cut conditions, aborts and giving up, the log.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <random>

#include "LandingRecord.h"
#include "deckland/guidance/state_machine.h"
#include "deckland/input_error.h"

using deckland::GuidanceInput;
using deckland::GuidanceOutput;
using deckland::LandingConfig;
using deckland::LandingState;
using deckland::LandingStateMachine;
using deckland::Situation;
using deckland::StateMachineParams;
using Eigen::Vector2d;
using Eigen::Vector3d;
namespace tr = deckland::transitions;

namespace {

constexpr double kDeckZ = 0.5;
constexpr double kDt = 0.02;

// A scripted world: the vehicle follows the setpoint perfectly (or is placed by the test), the
// pad and the range are what the test says they are.
struct Rig {
  LandingConfig cfg;
  std::unique_ptr<LandingStateMachine> sm;
  double t = 0.0;
  GuidanceInput in;
  bool seeing = false;
  Vector2d pad_xy = Vector2d::Zero();
  double pad_z = kDeckZ;  // the pad's height in the world, as vision reports it, m
  bool ranging = false;
  double range_h = 0.0, range_v = 0.0;
  bool follow = true;
  GuidanceOutput out;

  // The paper's state machine: the pad is placed (teleported) by the tests, which the pad-motion
  // filter would take for a very fast pad; PadMotionTest.cpp covers pad_motion.enabled. And the
  // paper's immediate final descent: CalmWindowTest.cpp covers the calm window (the default).
  explicit Rig(const LandingConfig& c = LandingConfig{}) : cfg(c) {
    cfg.pad_motion.enabled = false;
    cfg.landing.touchdown_timing = deckland::TouchdownTiming::kImmediate;
  }

  // Start at vehicle position p with the approximate pad at the origin.
  void start(const Vector3d& p, bool approx = true) {
    sm = std::make_unique<LandingStateMachine>(cfg);
    in.vehicle.position_w = p;
    in.vehicle.stamp_s = t;
    sm->start(t, in.vehicle, approx ? std::optional<Vector2d>(Vector2d::Zero()) : std::nullopt);
  }
  // The pad seen with a horizontal error `err` from the vehicle (pad - vehicle).
  void seeWithError(const Vector2d& err) {
    seeing = true;
    pad_xy = in.vehicle.position_w.head<2>() + err;
  }
  void see(const Vector2d& xy) {
    seeing = true;
    pad_xy = xy;
  }
  void blind() { seeing = false; }
  void range(double h, double v = 0.0) {
    ranging = true;
    range_h = h;
    range_v = v;
  }
  void noRange() { ranging = false; }
  double altitude() const { return in.vehicle.position_w.z() - kDeckZ; }

  const GuidanceOutput& step() {
    t += kDt;
    in.stamp_s = t;
    in.vehicle.stamp_s = t;
    if (seeing) {
      in.pad.valid = true;
      in.pad.stamp_s = t;
      in.pad.position_w = Vector3d(pad_xy.x(), pad_xy.y(), pad_z);
    }  // else: the last observation just ages
    if (ranging) {
      in.range.valid = true;
      in.range.stale = false;
      in.range.stamp_s = t;
      in.range.height_m = range_h;
      in.range.velocity_mps = range_v;
    } else {
      in.range.valid = false;
      in.range.stale = true;
    }
    out = sm->step(in);
    if (follow && !out.setpoint.motor_cut) in.vehicle.position_w = out.setpoint.position_w;
    return out;
  }
  // Step until `pred` or max_s; returns whether pred became true.
  bool runUntil(const std::function<bool()>& pred, double max_s) {
    for (double s = 0; s < max_s; s += kDt) {
      step();
      if (pred()) return true;
    }
    return false;
  }
  bool runUntilState(LandingState s, double max_s) {
    return runUntil([&] { return sm->state() == s; }, max_s);
  }
  LandingState state() const { return sm->state(); }
  /// Transitions and events merged, in order (an event from its state to itself).
  std::vector<deckland::Transition> record() const { return deckland_test::mergedRecord(*sm); }
  deckland::Transition last() const { return record().back(); }
};

// Put a rig in each state, pad aligned, vehicle following.
void toHolding(Rig& r, double altitude = 3.0) {
  r.start(Vector3d(0.0, 0.0, kDeckZ + altitude));
  r.seeWithError(Vector2d(0.5, 0.0));  // misaligned: stays in holding
  r.step();
  ASSERT_EQ(r.state(), LandingState::kHolding);
}
void toDescending(Rig& r) {
  toHolding(r, 3.0);
  r.see(r.in.vehicle.position_w.head<2>());
  ASSERT_TRUE(r.runUntilState(LandingState::kDescending, 1.0));
}
void toAscending(Rig& r) {
  toHolding(r, 2.0);
  r.blind();
  r.in.pad.stamp_s = r.t - r.cfg.landing.pad_timeout_s;  // the last observation expires now
  ASSERT_TRUE(r.runUntilState(LandingState::kAscending, 2.0));
}
void toInspection(Rig& r) {
  r.start(Vector3d(0.0, 0.0, kDeckZ + r.cfg.landing.max_tracking_altitude_m));
  r.step();
  ASSERT_EQ(r.state(), LandingState::kInspection);
}
void toCompensation(Rig& r) {
  toHolding(r, r.cfg.landing.min_tracking_altitude_m);
  r.range(r.cfg.landing.min_tracking_altitude_m);
  r.see(r.in.vehicle.position_w.head<2>());
  ASSERT_TRUE(r.runUntilState(LandingState::kCompensation, 1.0));
}
void toLanding(Rig& r) {
  toCompensation(r);
  r.follow = false;
  r.range(r.cfg.landing.landing_height_m - 0.05, -0.2);
  r.step();
  ASSERT_EQ(r.state(), LandingState::kLanding);
}

// Into landing with the calm window's timing (the Rig's default is the paper's immediate one):
// without a heave model, the plan waits at landing_height_m.
void toCalmWindowLanding(Rig& r) {
  r.cfg.landing.touchdown_timing = deckland::TouchdownTiming::kCalmWindow;
  toLanding(r);
}

Situation seenAt(double err, double altitude) {
  Situation s;
  s.pad_seen = true;
  s.pad_recent = true;
  s.horizontal_error_m = Vector2d(err, 0.0);
  s.altitude_m = altitude;
  s.hold_altitude_m = altitude;
  s.range_ok = true;
  s.rel_height_m = altitude;
  return s;
}

}  // namespace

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
  // The last observation counts while recent, even when no longer seen ...
  s.rel_velocity_mps = -0.2;
  s.pad_seen = false;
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

TEST(StateMachineTransitions, LandingAbortsWhenThePadStaysLostTooLong) {
  Rig r;
  toLanding(r);
  r.blind();
  const double seen_at = r.in.pad.stamp_s;
  r.range(0.25, -0.1);
  while (r.t + kDt <= seen_at + r.cfg.landing.landing_pad_timeout_s) r.step();
  EXPECT_EQ(r.state(), LandingState::kLanding);
  r.step();
  r.step();
  EXPECT_EQ(r.state(), LandingState::kAscending);
  EXPECT_NE(r.last().reason.find("pad lost in landing"), std::string::npos) << r.last().reason;
  EXPECT_FALSE(r.out.setpoint.motor_cut);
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
  ASSERT_TRUE(reached) << "still " << (pad - r.in.vehicle.position_w.head<2>()).norm() << " m behind";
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
  c.landing.misalign_timeout_s = 0.0;  // the paper's immediate abort (MisalignmentWithinItsTimeout...)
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
// for pad_timeout_s; the attempt's clock runs on across the switch. Without it, landing waits blind until
// landing_pad_timeout_s aborts.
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
    EXPECT_EQ(r.record()[r.record().size() - 2].reason.rfind("abort 1: no landing within 3 s", 0), 0u);
    EXPECT_NEAR(r.t - attempt_from, c.landing.max_attempt_s, 2 * kDt);
  }
}

// An abort's back-off is flown even when the pad flickers right after it (holding -> ascending ->
// holding close to the deck): no new attempt until the vehicle was back up at
// min_tracking_altitude_m + abort_backoff_m and descended again.
TEST(StateMachineTransitions, AbortBackoffSurvivesAFlickeringPad) {
  LandingConfig c;
  c.landing.misalign_timeout_s = 0.0;  // the paper's immediate abort (MisalignmentWithinItsTimeout...)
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

// --- the motor cut and its conditions
// -------------------------------------------------------------

struct CutCase {
  const char* name;
  std::function<void(Rig&)> spoil;
  LandingState to;
};
void PrintTo(const CutCase& c, std::ostream* os) { *os << c.name; }

class StateMachineNoCut : public ::testing::TestWithParam<CutCase> {};

TEST_P(StateMachineNoCut, WhenAnyLandingConditionFails) {
  Rig r;
  toLanding(r);
  r.range(0.07, -0.2);  // below the cut height
  GetParam().spoil(r);
  r.step();
  EXPECT_FALSE(r.out.setpoint.motor_cut);
  EXPECT_FALSE(r.out.landed);
  EXPECT_EQ(r.state(), GetParam().to);
  EXPECT_EQ(r.sm->aborts(), 1);
  // Aborted upward.
  for (int k = 0; k < 20; ++k) {
    r.step();
    EXPECT_FALSE(r.out.setpoint.motor_cut);
  }
  EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z());
}

INSTANTIATE_TEST_SUITE_P(
    Conditions, StateMachineNoCut,
    ::testing::Values(
        CutCase{"not_aligned",
                [](Rig& r) { r.seeWithError(Vector2d(r.cfg.landing.touchdown_align_m + 0.03, 0)); },
                LandingState::kHolding},
        CutCase{"deck_roll",
                [](Rig& r) { r.in.pad.deck_roll_rad = r.cfg.landing.max_deck_roll_rad + 0.01; },
                LandingState::kHolding},
        CutCase{"deck_pitch",
                [](Rig& r) { r.in.pad.deck_pitch_rad = -r.cfg.landing.max_deck_pitch_rad - 0.01; },
                LandingState::kHolding},
        CutCase{"too_fast",
                [](Rig& r) { r.range(0.07, -r.cfg.landing.max_touchdown_speed_mps - 0.1); },
                LandingState::kHolding},
        CutCase{"range_stale", [](Rig& r) { r.noRange(); }, LandingState::kHolding},
        CutCase{"pad_lost",
                [](Rig& r) {
                  r.blind();  // the last observation is older than landing uses
                  r.in.pad.stamp_s = r.t - r.cfg.landing.landing_pad_timeout_s - 0.01;
                },
                LandingState::kAscending},
        CutCase{"pad_invalid",
                [](Rig& r) {
                  r.blind();
                  r.in.pad.valid = false;
                },
                LandingState::kAscending},
        CutCase{"pad_nan",
                [](Rig& r) {
                  r.blind();
                  r.in.pad.position_w.x() = std::nan("");
                },
                LandingState::kAscending}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(StateMachineLanding, WaitsForALevelDeckAboveTheCutHeight) {
  Rig r;
  toLanding(r);
  r.range(0.2, 0.0);
  r.in.pad.deck_pitch_rad = r.cfg.landing.max_deck_pitch_rad + 0.02;
  for (int k = 0; k < 100; ++k) {
    r.step();
    ASSERT_EQ(r.state(), LandingState::kLanding);  // no abort above the cut height...
  }
  EXPECT_GT(r.out.setpoint.velocity_ff_w.z(), 0.0);  // ...it backs up
  r.in.pad.deck_pitch_rad = 0.0;
  for (int k = 0; k < 100; ++k) r.step();
  EXPECT_LT(r.out.setpoint.velocity_ff_w.z(), 0.0);  // level: descends
  EXPECT_EQ(r.sm->aborts(), 0);
}

TEST(StateMachineLanding, MisalignedAboveTheCutHeightAborts) {
  LandingConfig c;
  c.landing.misalign_timeout_s = 0.0;  // the paper's immediate abort (MisalignmentWithinItsTimeout...)
  Rig r(c);
  toLanding(r);
  r.range(0.2, -0.1);
  r.seeWithError(Vector2d(0.0, r.cfg.landing.align_exit_m + 0.05));
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().reason.rfind("abort 1: misaligned in landing", 0), 0u);
  EXPECT_FALSE(r.out.setpoint.motor_cut);
}

// landing.misalign_timeout_s: a gust pushing the quad over align_exit_m is ridden out, not aborted.
TEST(StateMachineLanding, MisalignmentWithinItsTimeoutStopsTheDescentInsteadOfAborting) {
  LandingConfig c;
  c.landing.misalign_timeout_s = 2.0;
  Rig r(c);
  toCompensation(r);
  r.follow = false;  // the gust holds the quad off: the error stays
  const Vector2d off(r.cfg.landing.align_exit_m + 0.1, 0.0);
  r.seeWithError(off);
  for (int k = 0; k < 50; ++k) {  // 1 s
    r.seeWithError(off);
    r.step();
    ASSERT_EQ(r.state(), LandingState::kCompensation) << r.last().reason;
    EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 1e-9);  // no descent
  }
  EXPECT_EQ(r.sm->aborts(), 0);
  // Back between align_enter_m and align_exit_m: still no descent (hysteresis)...
  for (int k = 0; k < 10; ++k) {
    r.seeWithError(Vector2d(0.5 * (r.cfg.landing.align_enter_m + r.cfg.landing.align_exit_m), 0));
    r.step();
    EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 1e-9);
  }
  // ...within align_enter_m: the descent resumes.
  for (int k = 0; k < 20; ++k) {
    r.seeWithError(Vector2d(0.02, 0.0));
    r.step();
  }
  EXPECT_LT(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 0.01);
  EXPECT_EQ(r.state(), LandingState::kCompensation);
  // Over align_exit_m for 1.5 s, back under it (not aligned) for a step, over again for 1.5 s:
  // no abort, the clock counts a continuous excursion; no descent once the commanded descent
  // has been stopped (at max_accel_mps2, then the setpoint back at the vehicle).
  const Vector2d mid(0.5 * (r.cfg.landing.align_enter_m + r.cfg.landing.align_exit_m), 0.0);
  for (int k = 0; k < 151; ++k) {
    r.seeWithError(k == 75 ? mid : off);
    r.step();
    ASSERT_EQ(r.state(), LandingState::kCompensation) << r.last().reason;
    if (k >= 25) EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 1e-9);
  }
  r.seeWithError(mid);
  r.step();
  // Over align_exit_m for longer than the timeout: the paper's abort, saying so.
  const double t0 = r.t;
  ASSERT_TRUE(r.runUntil([&] {
    r.seeWithError(off);
    return r.state() != LandingState::kCompensation;
  }, 3.0));
  EXPECT_NEAR(r.t - t0, 2.0, 0.1);
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().reason.rfind("abort 1: misaligned in compensation for over 2 s", 0), 0u)
      << r.last().reason;
  // In landing: back to compensation, not an abort; the descent waits there.
  Rig l(c);
  toLanding(l);
  l.range(l.cfg.landing.landing_height_m - 0.05, 0.0);
  l.seeWithError(Vector2d(0.0, l.cfg.landing.align_exit_m + 0.05));
  l.step();
  EXPECT_EQ(l.state(), LandingState::kCompensation);
  EXPECT_EQ(l.sm->aborts(), 0);
  EXPECT_NE(l.last().reason.find("back to compensation"), std::string::npos) << l.last().reason;
  l.step();
  EXPECT_EQ(l.state(), LandingState::kCompensation);
  EXPECT_GE(l.out.setpoint.position_w.z(), l.in.vehicle.position_w.z() - 1e-9);
  EXPECT_FALSE(l.out.setpoint.motor_cut);
}

TEST(StateMachineTransitions, CompensationTimesOut) {
  Rig r;
  toCompensation(r);
  r.follow = false;
  r.range(r.cfg.landing.landing_height_m - 0.05, 0.0);
  r.in.pad.deck_roll_rad = r.cfg.landing.max_deck_roll_rad + 0.1;  // waits for a level deck
  ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kCompensation; },
                         r.cfg.landing.max_attempt_s + 1));
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().reason.rfind("abort 1: no landing within", 0), 0u);
  EXPECT_NEAR(r.last().stamp_s - r.record()[r.record().size() - 2].stamp_s,
              r.cfg.landing.max_attempt_s, 2 * kDt);
}

// Landing's blind end: the vehicle's side of eq. (3) is the position estimate at every step. A
// jump of the position estimate (a GPS-like estimate's noise, an EKF reset) takes the quad out of
// touchdown alignment; a velocity alone, the position estimate still, does not move the error.
namespace {
// A rig in landing 0.2 m above the deck, 0.02 m off the pad, which has just gone out of sight.
std::unique_ptr<Rig> blindInLanding() {
  auto r = std::make_unique<Rig>(LandingConfig{});
  toLanding(*r);
  r->range(0.2, -0.2);
  r->seeWithError(Vector2d(0.02, 0.0));
  for (int k = 0; k < 5; ++k) r->step();
  r->blind();
  return r;
}
}  // namespace

TEST(StateMachineLanding, BlindTheErrorIsReadFromThePositionEstimate) {
  {
    const std::unique_ptr<Rig> rig = blindInLanding();
    Rig& r = *rig;
    while (r.t < r.in.pad.stamp_s + r.cfg.landing.pad_timeout_s + 0.1) r.step();
    ASSERT_EQ(r.state(), LandingState::kLanding);
    r.in.vehicle.position_w.x() += 0.2;  // the estimate jumps, the vehicle did not move
    r.step();
    EXPECT_EQ(r.state(), LandingState::kCompensation);
    EXPECT_EQ(r.last().reason.rfind("pad unseen and not aligned for touchdown (0.18 m)", 0), 0u)
        << r.last().reason;
  }
  {
    // Blind at 0.5 m/s by the velocity estimate, the position estimate still: still aligned.
    const std::unique_ptr<Rig> rig = blindInLanding();
    Rig& r = *rig;
    r.in.vehicle.velocity_w = Vector3d(0.5, 0.0, 0.0);
    EXPECT_FALSE(r.runUntilState(LandingState::kCompensation, 1.0)) << r.last().reason;
  }
}

// gust_ff: the observer's offset is in the setpoint over the pad, never in initialization's
// transit, never with the motors cut, and the laws' own setpoint is the same with it off.
TEST(StateMachineGust, TheOffsetIsAddedToTheSetpointOverThePadOnly) {
  LandingConfig on, off;
  on.gust_ff.enabled = true;
  off.gust_ff.enabled = false;
  Rig a(on), b(off);  // the same inputs
  auto stepBoth = [&](int n) {
    for (int k = 0; k < n; ++k) {
      a.step();
      b.step();
    }
  };
  const double pitch = std::atan(0.5 / 9.81);  // a wind towards -x held by the autopilot
  a.start(Vector3d(0.0, 0.0, kDeckZ + 3.0));
  b.start(Vector3d(0.0, 0.0, kDeckZ + 3.0));
  for (Rig* r : {&a, &b}) {
    r->follow = false;
    r->in.vehicle.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Vector3d::UnitY()));
  }
  stepBoth(1);
  ASSERT_EQ(a.state(), LandingState::kInitialization);
  stepBoth(10);
  ASSERT_EQ(a.state(), LandingState::kInitialization);
  EXPECT_EQ(a.out.setpoint.position_w, b.out.setpoint.position_w);  // transit: none
  // Over the pad (holding), level first: no disturbance, the same setpoint.
  for (Rig* r : {&a, &b}) {
    r->in.vehicle.q_wb = Eigen::Quaterniond::Identity();
    r->seeWithError(Vector2d(0.5, 0.0));
  }
  stepBoth(1);
  ASSERT_EQ(a.state(), LandingState::kHolding);
  stepBoth(5);
  EXPECT_LT((a.out.setpoint.position_w - b.out.setpoint.position_w).norm(), 1e-12);
  // The wind rises: the setpoint is moved into it by the observer's offset, and only by it.
  for (Rig* r : {&a, &b}) {
    r->in.vehicle.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(pitch, Vector3d::UnitY()));
  }
  stepBoth(18);
  ASSERT_EQ(a.state(), LandingState::kHolding);
  const Vector2d offset = a.sm->gustFeedForward().offset_w();
  EXPECT_GT(offset.x(), 0.15);
  const Vector3d diff = a.out.setpoint.position_w - b.out.setpoint.position_w;
  EXPECT_NEAR(diff.x(), offset.x(), 1e-12);
  EXPECT_NEAR(diff.y(), offset.y(), 1e-12);
  EXPECT_NEAR(diff.z(), 0.0, 1e-12);
  EXPECT_EQ(b.sm->gustFeedForward().offset_w(), Vector2d::Zero());
}

TEST(StateMachineGust, NoOffsetOnceTheMotorsAreCut) {
  LandingConfig c;
  c.gust_ff.enabled = true;
  Rig r(c);
  toLanding(r);
  r.in.vehicle.q_wb = Eigen::Quaterniond(Eigen::AngleAxisd(0.05, Vector3d::UnitY()));
  // The rig moves its vehicle with a zero velocity, which the observer takes for an odometry
  // without its twist once it has moved (GuidanceGust.AnOdometryWithoutItsTwist...): a descent's
  // velocity, as a real estimate has, and the observer runs.
  r.in.vehicle.velocity_w = Vector3d(0.0, 0.0, -0.2);
  r.range(0.2, -0.2);
  r.see(r.in.vehicle.position_w.head<2>());
  for (int k = 0; k < 6; ++k) r.step();
  ASSERT_EQ(r.state(), LandingState::kLanding);
  ASSERT_GT(r.sm->gustFeedForward().offset_w().norm(), 0.05);
  const Vector2d xy = r.in.vehicle.position_w.head<2>();
  r.range(0.08, -0.2);
  r.step();
  ASSERT_TRUE(r.out.setpoint.motor_cut) << r.last().reason;
  EXPECT_LT((r.out.setpoint.position_w.head<2>() - xy).norm(), 0.02);
}

TEST(StateMachineLanding, AttemptTimesOut) {
  Rig r;
  toLanding(r);
  r.range(r.cfg.landing.landing_height_m - 0.05, 0.0);
  r.in.pad.deck_roll_rad = r.cfg.landing.max_deck_roll_rad + 0.1;  // never level
  ASSERT_TRUE(r.runUntil([&] { return r.state() != LandingState::kLanding; },
                         r.cfg.landing.max_attempt_s + 1));
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_NE(r.last().reason.find("no landing within"), std::string::npos);
  Situation s;
  s.attempt_s = r.cfg.landing.max_attempt_s + 0.01;
  EXPECT_TRUE(tr::attemptTimedOut(s, r.cfg.landing));
  s.attempt_s = r.cfg.landing.max_attempt_s - 0.01;
  EXPECT_FALSE(tr::attemptTimedOut(s, r.cfg.landing));
}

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
    const double at_landing_height = landingCommandAfter(r, above, c.calm_window.wait_height_settle_s);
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

// --- stale data in each state: a safe action, never a blind descent
// -------------------------------

class StateMachineStale : public ::testing::TestWithParam<LandingState> {};

TEST_P(StateMachineStale, DataGoingStaleNeverDescends) {
  Rig r;
  switch (GetParam()) {
    case LandingState::kInitialization:
      r.start(Vector3d(-2.0, 1.0, 1.0));
      r.step();
      break;
    case LandingState::kInspection:
      toInspection(r);
      break;
    case LandingState::kHolding:
      toHolding(r, 2.0);
      break;
    case LandingState::kDescending:
      toDescending(r);
      break;
    case LandingState::kAscending:
      toAscending(r);
      break;
    case LandingState::kCompensation:
      toCompensation(r);
      break;
    case LandingState::kLanding:
      toLanding(r);
      break;
  }
  ASSERT_EQ(r.state(), GetParam());
  r.follow = true;
  r.blind();
  r.noRange();
  // The last pad observation is usable until pad_timeout_s; from then on the data is stale.
  const double stale_at = r.in.pad.stamp_s + r.cfg.landing.pad_timeout_s;
  while (r.t + kDt <= stale_at) r.step();
  const double z_start = r.in.vehicle.position_w.z();
  for (int k = 0; k < 400; ++k) {
    const double z = r.in.vehicle.position_w.z();
    r.step();
    EXPECT_GE(r.out.setpoint.position_w.z(), z - 1e-9)
        << "descent with stale data in " << deckland::toString(r.state()) << " at k=" << k;
    EXPECT_FALSE(r.out.setpoint.motor_cut);
  }
  EXPECT_GE(r.in.vehicle.position_w.z(), z_start);
  // Ends climbing or searching at the maximum tracking altitude.
  const LandingState s = r.state();
  EXPECT_TRUE(s == LandingState::kAscending || s == LandingState::kInspection ||
              s == LandingState::kInitialization)
      << deckland::toString(s);
}

INSTANTIATE_TEST_SUITE_P(AllStates, StateMachineStale,
                         ::testing::ValuesIn(deckland::allLandingStates()), [](const auto& info) {
                           return std::string(deckland::toString(info.param));
                         });

TEST(StateMachineStale, RangeStaleAtMinimumAltitudeHolds) {
  // The range goes stale in compensation, vision stays: abort, back off, descend again with
  // vision to the minimum tracking altitude, and hold there; never lower, never compensation.
  Rig r;
  toCompensation(r);
  r.noRange();
  const double floor_z = kDeckZ + r.cfg.landing.min_tracking_altitude_m;
  double top = 0;
  for (int k = 0; k < 1000; ++k) {
    r.step();
    EXPECT_GE(r.out.setpoint.position_w.z(), floor_z - 1e-9);
    EXPECT_NE(r.state(), LandingState::kCompensation);
    EXPECT_NE(r.state(), LandingState::kLanding);
    top = std::max(top, r.altitude());
  }
  EXPECT_GE(top, r.cfg.landing.min_tracking_altitude_m + r.cfg.landing.abort_backoff_m -
                     r.cfg.landing.altitude_tolerance_m);
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_NEAR(r.altitude(), r.cfg.landing.min_tracking_altitude_m, 1e-6);
  EXPECT_EQ(r.sm->aborts(), 1);
}

TEST(StateMachineStale, InvalidVehicleStateHoldsTheSetpoint) {
  Rig r;
  toDescending(r);
  const Vector3d sp = r.out.setpoint.position_w;
  const auto n = r.record().size();
  r.in.vehicle.position_w.z() = std::nan("");
  r.follow = false;
  r.step();
  EXPECT_FALSE(r.out.input_ok);
  EXPECT_EQ(r.out.setpoint.position_w, sp);
  EXPECT_EQ(r.record().size(), n);
  EXPECT_FALSE(r.out.setpoint.motor_cut);
}

TEST(StateMachineStale, OldVehicleStateHoldsTheSetpoint) {
  Rig r;
  toDescending(r);
  r.follow = false;
  r.step();
  const Vector3d sp = r.out.setpoint.position_w;
  r.t += 1.0;  // the autopilot's state stops arriving: a second later...
  r.in.stamp_s = r.t;
  r.in.pad.stamp_s = r.t;
  const GuidanceOutput out = r.sm->step(r.in);  // ...with the vehicle stamp a second old
  EXPECT_FALSE(out.input_ok);
  EXPECT_EQ(out.setpoint.position_w, sp);
  EXPECT_EQ(out.state, LandingState::kDescending);
}

// --- without an approximate pad position, and the PBVS law through the machine
// --------------------

TEST(StateMachineStart, WithoutApproximatePadSearchesAroundTheStart) {
  Rig r;
  r.start(Vector3d(2.0, -1.0, kDeckZ + r.cfg.landing.max_tracking_altitude_m), false);
  r.step();
  EXPECT_EQ(r.state(), LandingState::kInspection);
  EXPECT_FALSE(r.sm->approximatePad().has_value());
  for (int k = 0; k < 200; ++k) {
    r.step();
    const double radius = (r.out.setpoint.position_w.head<2>() - Vector2d(2.0, -1.0)).norm();
    EXPECT_GE(radius, r.cfg.inspection.start_radius_m - 1e-9);
    EXPECT_LE(radius, r.cfg.inspection.start_radius_m + r.cfg.inspection.radius_step_m);
  }
}

TEST(StateMachinePbvs, TracksWithTheCameraEstimateAndHoldsWithoutIt) {
  LandingConfig c;
  c.landing.horizontal_law = deckland::HorizontalLaw::kPbvs;
  Rig r(c);
  r.follow = false;
  toHolding(r, 3.0);
  // Camera looking straight down, pad 0.5 m ahead in x (world): without a camera estimate the
  // horizontal setpoint is held...
  r.in.bMc.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  const Vector2d held = r.out.setpoint.position_w.head<2>();
  r.seeWithError(Vector2d(0.5, 0.0));
  r.step();
  EXPECT_EQ(r.out.setpoint.position_w.head<2>(), held);
  // ...with one, PBVS moves it towards the pad: lambda * lead_time * e.
  deckland::PadEstimate est;
  est.found = true;
  est.reliable = true;
  est.stamp_s = r.t + kDt;
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.translation() = r.in.vehicle.position_w;
  Eigen::Isometry3d wMp = Eigen::Isometry3d::Identity();
  wMp.translation() = Vector3d(r.pad_xy.x(), r.pad_xy.y(), kDeckZ);
  est.cMp = (wMb * r.in.bMc).inverse() * wMp;
  r.in.pad_camera = est;
  r.step();
  const Vector2d expected = r.in.vehicle.position_w.head<2>() +
                            c.pbvs.lead_time_s * c.pbvs.lambda_per_s * Vector2d(0.5, 0.0);
  EXPECT_NEAR((r.out.setpoint.position_w.head<2>() - expected).norm(), 0.0, 1e-9);
  // An unreliable estimate is not used.
  r.in.pad_camera->reliable = false;
  r.in.pad_camera->stamp_s = r.t + kDt;
  const Vector2d before = r.out.setpoint.position_w.head<2>();
  r.step();
  EXPECT_EQ(r.out.setpoint.position_w.head<2>(), before);
}

// --- aborts and giving up
// -------------------------------------------------------------------------

TEST(StateMachineAborts, GivesUpAfterMaxAborts) {
  LandingConfig c;
  c.landing.max_aborts = 3;
  c.landing.misalign_timeout_s = 0.0;  // each misalignment an abort at once
  Rig r(c);
  toCompensation(r);
  for (int attempt = 1; attempt <= 3; ++attempt) {
    // Misaligned: abort.
    r.seeWithError(Vector2d(1.0, 0.0));
    r.step();
    EXPECT_EQ(r.sm->aborts(), attempt);
    if (attempt < 3) {
      EXPECT_FALSE(r.sm->gaveUp());
      // Realign: holding -> descending -> holding -> compensation again.
      r.follow = true;
      r.see(r.in.vehicle.position_w.head<2>());
      ASSERT_TRUE(r.runUntilState(LandingState::kCompensation, 30.0)) << attempt;
    }
  }
  EXPECT_TRUE(r.sm->gaveUp());
  EXPECT_TRUE(r.out.gave_up);
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_NE(r.last().reason.find("gave up after 3 aborts"), std::string::npos);
  // Perfect conditions from now on: it stays at the safe altitude, no transition, no cut.
  const auto n = r.record().size();
  r.see(r.in.vehicle.position_w.head<2>());
  r.range(0.05, 0.0);
  for (int k = 0; k < 1000; ++k) {
    r.step();
    EXPECT_FALSE(r.out.setpoint.motor_cut);
  }
  EXPECT_EQ(r.record().size(), n);
  EXPECT_NEAR(r.altitude(), c.landing.max_tracking_altitude_m, 1e-6);
}

// --- the log, the time in each state, the live approximate pad
// -------------------------------------

TEST(StateMachineLog, EveryTransitionLoggedAndTimeAccounted) {
  Rig r;
  r.start(Vector3d(-2.0, 1.0, 1.0));
  r.runUntilState(LandingState::kInspection, 30);
  r.see(Vector2d(1.0, 1.0));
  r.runUntilState(LandingState::kDescending, 5);
  r.blind();
  r.runUntilState(LandingState::kAscending, 5);
  const auto& log = r.record();
  ASSERT_GE(log.size(), 5u);
  EXPECT_EQ(log[0].from, LandingState::kInitialization);  // the start
  EXPECT_EQ(log[0].to, LandingState::kInitialization);
  LandingState at = LandingState::kInitialization;
  for (std::size_t i = 1; i < log.size(); ++i) {
    EXPECT_EQ(log[i].from, at) << i;
    EXPECT_FALSE(log[i].reason.empty()) << i;
    EXPECT_GE(log[i].stamp_s, log[i - 1].stamp_s) << i;
    at = log[i].to;
  }
  EXPECT_EQ(at, r.state());
  const auto& times = r.sm->timeInStates();
  EXPECT_NEAR(std::accumulate(times.begin(), times.end(), 0.0), r.t, 1e-9);
  EXPECT_GT(times[static_cast<std::size_t>(LandingState::kInspection)], 0.0);
  EXPECT_GT(times[static_cast<std::size_t>(LandingState::kInitialization)], 0.0);
}

TEST(StateMachineApproxPad, InitializationAndInspectionFollowTheLiveEstimate) {
  Rig r;
  r.start(Vector3d(0.0, 0.0, 1.0));
  for (int k = 0; k < 20; ++k) r.step();
  r.sm->setApproximatePad(Vector2d(5.0, -3.0));
  ASSERT_TRUE(r.runUntilState(LandingState::kInspection, 30.0));
  EXPECT_LE(r.sm->situation().distance_to_target_m, r.cfg.landing.position_tolerance_m);
  for (int k = 0; k < 100; ++k) r.step();
  r.sm->setApproximatePad(Vector2d(6.0, -3.0));  // the vessel moved
  r.step();
  const double radius = (r.out.setpoint.position_w.head<2>() - Vector2d(6.0, -3.0)).norm();
  // Still on the first circles, now around the new centre.
  EXPECT_GE(radius, r.cfg.inspection.start_radius_m - 1e-9);
  EXPECT_LE(radius, r.cfg.inspection.start_radius_m + r.cfg.inspection.radius_step_m);
}

// --- touchdown confirmation (landing.touchdown_confirmation: multi_sensor) ------------------------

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
  EXPECT_LT(lowest_sp, z0);  // ...going on down gently meanwhile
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
  while (stale.state() == LandingState::kLanding && stale.t - t0 < stale.cfg.touchdown.confirm_timeout_s + 0.5) {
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
  EXPECT_GT(off, -0.5);                                     // eq. (5) so near the cut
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
