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
  EXPECT_FALSE(gate.accept(ros::Time(), now, &why));  // zero: counted out of order
  EXPECT_NE(why.find("zero"), std::string::npos) << why;
  EXPECT_TRUE(gate.accept(ros::Time(100.1), now, &why));  // a little ahead is fine
  EXPECT_EQ(gate.accepted(), 3u);
  EXPECT_EQ(gate.tooOld(), 2u);
  EXPECT_EQ(gate.inFuture(), 1u);
  EXPECT_EQ(gate.outOfOrder(), 2u);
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
