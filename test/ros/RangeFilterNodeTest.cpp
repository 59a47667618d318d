// rostest: range_filter drops NaN, infinite, out-of-range and spiky readings, tracks the good
// ones, and reports stale when the readings stop.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Range.h>

#include <cmath>
#include <limits>
#include <optional>

#include "deckland/RelativeHeight.h"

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
  ros::Publisher pub = nh.advertise<sensor_msgs::Range>("range", 50);
  ros::Subscriber sub = nh.subscribe("relative_height", 50, &Listener::on, &l);
  for (int i = 0; i < 100 && (pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0); ++i) {
    ros::Duration(0.05).sleep();
  }
  ASSERT_GT(pub.getNumSubscribers(), 0u);

  sensor_msgs::Range r;
  r.header.frame_id = "rangefinder";
  r.radiation_type = sensor_msgs::Range::ULTRASOUND;
  r.min_range = 0.02f;
  r.max_range = 4.0f;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // 3 s at 30 Hz of a height descending at 0.2 m/s from 2 m, every 7th reading bad in turn.
  const double bad[] = {nan, inf, 0.0, 4.0, 3.5, -1.0};
  ros::Rate rate(30);
  double truth = 2.0;
  for (int k = 0; k < 90 && ros::ok(); ++k) {
    truth = 2.0 - 0.2 * k / 30.0;
    r.header.stamp = ros::Time::now();
    r.range = static_cast<float>(k % 7 == 3 ? bad[(k / 7) % 6] : truth);
    pub.publish(r);
    ros::spinOnce();
    rate.sleep();
  }
  ros::Duration(0.1).sleep();
  ros::spinOnce();
  ASSERT_TRUE(l.last.has_value());
  EXPECT_GT(l.count, 60);
  EXPECT_TRUE(l.last->valid);
  EXPECT_FALSE(l.last->stale);
  EXPECT_NEAR(l.last->height_m, truth, 0.05);
  EXPECT_NEAR(l.last->vertical_velocity_mps, -0.2, 0.15);

  // Readings stop: the estimate turns stale (published by the node's timer).
  ros::Duration(1.0).sleep();
  ros::spinOnce();
  EXPECT_TRUE(l.last->stale);
  EXPECT_FALSE(l.last->valid);

  // Messages from the past or far ahead are dropped: the estimate stays stale.
  r.header.stamp = ros::Time::now() - ros::Duration(5.0);
  r.range = 1.0f;
  pub.publish(r);
  r.header.stamp = ros::Time::now() + ros::Duration(5.0);
  pub.publish(r);
  ros::Duration(0.3).sleep();
  ros::spinOnce();
  EXPECT_TRUE(l.last->stale);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_range_filter_node");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
