// landing: missions and the landing state machine as a node, at a fixed control rate.
//   sub  pad_pose (PoseWithCovarianceStamped, camera frame), relative_height
//   (deckland/RelativeHeight),
//        odometry (nav_msgs/Odometry: the autopilot's local pose), approximate_pad
//        (geometry_msgs/PointStamped, optional: the vessel's GPS position in the world frame),
//        imu (sensor_msgs/Imu, optional: linear_acceleration = specific force in base_link) and
//        thrust (geometry_msgs/Vector3Stamped, optional: vector.z = the autopilot's collective
//        thrust relative to hover), read for landing.touchdown_confirmation: multi_sensor
//   pub  setpoint (PoseStamped), setpoint_velocity (TwistStamped, feed-forward), state
//        (deckland/LandingStatus), motor_cut (std_msgs/Bool, true only when the landing conditions
//        hold), state_marker (visualization_msgs/Marker: the state as text above the quad, in
//        base_link), track (nav_msgs/Path: the quad's track from the odometry, in the world frame)
// tf2 gives the camera mounting (base_link -> camera) and the vehicle's pose at each image's
// capture time (world -> base_link), so the pad is put into the world where it was seen. With
// landing.latency.compensation the relative height (stamped by range_filter with its reading's
// capture time) is brought to the control time with the vehicle's motion since then, from a
// history of the odometry (deckland::bringForward, deckland/estimation/latency.h).
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <message_filters/subscriber.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/Bool.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_listener.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "deckland/LandingStatus.h"
#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland/estimation/latency.h"
#include "deckland/estimation/pad_in_world.h"
#include "deckland/estimation/touchdown_detector.h"
#include "deckland_ros/conversions.h"
#include "deckland_ros/node_util.h"

namespace deckland_ros {

class LandingNode {
 public:
  LandingNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh), pnh_(pnh), pad_gate_(1.0, 0.2), range_gate_(1.0, 0.2), tf_listener_(tf_) {
    readParameters();
    sequencer_ = std::make_unique<deckland::MissionSequencer>(mission_, config_);
    smoother_ = std::make_unique<deckland::StateSmoother>(config_.state_estimate);
    setpoint_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("setpoint", 10);
    velocity_pub_ = nh_.advertise<geometry_msgs::TwistStamped>("setpoint_velocity", 10);
    state_pub_ = nh_.advertise<deckland::LandingStatus>("state", 10, true);
    cut_pub_ = nh_.advertise<std_msgs::Bool>("motor_cut", 1, true);
    marker_pub_ = nh_.advertise<visualization_msgs::Marker>("state_marker", 2);
    track_pub_ = nh_.advertise<nav_msgs::Path>("track", 1);
    track_.header.frame_id = world_frame_;
    // A pad pose waits (without blocking) until tf knows the vehicle's pose at its capture time.
    pad_sub_.subscribe(nh_, "pad_pose", 5);
    pad_filter_ =
        std::make_unique<tf2_ros::MessageFilter<geometry_msgs::PoseWithCovarianceStamped>>(
            pad_sub_, tf_, world_frame_, 10, nh_);
    pad_filter_->registerCallback(&LandingNode::onPad, this);
    range_sub_ = nh_.subscribe("relative_height", 10, &LandingNode::onRange, this, noDelay());
    odom_sub_ = nh_.subscribe("odometry", 20, &LandingNode::onOdometry, this, noDelay());
    approx_sub_ = nh_.subscribe("approximate_pad", 2, &LandingNode::onApproximatePad, this);
    touchdown_ = std::make_unique<deckland::TouchdownDetector>(config_.touchdown);
    imu_sub_ = nh_.subscribe("imu", 50, &LandingNode::onImu, this, noDelay());
    thrust_sub_ = nh_.subscribe("thrust", 20, &LandingNode::onThrust, this, noDelay());
    if (config_.landing.touchdown_confirmation == deckland::TouchdownConfirmation::kAuto) {
      ROS_INFO(
          "landing: touchdown confirmation auto: by range, accelerometer (%s) and thrust (%s) "
          "once both have been received, by the range alone (the paper's cut) before",
          imu_sub_.getTopic().c_str(), thrust_sub_.getTopic().c_str());
    } else if (multiSensor()) {
      ROS_INFO(
          "landing: touchdown confirmed by range, accelerometer (%s) and thrust (%s); without "
          "them the motor cut is vetoed",
          imu_sub_.getTopic().c_str(), thrust_sub_.getTopic().c_str());
    }
    if (trigger_ == "timer") {
      timer_ = nh_.createTimer(ros::Duration(1.0 / rate_hz_), &LandingNode::onTimer, this);
    }
    diagnostics_.setHardwareID("guidance");
    diagnostics_.add("landing", this, &LandingNode::diagnose);
    std_msgs::Bool cut;
    cut.data = false;
    cut_pub_.publish(cut);
  }

 private:
  void readParameters() {
    const std::string config_file = optionalString(pnh_, "landing_config", "");
    if (!config_file.empty()) config_ = deckland::loadLandingConfig(config_file);
    mission_ = deckland::loadMission(
        requiredFile(pnh_, "mission", "a mission file (docs/architecture.md format)"));
    rate_hz_ = optionalDouble(pnh_, "rate_hz", 30.0, 1.0, 500.0);
    vehicle_timeout_s_ = optionalDouble(pnh_, "vehicle_timeout_s", 0.5, 0.01, 10.0);
    // "timer": a control step every 1/rate_hz (the robot). "odometry": one step per odometry
    // message (lockstep with a simulator that publishes one odometry per control step).
    trigger_ = optionalString(pnh_, "trigger", "timer");
    if (trigger_ != "timer" && trigger_ != "odometry") {
      throw ParameterError("parameter " + pnh_.resolveName("trigger") + " = '" + trigger_ +
                           "': expected timer or odometry");
    }
    world_frame_ = optionalString(pnh_, "world_frame", "map");
    base_frame_ = optionalString(pnh_, "base_frame", "base_link");
    marker_height_m_ = optionalDouble(pnh_, "marker_height_m", 0.6, 0.0, 10.0);
    track_max_poses_ = optionalInt(pnh_, "track_max_poses", 3000, 0, 1000000);
    track_min_step_m_ = optionalDouble(pnh_, "track_min_step_m", 0.05, 0.0, 10.0);
    config_.validate();
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    const deckland::VehicleState s = fromMsg(*msg);
    if (!s.position_w.allFinite() || !s.velocity_w.allFinite() || !s.q_wb.coeffs().allFinite()) {
      ++bad_odometry_;
      return;
    }
    // Smoothed (landing.state_estimate) before anything uses it; an older stamp is dropped.
    if (!history_.empty() && !(s.stamp_s >= history_.newest().stamp_s)) {
      ++bad_odometry_;
      return;
    }
    const deckland::VehicleState smoothed = smoother_->smooth(s);
    vehicle_ = smoothed;
    history_.add(smoothed);
    extendTrack(*msg);
    if (trigger_ == "odometry") control(msg->header.stamp);
  }

  void onPad(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
    std::string why;
    if (!pad_gate_.accept(msg->header.stamp, ros::Time::now(), &why)) {
      ROS_WARN_THROTTLE(2.0, "landing: dropped a pad pose: %s", why.c_str());
      return;
    }
    // pad_detector publishes reliable estimates only.
    const deckland::PadEstimate est = fromMsg(*msg, true);
    try {
      const Eigen::Isometry3d bMc = tf2::transformToEigen(
          tf_.lookupTransform(base_frame_, msg->header.frame_id, ros::Time(0)));
      // No timeout: a blocking wait on sim time would stall a lockstep simulator.
      deckland::VehicleState at_capture =
          fromTransform(tf_.lookupTransform(world_frame_, base_frame_, msg->header.stamp));
      // The position from the smoothed odometry when it covers the capture (the same estimate
      // the tf carries, without its sample-to-sample noise): pad and vehicle in one frame.
      const double capture_s = msg->header.stamp.toSec();
      if (config_.state_estimate.position_tau_s > 0.0 && !history_.empty() &&
          capture_s >= history_.oldest().stamp_s && capture_s <= history_.newest().stamp_s) {
        if (const auto h = history_.at(capture_s)) at_capture.position_w = h->position_w;
      }
      pad_ = deckland::padInWorld(est, bMc, at_capture);
      pad_camera_ = est;
      bMc_ = bMc;
    } catch (const tf2::TransformException& e) {
      ++tf_failures_;
      ROS_WARN_THROTTLE(2.0, "landing: cannot place the pad in %s: %s", world_frame_.c_str(),
                        e.what());
    }
  }

  void onRange(const deckland::RelativeHeight::ConstPtr& msg) {
    std::string why;
    if (!range_gate_.accept(msg->header.stamp, ros::Time::now(), &why)) {
      ROS_WARN_THROTTLE(2.0, "landing: dropped a relative height: %s", why.c_str());
      return;
    }
    range_ = fromMsg(*msg);
  }

  void onApproximatePad(const geometry_msgs::PointStamped::ConstPtr& msg) {
    if (!std::isfinite(msg->point.x) || !std::isfinite(msg->point.y)) return;
    sequencer_->setApproximatePad(Eigen::Vector2d(msg->point.x, msg->point.y));
  }

  bool multiSensor() const {
    const auto mode = config_.landing.touchdown_confirmation;
    return mode == deckland::TouchdownConfirmation::kMultiSensor ||
           (mode == deckland::TouchdownConfirmation::kAuto && touchdown_->imuCount() > 0 &&
            touchdown_->thrustCount() > 0);
  }
  void onImu(const sensor_msgs::Imu::ConstPtr& msg) {
    const Eigen::Vector3d f(msg->linear_acceleration.x, msg->linear_acceleration.y,
                            msg->linear_acceleration.z);
    if (!touchdown_->addImu(toSeconds(msg->header.stamp), f)) ++bad_imu_;
  }
  void onThrust(const geometry_msgs::Vector3Stamped::ConstPtr& msg) {
    if (!touchdown_->addThrust(toSeconds(msg->header.stamp), msg->vector.z)) ++bad_thrust_;
  }

  void onTimer(const ros::TimerEvent&) { control(ros::Time::now()); }

  // One control step. `trigger` is the time of what triggered it (the timer, or the odometry
  // message in lockstep, which may be ahead of this node's view of /clock).
  void control(const ros::Time& trigger) {
    const ros::Time now_ros = std::max(ros::Time::now(), trigger);
    const double now = toSeconds(now_ros);
    diagnostics_.update();
    deckland::LandingStatus state_msg;
    state_msg.header.stamp = now_ros;
    if (!vehicle_ || now - vehicle_->stamp_s > vehicle_timeout_s_) {
      // Without a fresh state estimate the vehicle must not be steered: no setpoint goes out, so
      // the autopilot falls back to its own hold (PX4's offboard-loss failsafe).
      ++no_vehicle_steps_;
      ROS_WARN_THROTTLE(2.0, "landing: no fresh odometry: not sending setpoints");
      state_msg.state = last_state_.empty() ? "waiting" : last_state_;
      state_msg.reason = "no fresh odometry";
      state_pub_.publish(state_msg);
      publishMarker(state_msg, now, false);
      return;
    }
    deckland::GuidanceInput in;
    in.stamp_s = now;
    in.vehicle = *vehicle_;
    in.pad = pad_;
    in.pad_camera = pad_camera_;
    in.bMc = bMc_;
    in.range = range_;
    if (now - range_.stamp_s > config_.range_filter.stale_timeout_s) {
      in.range.stale = true;  // the range filter's last word is too old to vouch for
      in.range.valid = false;
    } else if (config_.latency.compensation) {
      const auto at_capture = history_.at(range_.stamp_s);
      const auto at_now = history_.at(now);
      if (at_capture && at_now && range_.stamp_s >= history_.oldest().stamp_s) {
        in.range = deckland::bringForward(in.range, *at_capture, *at_now, now,
                                          config_.latency.max_forward_s);
      }
    }
    in.touchdown = touchdown_->evidence(now);
    touchdown_available_ = in.touchdown.available();
    if (multiSensor() && !touchdown_available_) {
      ROS_WARN_THROTTLE(5.0,
                        "landing: touchdown_confirmation multi_sensor, but %s: a motor cut "
                        "would be vetoed",
                        in.touchdown.describe().c_str());
    }
    const deckland::MissionOutput out = sequencer_->step(in);
    if (smoother_->velocityMissing() || sequencer_->landing().gustFeedForward().velocityMissing()) {
      ROS_WARN_THROTTLE(5.0,
                        "landing: the odometry's velocity reads exactly zero while its position "
                        "moves (twist not filled?): the position is not smoothed "
                        "(state_estimate.position_tau_s) and gust_ff feeds nothing forward");
    }
    setpoint_pub_.publish(toPoseMsg(out.setpoint, world_frame_));
    velocity_pub_.publish(toTwistMsg(out.setpoint, world_frame_));
    if (out.setpoint.motor_cut && !cut_sent_) {
      std_msgs::Bool cut;
      cut.data = true;
      cut_pub_.publish(cut);
      cut_sent_ = true;
      ROS_INFO("landing: motor cut requested");
    }
    state_msg.state = out.phase;
    state_msg.reason = out.landing ? out.guidance.reason : "mission task " + out.phase;
    state_msg.since_s = out.landing ? out.guidance.since_s : 0.0;
    state_msg.aborts = out.landing ? out.guidance.aborts : 0;
    state_msg.gave_up = out.landing && out.guidance.gave_up;
    last_state_ = out.phase;
    state_pub_.publish(state_msg);
    publishMarker(state_msg, now, true);
  }

  // The state for rviz: text above the quad in base_link (state, relative height, aborts).
  void publishMarker(const deckland::LandingStatus& status, double now, bool steering) {
    if (marker_pub_.getNumSubscribers() == 0) return;
    deckland::RangeEstimate height = range_;
    if (now - range_.stamp_s > config_.range_filter.stale_timeout_s) height.stale = true;
    marker_pub_.publish(boost::make_shared<visualization_msgs::Marker>(
        toMarker(status, &height, steering, base_frame_, marker_height_m_)));
  }

  // The quad's track: a pose every track_min_step_m of travel, the latest track_max_poses.
  // (track_.header.stamp: when it was last published)
  void extendTrack(const nav_msgs::Odometry& odom) {
    if (track_max_poses_ == 0) return;
    geometry_msgs::PoseStamped p;
    p.header = odom.header;
    p.header.frame_id = world_frame_;
    p.pose = odom.pose.pose;
    bool moved = track_.poses.empty();
    if (!moved) {
      const auto& q = track_.poses.back().pose.position;
      const double dx = p.pose.position.x - q.x, dy = p.pose.position.y - q.y,
                   dz = p.pose.position.z - q.z;
      moved = std::sqrt(dx * dx + dy * dy + dz * dz) >= track_min_step_m_;
    }
    if (moved) track_.poses.push_back(p);
    if (track_.poses.size() > static_cast<std::size_t>(track_max_poses_)) {
      track_.poses.erase(track_.poses.begin(),
                         track_.poses.begin() + (track_.poses.size() - track_max_poses_));
    }
    // The whole path goes out at most twice a second (ROS time), and only to a listener.
    if (track_pub_.getNumSubscribers() > 0 &&
        std::abs((odom.header.stamp - track_.header.stamp).toSec()) >= 0.5) {
      track_.header.stamp = odom.header.stamp;
      track_pub_.publish(track_);
    }
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const bool touchdown_warn = multiSensor() && !touchdown_available_;
    stat.summary(no_vehicle_steps_ > 0 || touchdown_warn ? diagnostic_msgs::DiagnosticStatus::WARN
                                                         : diagnostic_msgs::DiagnosticStatus::OK,
                 last_state_.empty() ? "waiting" : last_state_);
    stat.add("touchdown confirmation", deckland::toString(config_.landing.touchdown_confirmation));
    stat.add("touchdown confirmed by", multiSensor() ? "range, accelerometer and thrust" : "range");
    stat.add("touchdown evidence available (imu and thrust fresh)", touchdown_available_);
    stat.add("imu samples", touchdown_->imuCount());
    stat.add("thrust samples", touchdown_->thrustCount());
    stat.add("imu/thrust samples refused (NaN, out of order, out of range)",
             bad_imu_ + bad_thrust_);
    stat.add("steps without fresh odometry", no_vehicle_steps_);
    stat.add("bad odometry messages", bad_odometry_);
    stat.add("pad poses that could not be placed (tf)", tf_failures_);
    stat.add("pad poses dropped (stamps)", pad_gate_.rejected());
    stat.add("relative heights dropped (stamps)", range_gate_.rejected());
  }

  ros::NodeHandle nh_, pnh_;
  deckland::LandingConfig config_;
  deckland::Mission mission_;
  std::unique_ptr<deckland::MissionSequencer> sequencer_;
  double rate_hz_ = 30.0, vehicle_timeout_s_ = 0.5;
  std::string trigger_ = "timer", world_frame_, base_frame_, last_state_;
  double marker_height_m_ = 0.6, track_min_step_m_ = 0.05;
  int track_max_poses_ = 3000;
  nav_msgs::Path track_;
  std::optional<deckland::VehicleState> vehicle_;
  deckland::StateHistory history_{2.0};  ///< odometry, to bring measurements to the control time
  std::unique_ptr<deckland::StateSmoother> smoother_;  ///< landing.state_estimate
  deckland::PadObservation pad_;
  std::optional<deckland::PadEstimate> pad_camera_;
  Eigen::Isometry3d bMc_ = Eigen::Isometry3d::Identity();
  deckland::RangeEstimate range_;
  bool cut_sent_ = false;
  StampGate pad_gate_, range_gate_;
  std::uint64_t no_vehicle_steps_ = 0, bad_odometry_ = 0, tf_failures_ = 0;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  ros::Publisher setpoint_pub_, velocity_pub_, state_pub_, cut_pub_, marker_pub_, track_pub_;
  message_filters::Subscriber<geometry_msgs::PoseWithCovarianceStamped> pad_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<geometry_msgs::PoseWithCovarianceStamped>> pad_filter_;
  ros::Subscriber range_sub_, odom_sub_, approx_sub_, imu_sub_, thrust_sub_;
  std::unique_ptr<deckland::TouchdownDetector> touchdown_;
  bool touchdown_available_ = false;
  std::uint64_t bad_imu_ = 0, bad_thrust_ = 0;
  ros::Timer timer_;
  diagnostic_updater::Updater diagnostics_;
};

}  // namespace deckland_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "landing");
  try {
    deckland_ros::LandingNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    // A node that cannot start says why on stderr (rosconsole may not be up yet) and exits 1.
    std::cerr << "landing: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
