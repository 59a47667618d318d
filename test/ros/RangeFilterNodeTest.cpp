// rostest: range_filter drops NaN, infinite, out-of-range and spiky readings, tracks the good
// ones, and reports stale when the readings stop. Waits are on messages with known stamps (with a
// long timeout); the truth follows the stamps, so a slow machine changes nothing.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Range.h>

#include <cmath>
#include <limits>
#include <optional>

#include "deckland/RelativeHeight.h"
#include "ros_test_util.h"

namespace {

struct Listener {
  std::optional<deckland::RelativeHeight> last;
  int count = 0;
  void on(const deckland::RelativeHeight::ConstPtr& m) {
    last = *m;
    ++count;
  }
};

TEST(RangeFilterNode, FiltersGoodReadingsAndSurvivesBadOnes) {
  ros::NodeHandle nh;
  Listener l;
  ros::Publisher pub = nh.advertise<sensor_msgs::Range>("range", 100);
  ros::Subscriber sub = nh.subscribe("relative_height", 100, &Listener::on, &l);
  ASSERT_TRUE(deckland_test::waitForSubscriber(pub));
  ASSERT_TRUE(deckland_test::waitForPublisher(sub));

  sensor_msgs::Range r = deckland_test::ultrasoundRange();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // 90 readings at about 30 Hz of a height descending at 0.2 m/s from 2 m (truth from each
  // reading's own stamp), every 7th reading bad in turn.
  const double bad[] = {nan, inf, 0.0, 4.0, 3.5, -1.0};
  ros::Rate rate(30);
  const ros::Time t0 = ros::Time::now();
  ros::Time stamp;
  double truth = 2.0;
  for (int k = 0; k < 90 && ros::ok(); ++k) {
    stamp = ros::Time::now();
    truth = 2.0 - 0.2 * (stamp - t0).toSec();
    r.header.stamp = stamp;
    r.range = static_cast<float>(k % 7 == 3 ? bad[(k / 7) % 6] : truth);
    pub.publish(r);
    ros::spinOnce();
    rate.sleep();
  }
  // The estimate of the last reading (the node publishes one per reading that passes its stamp
  // gate).
  ASSERT_TRUE(deckland_test::waitFor(
      [&] { return l.last && deckland_test::sameStamp(l.last->header.stamp, stamp); }));
  EXPECT_GT(l.count, 60);  // one per reading, of 90 (a message, not a rate)
  EXPECT_TRUE(l.last->valid);
  EXPECT_FALSE(l.last->stale);
  EXPECT_NEAR(l.last->height_m, truth, 0.05);
  EXPECT_NEAR(l.last->vertical_velocity_mps, -0.2, 0.15);
  // The velocity is of the last accepted reading (this one), and its height is given.
  EXPECT_TRUE(deckland_test::sameStamp(l.last->velocity_stamp, stamp));
  EXPECT_NEAR(l.last->reading_height_m, truth, 0.05);

  // Readings stop: the estimate turns stale (published by the node's timer).
  ASSERT_TRUE(deckland_test::waitFor([&] { return l.last->stale; }));
  EXPECT_FALSE(l.last->valid);

  // Messages from the past or far ahead are dropped: the estimate stays stale. The NaN reading
  // after them passes the stamp gate, is refused by the filter and makes the node publish: its
  // estimate, with its stamp, comes after the other two were handled.
  r.range = 1.0f;
  r.header.stamp = ros::Time::now() - ros::Duration(30.0);  // max_age_s is 10 s here
  pub.publish(r);
  r.header.stamp = ros::Time::now() + ros::Duration(30.0);
  pub.publish(r);
  r.header.stamp = ros::Time::now();
  r.range = std::numeric_limits<float>::quiet_NaN();
  pub.publish(r);
  const ros::Time probe = r.header.stamp;
  ASSERT_TRUE(deckland_test::waitFor(
      [&] { return deckland_test::sameStamp(l.last->header.stamp, probe); }));
  EXPECT_TRUE(l.last->stale);
  EXPECT_FALSE(l.last->valid);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_range_filter_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
