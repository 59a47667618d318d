// The stamp gate every node puts in front of its inputs: what it refuses and how it counts.
#include <gtest/gtest.h>

#include <string>

#include "deckland_ros/node_util.h"

TEST(StampGate, CountsEachKindOfRefusal) {
  deckland_ros::StampGate gate(1.0, 0.2);  // at most 1 s old, 0.2 s ahead
  const ros::Time now(100.0);
  std::string why;
  EXPECT_TRUE(gate.accept(ros::Time(99.5), now, &why));
  EXPECT_TRUE(gate.accept(ros::Time(99.5), now, &why));   // the same stamp again is in order
  EXPECT_FALSE(gate.accept(ros::Time(99.4), now, &why));  // overtaken by a newer one
  EXPECT_NE(why.find("out of order"), std::string::npos) << why;
  EXPECT_FALSE(gate.accept(ros::Time(95.0), now, &why));  // 5 s old: too old, not out of order
  EXPECT_NE(why.find("past"), std::string::npos) << why;
  EXPECT_FALSE(gate.accept(ros::Time(98.9), now, &why));   // 1.1 s old
  EXPECT_FALSE(gate.accept(ros::Time(100.5), now, &why));  // 0.5 s ahead
  EXPECT_NE(why.find("future"), std::string::npos) << why;
  EXPECT_FALSE(gate.accept(ros::Time(), now, &why));  // zero: counted on its own
  EXPECT_NE(why.find("zero time stamp"), std::string::npos) << why;
  EXPECT_TRUE(gate.accept(ros::Time(100.1), now, &why));  // a little ahead is fine
  EXPECT_EQ(gate.accepted(), 3u);
  EXPECT_EQ(gate.tooOld(), 2u);
  EXPECT_EQ(gate.inFuture(), 1u);
  EXPECT_EQ(gate.outOfOrder(), 1u);
  EXPECT_EQ(gate.zero(), 1u);
  EXPECT_EQ(gate.rejected(), 5u);
}

TEST(StampGate, EdgesAreAccepted) {
  deckland_ros::StampGate gate(1.0, 0.25);
  std::string why;
  EXPECT_TRUE(gate.accept(ros::Time(99.0), ros::Time(100.0), &why)) << why;  // exactly max_age_s
  EXPECT_TRUE(gate.accept(ros::Time(100.25), ros::Time(100.0), &why))
      << why;  // exactly max_future_s
  EXPECT_EQ(gate.rejected(), 0u);
}

// A stamp ahead of the clock (within max_future_s) does not make the messages that follow, stamped
// by the clock, look older: the newest stamp is remembered as the clock's time at its arrival.
TEST(StampGate, AStampAheadDoesNotPoisonTheOrder) {
  deckland_ros::StampGate gate(1.0, 0.2);
  std::string why;
  ASSERT_TRUE(gate.accept(ros::Time(100.19), ros::Time(100.0), &why)) << why;  // 0.19 s ahead
  EXPECT_EQ(gate.newest(), ros::Time(100.0));
  // 50 ms later a message stamped by the clock: in order, though older than the one ahead.
  EXPECT_TRUE(gate.accept(ros::Time(100.05), ros::Time(100.05), &why)) << why;
  EXPECT_TRUE(gate.accept(ros::Time(100.10), ros::Time(100.10), &why)) << why;
  // ... and one older than that last one is still out of order.
  EXPECT_FALSE(gate.accept(ros::Time(100.08), ros::Time(100.11), &why));
  EXPECT_NE(why.find("out of order"), std::string::npos) << why;
  EXPECT_EQ(gate.accepted(), 3u);
  EXPECT_EQ(gate.outOfOrder(), 1u);
}

// A forged stamp far in the future is refused and leaves no trace in the order either.
TEST(StampGate, ARefusedFutureStampLeavesNoTrace) {
  deckland_ros::StampGate gate(1.0, 0.2);
  std::string why;
  ASSERT_TRUE(gate.accept(ros::Time(99.9), ros::Time(100.0), &why)) << why;
  EXPECT_FALSE(gate.accept(ros::Time(4000000000.0), ros::Time(100.0), &why));
  EXPECT_NE(why.find("future"), std::string::npos) << why;
  EXPECT_EQ(gate.newest(), ros::Time(99.9));
  EXPECT_TRUE(gate.accept(ros::Time(100.0), ros::Time(100.01), &why)) << why;
  EXPECT_EQ(gate.inFuture(), 1u);
}

TEST(StampGate, OutOfOrderWithinTheToleranceWhenConfigured) {
  deckland_ros::StampGate strict(1.0, 0.2), tolerant(1.0, 0.2);
  tolerant.setReorderTolerance(0.05);
  std::string why;
  for (deckland_ros::StampGate* g : {&strict, &tolerant}) {
    ASSERT_TRUE(g->accept(ros::Time(100.0), ros::Time(100.0), &why)) << why;
  }
  EXPECT_FALSE(strict.accept(ros::Time(99.97), ros::Time(100.0), &why));
  EXPECT_TRUE(tolerant.accept(ros::Time(99.97), ros::Time(100.0), &why)) << why;  // 30 ms behind
  EXPECT_FALSE(tolerant.accept(ros::Time(99.9), ros::Time(100.0), &why));         // 100 ms
  EXPECT_NE(why.find("out of order"), std::string::npos) << why;
  EXPECT_EQ(tolerant.newest(), ros::Time(100.0));  // a late one does not move the newest back
  EXPECT_EQ(tolerant.accepted(), 2u);
  EXPECT_EQ(tolerant.outOfOrder(), 1u);
  // allowOutOfOrder: any stamp that passed the age check
  deckland_ros::StampGate any(1.0, 0.2);
  any.allowOutOfOrder(true);
  ASSERT_TRUE(any.accept(ros::Time(100.0), ros::Time(100.0), &why)) << why;
  EXPECT_TRUE(any.accept(ros::Time(99.2), ros::Time(100.0), &why)) << why;
  EXPECT_FALSE(any.accept(ros::Time(98.5), ros::Time(100.0), &why));  // too old still
}

// The clock going back (a bag played again, a simulator restarted) starts the order anew rather
// than refusing every message until the clock catches up with the newest stamp.
TEST(StampGate, ClockGoingBackStartsTheOrderAnew) {
  deckland_ros::StampGate gate(1.0, 0.2);
  std::string why;
  ASSERT_TRUE(gate.accept(ros::Time(500.0), ros::Time(500.0), &why)) << why;
  EXPECT_TRUE(gate.accept(ros::Time(10.0), ros::Time(10.0), &why)) << why;
  EXPECT_EQ(gate.clockResets(), 1u);
  EXPECT_EQ(gate.newest(), ros::Time(10.0));
  EXPECT_FALSE(gate.accept(ros::Time(9.9), ros::Time(10.0), &why));  // and the order holds again
  EXPECT_EQ(gate.outOfOrder(), 1u);
}

TEST(StampGate, ZeroStampsAreRefusedWhateverTheSettings) {
  deckland_ros::StampGate gate(1e9, 1e9);
  gate.allowOutOfOrder(true);
  std::string why;
  EXPECT_FALSE(gate.accept(ros::Time(), ros::Time(100.0), &why));
  EXPECT_NE(why.find("did not stamp"), std::string::npos) << why;
  EXPECT_EQ(gate.zero(), 1u);
  EXPECT_EQ(gate.rejected(), 1u);
  EXPECT_TRUE(gate.newest().isZero());
}
