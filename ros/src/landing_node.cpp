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
//   with ~autopilot mavros also (deckland_ros/mavros_link.h): pub setpoint_raw
//        (mavros_msgs/PositionTarget), sub mavros_state (mavros_msgs/State), srv set_mode,
//        cmd/arming, cmd/command; the mission runs only in OFFBOARD and armed
// The node is deckland::GuidanceChain (deckland/guidance_chain.h), the same object LandingPipeline
// runs in-process: the odometry is smoothed and kept in its history (landing.state_estimate), each
// pad pose is put into the world with the vehicle's pose at the image's capture time from that
// history, and each relative height (stamped by range_filter with its reading's capture time) is
// brought to the control time with the vehicle's motion since then (landing.latency.compensation).
// tf gives only the camera's mounting (base_link -> the pad pose's frame, static); with
// ~publish_tf the node publishes world -> base_link from the odometry for rviz and other nodes.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/Bool.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "deckland/LandingStatus.h"
#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland/guidance_chain.h"
#include "deckland_ros/conversions.h"
#include "deckland_ros/mavros_link.h"
#include "deckland_ros/node_util.h"

namespace deckland_ros {

class LandingNode {
 public:
  LandingNode(ros::NodeHandle nh, ros::NodeHandle pnh)
      : nh_(nh),
        pnh_(pnh),
        pad_gate_(1.0, 0.2),
        range_gate_(1.0, 0.2),
        odom_gate_(1.0, 0.2),
        imu_gate_(1.0, 0.2),
        thrust_gate_(1.0, 0.2),
        approx_gate_(5.0, 0.2),
        tf_listener_(tf_) {
    readParameters();
    chain_ = std::make_unique<deckland::GuidanceChain>(mission_, chain_config_);
    if (autopilot_ == "mavros") {
      link_ = std::make_unique<MavrosLink>(nh_, pnh_);
      const std::string output = optionalString(pnh_, "setpoint_output", "raw");
      if (output == "position") {
        ROS_WARN(
            "landing: setpoint_output position: the autopilot gets the position setpoint only; "
            "the velocity feed-forward of heave compensation, pad tracking and the calm window is "
            "lost (setpoint_raw carries it)");
      } else if (output != "raw") {
        throw ParameterError("parameter " + pnh_.resolveName("setpoint_output") + " = '" + output +
                             "': expected raw or position");
      }
    }
    setpoint_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("setpoint", 10);
    velocity_pub_ = nh_.advertise<geometry_msgs::TwistStamped>("setpoint_velocity", 10);
    state_pub_ = nh_.advertise<deckland::LandingStatus>("state", 10, true);
    cut_pub_ = nh_.advertise<std_msgs::Bool>("motor_cut", 1, true);
    marker_pub_ = nh_.advertise<visualization_msgs::Marker>("state_marker", 2);
    track_pub_ = nh_.advertise<nav_msgs::Path>("track", 1);
    if (landing_target_) {
      target_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("landing_target", 5);
    }
    track_.header.frame_id = world_frame_;
    pad_sub_ = nh_.subscribe("pad_pose", 5, &LandingNode::onPad, this);
    range_sub_ = nh_.subscribe("relative_height", 10, &LandingNode::onRange, this, noDelay());
    odom_sub_ = nh_.subscribe("odometry", 20, &LandingNode::onOdometry, this, noDelay());
    approx_sub_ = nh_.subscribe("approximate_pad", 2, &LandingNode::onApproximatePad, this);
    imu_sub_ = nh_.subscribe("imu", 50, &LandingNode::onImu, this, noDelay());
    thrust_sub_ = nh_.subscribe("thrust", 20, &LandingNode::onThrust, this, noDelay());
    if (landingConfig().landing.touchdown_confirmation == deckland::TouchdownConfirmation::kAuto) {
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
  const deckland::LandingConfig& landingConfig() const { return chain_config_.landing; }

  void readParameters() {
    const std::string config_file = optionalString(pnh_, "landing_config", "");
    if (!config_file.empty()) chain_config_.landing = deckland::loadLandingConfig(config_file);
    mission_ = deckland::loadMission(
        requiredFile(pnh_, "mission", "a mission file (docs/architecture.md format)"));
    rate_hz_ = optionalDouble(pnh_, "rate_hz", 30.0, 1.0, 500.0);
    chain_config_.vehicle_timeout_s = optionalDouble(pnh_, "vehicle_timeout_s", 0.5, 0.01, 10.0);
    // "timer": a control step every 1/rate_hz (the robot). "odometry": one step per odometry
    // message (lockstep with a simulator that publishes one odometry per control step).
    trigger_ = optionalString(pnh_, "trigger", "timer");
    if (trigger_ != "timer" && trigger_ != "odometry") {
      throw ParameterError("parameter " + pnh_.resolveName("trigger") + " = '" + trigger_ +
                           "': expected timer or odometry");
    }
    world_frame_ = optionalString(pnh_, "world_frame", "map");
    base_frame_ = optionalString(pnh_, "base_frame", "base_link");
    publish_tf_ = optionalBool(pnh_, "publish_tf", false);
    // The pad's pose in the world for PX4's precision landing (MAVROS's landing_target plugin).
    landing_target_ = optionalBool(pnh_, "landing_target", false);
    // "direct": setpoints always (a simulator or an autopilot bridge that follows them);
    // "mavros": also setpoint_raw, and only commanding in OFFBOARD and armed (mavros_link.h).
    autopilot_ = optionalString(pnh_, "autopilot", "direct");
    if (autopilot_ != "direct" && autopilot_ != "mavros") {
      throw ParameterError("parameter " + pnh_.resolveName("autopilot") + " = '" + autopilot_ +
                           "': expected direct or mavros");
    }
    marker_height_m_ = optionalDouble(pnh_, "marker_height_m", 0.6, 0.0, 10.0);
    track_max_poses_ = optionalInt(pnh_, "track_max_poses", 3000, 0, 1000000);
    track_min_step_m_ = optionalDouble(pnh_, "track_min_step_m", 0.05, 0.0, 10.0);
    chain_config_.validate();
  }

  // Every input passes a stamp gate against this node's clock (too old, from the future, out of
  // order: dropped and counted) before it reaches the chain.
  bool gate(StampGate& g, const ros::Time& stamp, const char* what) {
    std::string why;
    if (g.accept(stamp, ros::Time::now(), &why)) return true;
    ROS_WARN_THROTTLE(2.0, "landing: dropped %s: %s", what, why.c_str());
    return false;
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    if (!gate(odom_gate_, msg->header.stamp, "an odometry")) return;
    deckland::VehicleState state;
    std::string error;
    if (!fromMsg(*msg, &state, &error)) {
      ++bad_messages_;
      ROS_WARN_THROTTLE(2.0, "landing: refused an odometry: %s", error.c_str());
      return;
    }
    if (chain_->addVehicleState(state) != deckland::StateReject::kNone) return;
    publishLandingTarget();  // a pad pose that waited for this odometry may be placed now
    if (publish_tf_) {
      tf_broadcaster_.sendTransform(
          toTransform(chain_->vehicle().newest(), world_frame_, base_frame_));
    }
    extendTrack(*msg);
    if (trigger_ == "odometry") control(msg->header.stamp);
  }

  void onPad(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
    if (!gate(pad_gate_, msg->header.stamp, "a pad pose")) return;
    // The camera's mounting: static, so the latest transform serves every image.
    Eigen::Isometry3d bMc;
    try {
      bMc = tf2::transformToEigen(
          tf_.lookupTransform(base_frame_, msg->header.frame_id, ros::Time(0)));
    } catch (const tf2::TransformException& e) {
      ++pads_without_mounting_;
      ROS_WARN_THROTTLE(2.0, "landing: cannot place the pad: no camera mounting %s -> %s: %s",
                        base_frame_.c_str(), msg->header.frame_id.c_str(), e.what());
      return;
    }
    // pad_detector publishes reliable estimates only.
    deckland::PadEstimate estimate;
    std::string error;
    if (!fromMsg(*msg, true, &estimate, &error)) {
      ++bad_messages_;
      ROS_WARN_THROTTLE(2.0, "landing: refused a pad pose: %s", error.c_str());
      return;
    }
    const deckland::PadPlacement placed = chain_->addPadEstimate(estimate, bMc);
    publishLandingTarget();
    if (placed != deckland::PadPlacement::kPlaced && placed != deckland::PadPlacement::kPending) {
      ROS_WARN_THROTTLE(2.0, "landing: cannot place the pad in %s: %s", world_frame_.c_str(),
                        deckland::toString(placed).c_str());
    }
  }

  // Each newly placed pad in the world for PX4's precision landing (~landing_target).
  void publishLandingTarget() {
    const deckland::PadObservation& o = chain_->lastObservation();
    if (!landing_target_ || !o.valid || o.stamp_s <= last_target_stamp_s_) return;
    last_target_stamp_s_ = o.stamp_s;
    geometry_msgs::PoseStamped target;
    target.header.stamp = toRosTime(o.stamp_s);  // the image's capture
    target.header.frame_id = world_frame_;
    target.pose.position.x = o.position_w.x();
    target.pose.position.y = o.position_w.y();
    target.pose.position.z = o.position_w.z();
    target.pose.orientation.z = std::sin(0.5 * o.yaw_rad);
    target.pose.orientation.w = std::cos(0.5 * o.yaw_rad);
    target_pub_.publish(target);
  }

  void onRange(const deckland::RelativeHeight::ConstPtr& msg) {
    if (!gate(range_gate_, msg->header.stamp, "a relative height")) return;
    const deckland::RangeEstimate height = fromMsg(*msg);
    // A valid estimate is finite; an invalid one is taken as it came (it says the range is out).
    if (height.valid && (!std::isfinite(height.height_m) || !std::isfinite(height.velocity_mps))) {
      ++bad_messages_;
      return;
    }
    chain_->addRelativeHeight(height);
  }

  void onApproximatePad(const geometry_msgs::PointStamped::ConstPtr& msg) {
    if (!gate(approx_gate_, msg->header.stamp, "an approximate pad position")) return;
    if (!std::isfinite(msg->point.x) || !std::isfinite(msg->point.y)) {
      ++bad_approximate_pad_;
      return;
    }
    chain_->setApproximatePad(Eigen::Vector2d(msg->point.x, msg->point.y));
  }

  bool multiSensor() const {
    const auto mode = landingConfig().landing.touchdown_confirmation;
    const auto& td = chain_->touchdownDetector();
    return mode == deckland::TouchdownConfirmation::kMultiSensor ||
           (mode == deckland::TouchdownConfirmation::kAuto && td.imuCount() > 0 &&
            td.thrustCount() > 0);
  }
  void onImu(const sensor_msgs::Imu::ConstPtr& msg) {
    if (!gate(imu_gate_, msg->header.stamp, "an IMU sample")) return;
    const Eigen::Vector3d f(msg->linear_acceleration.x, msg->linear_acceleration.y,
                            msg->linear_acceleration.z);
    if (!chain_->addImu(toSeconds(msg->header.stamp), f)) ++bad_imu_;
  }
  void onThrust(const geometry_msgs::Vector3Stamped::ConstPtr& msg) {
    if (!gate(thrust_gate_, msg->header.stamp, "a thrust")) return;
    if (!chain_->addThrust(toSeconds(msg->header.stamp), msg->vector.z)) ++bad_thrust_;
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
    // (After the motor cut the landing is over: a disarmed vehicle is not a pilot's takeover.)
    if (link_ && !cut_sent_ && !commanding(now, now_ros, state_msg)) return;
    const std::optional<deckland::MissionOutput> out = chain_->step(now);
    if (!out) {
      // Without a fresh state estimate the vehicle must not be steered: no setpoint goes out, so
      // the autopilot falls back to its own hold (PX4's offboard-loss failsafe).
      ROS_WARN_THROTTLE(2.0, "landing: no fresh odometry: not sending setpoints");
      state_msg.state = last_state_.empty() ? "waiting" : last_state_;
      state_msg.reason = "no fresh odometry";
      state_pub_.publish(state_msg);
      publishMarker(state_msg, now, false);
      return;
    }
    touchdown_available_ = chain_->touchdownDetector().evidence(now).available();
    if (multiSensor() && !touchdown_available_) {
      ROS_WARN_THROTTLE(5.0,
                        "landing: touchdown_confirmation multi_sensor, but %s: a motor cut "
                        "would be vetoed",
                        chain_->touchdownDetector().evidence(now).describe().c_str());
    }
    if (chain_->vehicleVelocityMissing()) {
      ROS_WARN_THROTTLE(5.0,
                        "landing: the odometry's velocity reads exactly zero while its position "
                        "moves (twist not filled?): the position is not smoothed "
                        "(state_estimate.position_tau_s) and gust_ff feeds nothing forward");
    }
    publishSetpoint(out->setpoint, now_ros);
    if (out->setpoint.motor_cut && !cut_sent_) {
      std_msgs::Bool cut;
      cut.data = true;
      cut_pub_.publish(cut);
      cut_sent_ = true;
      ROS_INFO("landing: motor cut requested");
      if (link_) link_->cutMotors();
    }
    if (link_ && out->landing && out->guidance.hand_back != deckland::HandBack::kNone) {
      link_->handBack(std::string(deckland::toString(out->guidance.hand_back)) + ": " +
                      out->guidance.reason);
    }
    state_msg.state = out->phase;
    state_msg.reason = out->landing ? out->guidance.reason : "mission task " + out->phase;
    state_msg.since_s = out->landing ? out->guidance.since_s : 0.0;
    state_msg.aborts = out->landing ? out->guidance.aborts : 0;
    state_msg.gave_up = out->landing && out->guidance.gave_up;
    last_state_ = out->phase;
    state_pub_.publish(state_msg);
    publishMarker(state_msg, now, true);
  }

  void publishSetpoint(const deckland::Setpoint& sp, const ros::Time& stamp) {
    setpoint_pub_.publish(toPoseMsg(sp, world_frame_));
    velocity_pub_.publish(toTwistMsg(sp, world_frame_));
    if (link_) link_->publish(sp, stamp);
  }

  // With MAVROS: true when the autopilot follows (OFFBOARD, armed). Otherwise the mission does
  // not step: a hold setpoint at the vehicle's pose streams (PX4 takes OFFBOARD only over a
  // stream, and the pilot can hand back to it), and the state says waiting or paused. Back in
  // OFFBOARD after a pause, the landing resumes from a safe state.
  bool commanding(double now, const ros::Time& now_ros, deckland::LandingStatus& state_msg) {
    const Authority a = link_->update(now);
    if (a == Authority::kCommanding) {
      if (link_->gate().resumed()) {
        chain_->resumeAfterInterruption("offboard mode entered again");
      }
      return true;
    }
    const deckland::VehicleTrack& track = chain_->vehicle();
    const bool fresh =
        !track.empty() && now - track.newest().stamp_s <= chain_config_.vehicle_timeout_s;
    if (fresh) {
      deckland::Setpoint hold;
      hold.stamp_s = now;
      hold.position_w = track.newest().position_w;
      const Eigen::Vector3d x_w = track.newest().q_wb * Eigen::Vector3d::UnitX();
      hold.yaw_rad = std::atan2(x_w.y(), x_w.x());
      publishSetpoint(hold, now_ros);
    }
    state_msg.state = toString(a);
    state_msg.reason = fresh ? link_->gate().why() : "no fresh odometry";
    state_pub_.publish(state_msg);
    publishMarker(state_msg, now, false);
    return false;
  }

  // The state for rviz: text above the quad in base_link (state, relative height, aborts).
  void publishMarker(const deckland::LandingStatus& status, double now, bool steering) {
    if (marker_pub_.getNumSubscribers() == 0) return;
    const deckland::RangeEstimate height = chain_->rangeAt(now);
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
    const deckland::GuidanceChainCounters& c = chain_->counters();
    const std::uint64_t pads_not_placed =
        pads_without_mounting_ + c.pads_without_state + c.pads_invalid;
    stat.summary(c.steps_without_state > 0 || touchdown_warn || pads_not_placed > 0
                     ? diagnostic_msgs::DiagnosticStatus::WARN
                     : diagnostic_msgs::DiagnosticStatus::OK,
                 last_state_.empty() ? "waiting" : last_state_);
    stat.add("touchdown confirmation",
             deckland::toString(landingConfig().landing.touchdown_confirmation));
    stat.add("touchdown confirmed by", multiSensor() ? "range, accelerometer and thrust" : "range");
    stat.add("touchdown evidence available (imu and thrust fresh)", touchdown_available_);
    stat.add("imu samples", chain_->touchdownDetector().imuCount());
    stat.add("thrust samples", chain_->touchdownDetector().thrustCount());
    stat.add("imu/thrust samples refused (NaN, out of order, out of range)",
             bad_imu_ + bad_thrust_);
    stat.add("steps without fresh odometry", c.steps_without_state);
    stat.add("odometry refused (not finite, out of order)", c.states_refused);
    stat.add("pad poses not placed: no camera mounting (tf)", pads_without_mounting_);
    stat.add("pad poses not placed: no odometry at their capture time", c.pads_without_state);
    stat.add("pad poses not placed: not finite", c.pads_invalid);
    stat.add("relative heights refused (older than the last)", c.heights_refused);
    stat.add("approximate pad positions refused (not finite)", bad_approximate_pad_);
    stat.add("messages refused (not finite, bad quaternion or covariance)", bad_messages_);
    stat.add("pad poses dropped (stamps)", pad_gate_.rejected());
    stat.add("relative heights dropped (stamps)", range_gate_.rejected());
    stat.add("odometry dropped (stamps)", odom_gate_.rejected());
    stat.add("imu/thrust dropped (stamps)", imu_gate_.rejected() + thrust_gate_.rejected());
    stat.add("approximate pad positions dropped (stamps)", approx_gate_.rejected());
    if (link_) {
      stat.add("autopilot", link_->gate().haveStatus() ? link_->gate().status().mode : "unknown");
      stat.add("commanding", toString(link_->gate().authority()));
      stat.add("not commanding because", link_->gate().why());
      stat.add("last request to the autopilot", link_->lastRequest());
      stat.add("requests refused or unanswered", link_->serviceFailures());
    }
  }

  ros::NodeHandle nh_, pnh_;
  deckland::GuidanceChainConfig chain_config_;
  deckland::Mission mission_;
  std::unique_ptr<deckland::GuidanceChain> chain_;
  double rate_hz_ = 30.0;
  std::string trigger_ = "timer", world_frame_, base_frame_, last_state_;
  bool publish_tf_ = false, landing_target_ = false;
  ros::Publisher target_pub_;
  double last_target_stamp_s_ = -1e9;
  std::string autopilot_ = "direct";
  std::unique_ptr<MavrosLink> link_;  ///< with autopilot mavros
  double marker_height_m_ = 0.6, track_min_step_m_ = 0.05;
  int track_max_poses_ = 3000;
  nav_msgs::Path track_;
  bool cut_sent_ = false;
  StampGate pad_gate_, range_gate_, odom_gate_, imu_gate_, thrust_gate_, approx_gate_;
  std::uint64_t pads_without_mounting_ = 0, bad_approximate_pad_ = 0, bad_messages_ = 0;
  std::uint64_t bad_imu_ = 0, bad_thrust_ = 0;
  bool touchdown_available_ = false;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Publisher setpoint_pub_, velocity_pub_, state_pub_, cut_pub_, marker_pub_, track_pub_;
  ros::Subscriber pad_sub_, range_sub_, odom_sub_, approx_sub_, imu_sub_, thrust_sub_;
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
