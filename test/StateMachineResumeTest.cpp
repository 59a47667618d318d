// The landing and the autopilot's authority: after the autopilot stopped following its setpoints
// (a pilot's takeover) the landing resumes from a safe state, never in the middle of a final
// approach; and it asks for the hand-back when it cannot go on by itself.
#include <gtest/gtest.h>

#include "StateMachineRig.h"

TEST(StateMachineResume, AFinalApproachResumesHoldingWhereThePilotLeftTheVehicle) {
  Rig r;
  toLanding(r);
  const int aborts = r.sm->aborts();
  // The pilot flew it 1.5 m up and 0.4 m aside; the landing then follows again.
  r.in.vehicle.position_w += Vector3d(0.4, 0.0, 1.5);
  r.sm->resumeAfterInterruption("offboard mode entered again");
  r.follow = false;
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  EXPECT_EQ(r.last().from, LandingState::kLanding);
  EXPECT_EQ(r.last().reason, "offboard mode entered again: holding at the current height");
  EXPECT_EQ(r.sm->aborts(), aborts);  // not an abort: no attempt counted
  EXPECT_FALSE(r.out.setpoint.motor_cut);
  // The setpoint starts from the vehicle, not from the approach's last setpoint below it.
  EXPECT_GE(r.out.setpoint.position_w.z(), r.in.vehicle.position_w.z() - 0.05);
}

TEST(StateMachineResume, CompensationAndDescentResumeHolding) {
  for (int which = 0; which < 2; ++which) {
    Rig r;
    if (which == 0) {
      toCompensation(r);
    } else {
      toDescending(r);
    }
    const LandingState before = r.state();
    const std::size_t n = r.record().size();
    r.sm->resumeAfterInterruption("resumed");
    r.step();
    // Into holding first; from there a new attempt may start at once when its conditions hold.
    const std::vector<deckland::Transition> record = r.record();
    ASSERT_GT(record.size(), n) << deckland::toString(before);
    EXPECT_EQ(record[n].from, before);
    EXPECT_EQ(record[n].to, LandingState::kHolding);
    EXPECT_EQ(record[n].reason, "resumed: holding at the current height");
    EXPECT_NE(r.state(), LandingState::kLanding);
  }
}

TEST(StateMachineResume, HoldingHoldsTheCurrentHeightAndOtherStatesCarryOn) {
  Rig r;
  toHolding(r, 3.0);
  r.in.vehicle.position_w.z() += 1.0;  // the pilot climbed 1 m
  const std::size_t n = r.record().size();
  r.sm->resumeAfterInterruption("resumed");
  r.follow = false;
  r.step();
  EXPECT_EQ(r.state(), LandingState::kHolding);
  ASSERT_EQ(r.record().size(), n + 1);  // an event, not a switch
  EXPECT_EQ(r.last().from, r.last().to);
  EXPECT_NEAR(r.out.setpoint.position_w.z(), kDeckZ + 4.0, 0.05);

  Rig a;
  toAscending(a);
  a.sm->resumeAfterInterruption("resumed");
  a.step();
  EXPECT_EQ(a.state(), LandingState::kAscending);
  EXPECT_EQ(a.last().reason, "resumed");
}

TEST(StateMachineHandBack, ThePadLostPastTheAscentsTimeoutAsksForIt) {
  Rig r;
  toAscending(r);
  EXPECT_EQ(r.out.hand_back, deckland::HandBack::kNone);
  bool asked = false;
  ASSERT_TRUE(r.runUntil(
      [&] {
        asked = asked || r.out.hand_back == deckland::HandBack::kPadLost;
        return r.state() == LandingState::kInspection;
      },
      r.cfg.landing.ascend_timeout_s + 2.0));
  EXPECT_TRUE(asked);
  r.step();
  EXPECT_EQ(r.out.hand_back, deckland::HandBack::kNone);  // once, at the switch
}

TEST(StateMachineHandBack, TheRangeLostInTheFinalApproachAsksForIt) {
  Rig r;
  toLanding(r);
  r.noRange();
  bool asked = false;
  ASSERT_TRUE(r.runUntil(
      [&] {
        asked = asked || r.out.hand_back == deckland::HandBack::kRangeLost;
        return r.state() != LandingState::kLanding;
      },
      5.0));
  EXPECT_TRUE(asked);
}

TEST(StateMachineHandBack, GivingUpAsksForItOnce) {
  LandingConfig c;
  c.landing.max_aborts = 1;
  Rig r(c);
  toLanding(r);
  r.noRange();
  int asked = 0;
  for (int k = 0; k < 200; ++k) {
    r.step();
    asked += r.out.hand_back == deckland::HandBack::kGaveUp ? 1 : 0;
  }
  EXPECT_TRUE(r.sm->gaveUp());
  EXPECT_EQ(asked, 1);
}
