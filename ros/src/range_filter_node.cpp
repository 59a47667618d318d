// range_filter: the paper's range Kalman filter (eq. (2)) as a node.
//   sub  range (sensor_msgs/Range), odometry (nav_msgs/Odometry: the vehicle's state estimate)
//   pub  relative_height (deckland/RelativeHeight, stamped with the capture time of its reading)
// Each reading is applied at its header stamp (its capture time) against the vehicle's state then
// (deckland/estimation/latency.h): with landing.latency.compensation the filter tracks the deck
// height in the world and publishes the relative height at the capture time, which the landing node
// brings to its control time; out-of-order readings within latency.reorder_window_s are re-ordered.
// Bad readings (NaN, out of range, spikes, stale or out-of-order stamps) are dropped and counted;
// when readings stop, the published estimate turns stale (the landing node's safe action).
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "deckland/guidance/params.h"
#include "deckland/input_error.h"
#include "deckland/estimation/latency.h"
#include "deckland/estimation/range_filter.h"
#include "deckland_ros/conversions.h"
#include "deckland_ros/node_util.h"

namespace deckland_ros {

class RangeFilterNode {
 public:
  RangeFilterNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), pnh_(pnh), gate_(1.0, 0.2), tf_listener_(tf_) {
    readParameters();
    filter_ = std::make_unique<deckland::CompensatedRangeFilter>(config_, latency_);
    pub_ = nh_.advertise<deckland::RelativeHeight>("relative_height", 10);
    sub_ = nh_.subscribe("range", 50, &RangeFilterNode::onRange, this, noDelay());
    odom_sub_ = nh_.subscribe("odometry", 50, &RangeFilterNode::onOdometry, this, noDelay());
    timer_ =
        nh_.createTimer(ros::Duration(1.0 / publish_rate_hz_), &RangeFilterNode::onTimer, this);
    diagnostics_.setHardwareID("rangefinder");
    diagnostics_.add(range_freq_);
    diagnostics_.add("range filter", this, &RangeFilterNode::diagnose);
  }

 private:
  void readParameters() {
    const std::string config_file = optionalString(pnh_, "landing_config", "");
    if (!config_file.empty()) {
      const deckland::LandingConfig landing = deckland::loadLandingConfig(config_file);
      config_ = landing.range_filter;
      latency_ = landing.latency;
    }
    world_frame_ = optionalString(pnh_, "world_frame", "map");
    base_frame_ = optionalString(pnh_, "base_frame", "base_link");
    publish_rate_hz_ = optionalDouble(pnh_, "stale_publish_rate_hz", 10.0, 0.1, 1000.0);
    gate_ = StampGate(optionalDouble(pnh_, "max_age_s", 1.0, 0.0, 60.0),
                      optionalDouble(pnh_, "max_future_s", 0.2, 0.0, 60.0));
    config_.validate();
    latency_.validate();
    gate_.allowOutOfOrder(latency_.reorder_window_s > 0.0);  // the filter re-orders and counts
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    if (!history_.add(fromMsg(*msg))) ++bad_odometry_;
  }

  void onRange(const sensor_msgs::Range::ConstPtr& msg) {
    range_freq_.tick();
    std::string why;
    if (!gate_.accept(msg->header.stamp, ros::Time::now(), &why)) {
      ROS_WARN_THROTTLE(2.0, "range_filter: dropped a range: %s", why.c_str());
      return;
    }
    const RangeReading r = fromMsg(*msg);
    // The vehicle's state at the capture time: from the odometry history when it covers it,
    // else (attitude only, enough without compensation) from tf at the header stamp.
    std::optional<deckland::VehicleState> at_capture;
    if (!history_.empty() && r.stamp_s >= history_.oldest().stamp_s)
      at_capture = history_.at(r.stamp_s);
    if (!at_capture && !latency_.compensation) {
      try {
        geometry_msgs::TransformStamped wTb =
            tf_.lookupTransform(world_frame_, base_frame_, msg->header.stamp);
        deckland::VehicleState s;
        s.stamp_s = r.stamp_s;
        tf2::fromMsg(wTb.transform.rotation, s.q_wb);
        at_capture = s;
      } catch (const tf2::TransformException&) {
        // no attitude: no tilt correction
      }
    }
    const deckland::RangeReject reject =
        filter_->update(r.stamp_s, r.range_m, at_capture ? &*at_capture : nullptr);
    no_state_run_ = reject == deckland::RangeReject::kNoState ? no_state_run_ + 1 : 0;
    if (no_state_run_ >= 10) {
      // latency.compensation (the default) filters the deck's height in the world: it needs the
      // vehicle's height at each reading's capture time. (Ten in a row: not the first reading or
      // two before the odometry starts.)
      ROS_WARN_THROTTLE(5.0,
                        "range_filter: reading refused: no vehicle state at its capture time "
                        "(latency.compensation needs nav_msgs/Odometry on %s covering the range's "
                        "stamps)",
                        odom_sub_.getTopic().c_str());
    } else if (reject != deckland::RangeReject::kNone &&
               reject != deckland::RangeReject::kNoState) {
      ROS_DEBUG("range_filter: reading %.3f m refused: %s", r.range_m,
                deckland::toString(reject).c_str());
    }
    publish(r.stamp_s, msg->header.frame_id);
  }

  void onTimer(const ros::TimerEvent&) {
    const double now = toSeconds(ros::Time::now());
    if (now - last_publish_s_ >= 1.0 / publish_rate_hz_) publish(now, frame_);
    diagnostics_.update();
  }

  void publish(double stamp_s, const std::string& frame) {
    if (!frame.empty()) frame_ = frame;
    pub_.publish(toMsg(filter_->estimate(stamp_s, history_), frame_));
    last_publish_s_ = stamp_s;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const auto& c = filter_->filter().counters();
    const auto e = filter_->estimate(toSeconds(ros::Time::now()), history_);
    if (e.stale && no_state_run_ > 0) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "stale: the last " + std::to_string(no_state_run_) +
                       " readings refused without a vehicle state (latency.compensation needs "
                       "odometry on " +
                       odom_sub_.getTopic() + ")");
    } else if (e.stale) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "stale: no good range reading");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "tracking");
    }
    stat.add("readings", c.readings);
    stat.add("accepted", c.accepted);
    stat.add("rejected not finite", c.not_finite);
    stat.add("rejected below min", c.below_min);
    stat.add("rejected above max", c.above_max);
    stat.add("rejected by the gate (spikes)", c.gated);
    stat.add("rejected tilted", c.tilted);
    stat.add("rejected out of order", c.out_of_order + gate_.outOfOrder());
    stat.add("dropped stamps too old", gate_.tooOld());
    stat.add("dropped stamps in the future", gate_.inFuture());
    stat.add("latency compensation", latency_.compensation ? "on" : "off");
    stat.add("re-ordered readings", filter_->counters().reordered);
    stat.add("rejected too late to re-order", filter_->counters().too_late);
    stat.add("rejected without a vehicle state", filter_->counters().no_state);
    stat.add("bad odometry", bad_odometry_);
  }

  ros::NodeHandle nh_, pnh_;
  deckland::RangeFilterConfig config_;
  deckland::LatencyConfig latency_;
  int no_state_run_ = 0;  ///< readings refused in a row for want of a vehicle state
  std::unique_ptr<deckland::CompensatedRangeFilter> filter_;
  deckland::StateHistory history_{2.0};
  std::uint64_t bad_odometry_ = 0;
  StampGate gate_;
  std::string world_frame_, base_frame_, frame_;
  double publish_rate_hz_ = 10.0;
  double last_publish_s_ = 0.0;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher pub_;
  ros::Subscriber sub_, odom_sub_;
  ros::Timer timer_;
  diagnostic_updater::Updater diagnostics_;
  double min_freq_ = 5.0, max_freq_ = 100.0;
  diagnostic_updater::FrequencyStatus range_freq_{
      diagnostic_updater::FrequencyStatusParam(&min_freq_, &max_freq_, 0.1, 10), "range input"};
};

}  // namespace deckland_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "range_filter");
  try {
    deckland_ros::RangeFilterNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    // A node that cannot start says why on stderr (rosconsole may not be up yet) and exits 1.
    std::cerr << "range_filter: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
