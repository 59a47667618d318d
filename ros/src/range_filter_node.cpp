// range_filter: the paper's range Kalman filter (eq. (2)) as a node.
//   sub  range (sensor_msgs/Range), odometry (nav_msgs/Odometry: the vehicle's state estimate)
//   pub  relative_height (deckland/RelativeHeight, stamped with the capture time of its reading)
// The node is deckland::RangeStage (deckland/estimation/range_stage.h), the same object
// LandingPipeline runs in-process: each reading is applied at its header stamp (its capture time)
// against the vehicle's state then, from the smoothed odometry (landing.state_estimate, as the
// landing node smooths it); with landing.latency.compensation the filter tracks the deck height in
// the world and publishes the relative height at the capture time, which the landing node brings
// to its control time; out-of-order readings within latency.reorder_window_s are re-ordered.
// Bad readings (NaN, out of range, spikes, stale or out-of-order stamps) are dropped and counted;
// when readings stop, the published estimate turns stale (the landing node's safe action).
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "deckland/guidance/params.h"
#include "deckland/input_error.h"
#include "deckland/estimation/range_stage.h"
#include "deckland_ros/conversions.h"
#include "deckland_ros/node_util.h"

namespace deckland_ros {

class RangeFilterNode {
 public:
  RangeFilterNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), pnh_(pnh), gate_(1.0, 0.2), odom_gate_(1.0, 0.2) {
    readParameters();
    stage_ = std::make_unique<deckland::RangeStage>(config_, 2.0);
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
    if (!config_file.empty()) config_ = deckland::loadLandingConfig(config_file);
    publish_rate_hz_ = optionalDouble(pnh_, "stale_publish_rate_hz", 10.0, 0.1, 1000.0);
    gate_ = StampGate(optionalDouble(pnh_, "max_age_s", 1.0, 0.0, 60.0),
                      optionalDouble(pnh_, "max_future_s", 0.2, 0.0, 60.0));
    config_.validate();
    gate_.allowOutOfOrder(config_.latency.reorder_window_s >
                          0.0);  // the filter re-orders and counts
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    std::string why;
    if (!odom_gate_.accept(msg->header.stamp, ros::Time::now(), &why)) {
      ROS_WARN_THROTTLE(2.0, "range_filter: dropped an odometry: %s", why.c_str());
      return;
    }
    deckland::VehicleState state;
    std::string error;
    if (!fromMsg(*msg, &state, &error) ||
        stage_->addVehicleState(state) != deckland::StateReject::kNone) {
      ++bad_odometry_;
    }
  }

  void onRange(const sensor_msgs::Range::ConstPtr& msg) {
    range_freq_.tick();
    std::string why;
    if (!gate_.accept(msg->header.stamp, ros::Time::now(), &why)) {
      ROS_WARN_THROTTLE(2.0, "range_filter: dropped a range: %s", why.c_str());
      return;
    }
    const RangeReading r = fromMsg(*msg);
    const deckland::RangeReject reject = stage_->addRange(r.stamp_s, r.range_m);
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
    pub_.publish(toMsg(stage_->estimateAt(stamp_s), frame_));
    last_publish_s_ = stamp_s;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const auto& c = stage_->filter().filter().counters();
    const auto e = stage_->estimateAt(toSeconds(ros::Time::now()));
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
    stat.add("dropped stamps zero", gate_.zero());
    stat.add("latency compensation", config_.latency.compensation ? "on" : "off");
    stat.add("re-ordered readings", stage_->filter().counters().reordered);
    stat.add("rejected too late to re-order", stage_->filter().counters().too_late);
    stat.add("rejected without a vehicle state", stage_->filter().counters().no_state);
    stat.add("bad odometry (not finite, bad quaternion, out of order)", bad_odometry_);
    stat.add("odometry dropped (stamps)", odom_gate_.rejected());
  }

  ros::NodeHandle nh_, pnh_;
  deckland::LandingConfig config_;
  int no_state_run_ = 0;  ///< readings refused in a row for want of a vehicle state
  std::unique_ptr<deckland::RangeStage> stage_;
  std::uint64_t bad_odometry_ = 0;
  StampGate gate_, odom_gate_;
  std::string frame_;
  double publish_rate_hz_ = 10.0;
  double last_publish_s_ = 0.0;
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
