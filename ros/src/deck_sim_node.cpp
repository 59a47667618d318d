// deck_sim: the simulator of simulation/ as a node, flying the on-board nodes in closed loop.
//   pub  /clock (all nodes run on sim time), image + camera_info, range, odometry, tf
//        map -> base_link (the autopilot's estimate), approximate_pad (the vessel's GPS),
//        imu (sensor_msgs/Imu, base_link: the accelerometer's specific force; no orientation) and
//        thrust (geometry_msgs/Vector3Stamped, vector.z: collective thrust relative to hover)
//        ground_truth/base_link and ground_truth/pad (PoseStamped, map frame: for displays and
//        evaluation only, no on-board node reads them)
//   sub  setpoint (PoseStamped), setpoint_velocity (TwistStamped), motor_cut (Bool), state
// With ~autopilot mavros it speaks MAVROS's interface instead of odometry, imu, tf and the three
// setpoint topics (sim_mavros.h): mavros/state, mavros/local_position/odom, mavros/imu/data,
// mavros/setpoint_raw/local and the services mavros/set_mode, mavros/cmd/arming and
// mavros/cmd/command, with PX4's flight modes modelled (deckland_sim/flight_modes.h).
// When the episode ends (landed, crashed, time limit) it prints and writes the outcome and shuts
// down; launch it with required="true" so that the whole launch ends with it.
//
// Lockstep: at each control step the simulator publishes what its sensors delivered and the
// clock, then waits (up to ~step_timeout_s of wall time) for the landing node's setpoint of that
// step (with ~autopilot mavros: its setpoint_raw). `~speed` 0 runs as fast as the nodes keep up; s
// > 0 runs at most s times real time.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/Vector3Stamped.h>
#include <sensor_msgs/Imu.h>
#include <ros/ros.h>
#include <ros/callback_queue.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "deckland/LandingStatus.h"
#include "deckland/PadDetection.h"
#include "deckland/RelativeHeight.h"
#include "deckland/input_error.h"
#include "deckland_ros/conversions.h"
#include "deckland_ros/node_util.h"
#include "deckland_sim/pilot.h"
#include "deckland_sim/run.h"
#include "deckland_sim/scenario.h"
#include "deckland_sim/world.h"
#include "sim_mavros.h"

namespace deckland_ros {

/// ROS time of simulation time 0. ROS reads a zero time as "not set" (nodes on sim time wait for
/// a non-zero clock), so the simulated episode starts a little after it.
constexpr double kEpoch_s = 100.0;

ros::Time rosTime(double sim_s) { return toRosTime(kEpoch_s + sim_s); }

/// The simulator's pilot is the ROS graph: sensors out, setpoints in.
class RosBridgePilot : public deckland::sim::Pilot {
 public:
  struct Options {
    std::string world_frame = "map", base_frame = "base_link", camera_frame = "camera_optical",
                range_frame = "rangefinder";
    double speed = 0.0;           ///< 0: as fast as the nodes keep up; s: at most s x real time
    double step_timeout_s = 1.0;  ///< wall time to wait for a setpoint before reusing the last
    bool mavros = false;          ///< MAVROS's interface (SimMavros) instead of the direct one
    SimMavros::Options mavros_options;
    /// The gear's height above the deck now (ground truth, set by the run's on_truth): only for
    /// the simulated autopilot's land detector and its report, never published.
    std::shared_ptr<const double> true_height_m;
  };

  RosBridgePilot(ros::NodeHandle nh, const deckland::sim::PilotContext& ctx, Options opt)
      : nh_(nh), opt_(opt), ctx_(ctx) {
    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    image_pub_ = nh_.advertise<sensor_msgs::Image>("image", 5);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera_info", 5);
    range_pub_ = nh_.advertise<sensor_msgs::Range>("range", 20);
    gps_pub_ = nh_.advertise<geometry_msgs::PointStamped>("approximate_pad", 5);
    thrust_pub_ = nh_.advertise<geometry_msgs::Vector3Stamped>("thrust", 20);
    if (opt_.mavros) {
      mavros_ = std::make_unique<SimMavros>(nh_, kEpoch_s, opt_.mavros_options);
    } else {
      odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odometry", 20);
      imu_pub_ = nh_.advertise<sensor_msgs::Imu>("imu", 100);
      sp_sub_ = nh_.subscribe("setpoint", 10, &RosBridgePilot::onSetpoint, this, noDelay());
      ff_sub_ =
          nh_.subscribe("setpoint_velocity", 10, &RosBridgePilot::onVelocity, this, noDelay());
      cut_sub_ = nh_.subscribe("motor_cut", 2, &RosBridgePilot::onCut, this, noDelay());
    }
    state_sub_ = nh_.subscribe("state", 10, &RosBridgePilot::onState, this);
    // Lockstep also waits for perception and the range filter to have taken this step's data.
    detection_sub_ =
        nh_.subscribe("pad_detection", 10, &RosBridgePilot::onDetection, this, noDelay());
    height_sub_ = nh_.subscribe("relative_height", 20, &RosBridgePilot::onHeight, this, noDelay());
    camera_info_ = toMsg(ctx.camera, opt_.camera_frame);
    cone_rad_ =
        ctx.scenario ? ctx.scenario->rangefinder.cone_deg * M_PI / 180.0 : 15.0 * M_PI / 180.0;
    setpoint_.position_w = Eigen::Vector3d::Constant(std::nan(""));
    wall_start_ = ros::WallTime::now();
  }

  deckland::Setpoint step(const deckland::sim::SensorFrame& in) override {
    const ros::Time now = rosTime(in.t_s);
    rosgraph_msgs::Clock clock;
    clock.clock = now;
    clock_pub_.publish(clock);

    for (const auto& r : in.ranges) {
      sensor_msgs::Range m =
          toMsg(RangeReading{r.stamp_s, r.range_m, r.min_m, r.max_m}, opt_.range_frame, cone_rad_);
      m.header.stamp = rosTime(r.stamp_s);
      range_pub_.publish(m);
    }
    for (const auto& f : in.images) {
      sensor_msgs::Image m = toMsg(f.image.view(), f.stamp_s, opt_.camera_frame);
      m.header.stamp = rosTime(f.stamp_s);
      camera_info_.header = m.header;
      info_pub_.publish(camera_info_);
      image_pub_.publish(m);
    }
    for (const auto& a : in.imu) {
      if (mavros_) break;  // mavros/imu/data: SimMavros
      sensor_msgs::Imu m;
      m.header.stamp = rosTime(a.stamp_s);
      m.header.frame_id = opt_.base_frame;
      m.orientation_covariance[0] = -1.0;       // no orientation estimate
      m.angular_velocity_covariance[0] = -1.0;  // no gyro in the model
      m.linear_acceleration.x = a.specific_force_b.x();
      m.linear_acceleration.y = a.specific_force_b.y();
      m.linear_acceleration.z = a.specific_force_b.z();
      imu_pub_.publish(m);
    }
    for (const auto& th : in.thrust) {
      geometry_msgs::Vector3Stamped m;
      m.header.stamp = rosTime(th.stamp_s);
      m.header.frame_id = opt_.base_frame;
      m.vector.z = th.thrust_ratio;
      thrust_pub_.publish(m);
    }
    if (in.announced_pad) {
      geometry_msgs::PointStamped p;
      p.header.stamp = rosTime(in.announced_pad->stamp_s);
      p.header.frame_id = opt_.world_frame;
      p.point.x = in.announced_pad->position_w.x();
      p.point.y = in.announced_pad->position_w.y();
      gps_pub_.publish(p);
    }

    // Wait until pad_detector and range_filter have taken this step's image and ranges, so that
    // the landing node's step sees them as a robot fast enough for the camera rate would. The
    // detector is waited for once it has reported an image: before, it may still lack the
    // camera_info (published with the images, on another connection) and report nothing.
    const bool detector_up = last_detection_s_ > 0.0;
    const double last_image_s =
        in.images.empty() || !detector_up ? -1 : rosTime(in.images.back().stamp_s).toSec() - 1e-6;
    const double last_range_s =
        in.ranges.empty() ? -1 : rosTime(in.ranges.back().stamp_s).toSec() - 1e-6;
    const ros::WallTime sensors_deadline =
        ros::WallTime::now() + ros::WallDuration(opt_.step_timeout_s);
    while (ros::ok() && (last_detection_s_ < last_image_s || last_height_s_ < last_range_s) &&
           ros::WallTime::now() < sensors_deadline) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.001));
    }
    if (mavros_) return mavrosStep(in);
    // The odometry goes last: in lockstep it triggers the landing node's control step.
    nav_msgs::Odometry odom = toMsg(in.state, opt_.world_frame, opt_.base_frame);
    odom.header.stamp = rosTime(in.state.stamp_s);
    Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
    wMb.linear() = in.state.q_wb.toRotationMatrix();
    wMb.translation() = in.state.position_w;
    odom_pub_.publish(odom);
    geometry_msgs::TransformStamped t = tf2::eigenToTransform(wMb);
    t.header = odom.header;
    t.child_frame_id = opt_.base_frame;
    tf_.sendTransform(t);

    // Wait for the setpoint of this step (the landing node runs on /clock).
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(opt_.step_timeout_s);
    const double wanted_s = odom.header.stamp.toSec() - 1e-6;  // the step this odometry triggers
    while (ros::ok() && last_setpoint_s_ < wanted_s && ros::WallTime::now() < deadline) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.001));
    }
    ros::getGlobalCallbackQueue()->callAvailable();
    if (last_setpoint_s_ < wanted_s) ++*late_steps_;
    if (opt_.speed > 0) {
      const ros::WallTime due = wall_start_ + ros::WallDuration(in.t_s / opt_.speed);
      if (ros::WallTime::now() < due) (due - ros::WallTime::now()).sleep();
    }
    deckland::Setpoint sp = setpoint_;
    if (!sp.position_w.allFinite()) sp.position_w = in.state.position_w;  // nothing yet: hold
    sp.motor_cut = cut_;
    return sp;
  }

  std::string stateName() const override { return state_; }
  std::vector<std::string> transitions() const override { return transitions_; }
  int aborts() const override { return aborts_; }
  std::optional<deckland::sim::AutopilotReport> autopilotReport() const override {
    if (!mavros_) return std::nullopt;
    return mavros_->report();
  }
  /// Control steps that went without a fresh setpoint; shared, so that it outlives the pilot
  /// (runLanding() destroys it before returning).
  std::shared_ptr<const long> lateSteps() const { return late_steps_; }

 private:
  /// The rest of a step through MAVROS's interface: the estimate (it triggers the landing node's
  /// step), the wait for that step's setpoint_raw, and what the simulated autopilot flies.
  deckland::Setpoint mavrosStep(const deckland::sim::SensorFrame& in) {
    mavros_->publish(in);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(opt_.step_timeout_s);
    const double wanted_s = rosTime(in.state.stamp_s).toSec() - 1e-6;
    while (ros::ok() && mavros_->lastSetpointStamp() < wanted_s &&
           ros::WallTime::now() < deadline) {
      ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.001));
    }
    ros::getGlobalCallbackQueue()->callAvailable();
    if (mavros_->lastSetpointStamp() < wanted_s) ++*late_steps_;
    if (opt_.speed > 0) {
      const ros::WallTime due = wall_start_ + ros::WallDuration(in.t_s / opt_.speed);
      if (ros::WallTime::now() < due) (due - ros::WallTime::now()).sleep();
    }
    return mavros_->fly(in, opt_.true_height_m ? *opt_.true_height_m : 0.0);
  }

  void onSetpoint(const geometry_msgs::PoseStamped::ConstPtr& m) {
    Eigen::Quaterniond q;
    tf2::fromMsg(m->pose.orientation, q);
    tf2::fromMsg(m->pose.position, setpoint_.position_w);
    setpoint_.yaw_rad =
        std::atan2(2 * (q.w() * q.z() + q.x() * q.y()), 1 - 2 * (q.y() * q.y() + q.z() * q.z()));
    setpoint_.stamp_s = toSeconds(m->header.stamp) - kEpoch_s;
    last_setpoint_s_ = toSeconds(m->header.stamp);
  }
  void onVelocity(const geometry_msgs::TwistStamped::ConstPtr& m) {
    tf2::fromMsg(m->twist.linear, setpoint_.velocity_ff_w);
    setpoint_.has_velocity_ff = setpoint_.velocity_ff_w.squaredNorm() > 0;
  }
  void onCut(const std_msgs::Bool::ConstPtr& m) { cut_ = cut_ || m->data; }
  void onDetection(const deckland::PadDetection::ConstPtr& m) {
    last_detection_s_ = std::max(last_detection_s_, m->header.stamp.toSec());
  }
  void onHeight(const deckland::RelativeHeight::ConstPtr& m) {
    last_height_s_ = std::max(last_height_s_, m->header.stamp.toSec());
  }
  void onState(const deckland::LandingStatus::ConstPtr& m) {
    // A new state or reason is a transition or an event of the landing node, logged as the
    // library's own record is ("t s: from -> to: reason", simulated time) for outcome.json's
    // transitions.
    if (!m->state.empty() && m->state != "waiting" && !m->reason.empty() &&
        (m->state != state_ || m->reason != last_reason_)) {
      char stamp[32];
      std::snprintf(stamp, sizeof stamp, "%.2f s: ", toSeconds(m->header.stamp) - kEpoch_s);
      transitions_.push_back(stamp + state_ + " -> " + m->state + ": " + m->reason);
      last_reason_ = m->reason;
    }
    if (!m->state.empty() && m->state != "waiting") state_ = m->state;
    aborts_ = static_cast<int>(m->aborts);
  }

  ros::NodeHandle nh_;
  Options opt_;
  deckland::sim::PilotContext ctx_;
  ros::Publisher clock_pub_, image_pub_, info_pub_, range_pub_, odom_pub_, gps_pub_, imu_pub_,
      thrust_pub_;
  ros::Subscriber sp_sub_, ff_sub_, cut_sub_, state_sub_, detection_sub_, height_sub_;
  double last_detection_s_ = 0.0, last_height_s_ = 0.0;  ///< ROS time of their last output, s
  tf2_ros::TransformBroadcaster tf_;
  sensor_msgs::CameraInfo camera_info_;
  double cone_rad_ = 0.0;  ///< the rangefinder's full beam angle, rad
  deckland::Setpoint setpoint_;
  double last_setpoint_s_ = 0.0;  ///< ROS time of the last setpoint, s
  bool cut_ = false;
  std::string state_ = "initialization";
  std::string last_reason_;
  std::vector<std::string> transitions_;
  int aborts_ = 0;
  std::shared_ptr<long> late_steps_ = std::make_shared<long>(0);
  ros::WallTime wall_start_;
  std::unique_ptr<SimMavros> mavros_;
};

}  // namespace deckland_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "deck_sim");
  ros::NodeHandle nh, pnh("~");
  try {
    using namespace deckland_ros;
    deckland::sim::Scenario sc =
        deckland::sim::loadScenario(requiredFile(pnh, "scenario", "a scenario YAML"));
    const double seed = optionalDouble(pnh, "seed", -1, -1, 4e9);
    if (seed >= 0) sc.seed = static_cast<std::uint64_t>(seed);
    RosBridgePilot::Options opt;
    opt.speed = optionalDouble(pnh, "speed", 0.0, 0.0, 1000.0);
    opt.step_timeout_s = optionalDouble(pnh, "step_timeout_s", 1.0, 0.01, 60.0);
    opt.world_frame = optionalString(pnh, "world_frame", "map");
    opt.base_frame = optionalString(pnh, "base_frame", "base_link");
    const std::string autopilot = optionalString(pnh, "autopilot", "direct");
    if (autopilot != "direct" && autopilot != "mavros") {
      throw std::invalid_argument("parameter ~autopilot: \"" + autopilot +
                                  "\" (expected direct or mavros)");
    }
    opt.mavros = autopilot == "mavros";
    opt.mavros_options.world_frame = opt.world_frame;
    opt.mavros_options.base_frame = opt.base_frame;
    opt.mavros_options.initial_mode = optionalString(pnh, "initial_mode", "POSCTL");
    auto true_height = std::make_shared<double>(0.0);
    opt.true_height_m = true_height;
    deckland::sim::RunOptions ro;
    ro.out_dir = optionalString(pnh, "out_dir", "");
    ro.plots = optionalBool(pnh, "plots", true);
    const double warmup_s = optionalDouble(pnh, "wait_for_nodes_s", 30.0, 0.0, 600.0);
    // Ground truth for displays and evaluation (never to the on-board nodes): the quad's and the
    // pad's true poses in the world.
    ros::Publisher truth_quad =
        nh.advertise<geometry_msgs::PoseStamped>("ground_truth/base_link", 10);
    ros::Publisher truth_pad = nh.advertise<geometry_msgs::PoseStamped>("ground_truth/pad", 10);
    ro.on_truth = [&](const deckland::sim::WorldTruth& truth) {
      geometry_msgs::PoseStamped q, p;
      q.header.stamp = p.header.stamp = rosTime(truth.t_s);
      q.header.frame_id = p.header.frame_id = opt.world_frame;
      Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
      wMb.linear() = truth.quad.q_wb.toRotationMatrix();
      wMb.translation() = truth.quad.position_w;
      q.pose = tf2::toMsg(wMb);
      p.pose = tf2::toMsg(truth.deck.wMd);
      *true_height = (truth.deck.wMd.inverse() * truth.quad.position_w).z() -
                     deckland::sim::QuadGeometry::kGearDepth_m;
      truth_quad.publish(q);
      truth_pad.publish(p);
    };

    std::shared_ptr<const long> late_steps;  // the pilot's counter (the pilot dies in runLanding)
    const auto factory =
        [&](const deckland::sim::PilotContext& ctx) -> std::unique_ptr<deckland::sim::Pilot> {
      auto p = std::make_unique<RosBridgePilot>(nh, ctx, opt);
      late_steps = p->lateSteps();
      // Publish the clock until the landing node listens, so that nobody starts on time 0 alone.
      ros::Publisher clock = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
      const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(warmup_s);
      ros::Subscriber probe;
      while (ros::ok() && ros::WallTime::now() < end) {
        rosgraph_msgs::Clock c;
        c.clock = rosTime(0.0);
        clock.publish(c);
        ros::master::V_TopicInfo topics;
        ros::master::getTopics(topics);
        bool ready = false;
        const std::string wanted =
            nh.resolveName(opt.mavros ? "mavros/setpoint_raw/local" : "setpoint");
        for (const auto& t : topics) ready = ready || t.name == wanted;
        if (ready) break;
        ros::WallDuration(0.1).sleep();
      }
      return p;
    };
    ROS_INFO("deck_sim: scenario %s, seed %llu, autopilot interface %s", sc.source.c_str(),
             static_cast<unsigned long long>(sc.seed), autopilot.c_str());
    const deckland::sim::Outcome o = deckland::sim::runLanding(sc, factory, ro);
    std::printf(
        "deck_sim: seed %llu: %s  landed=%s unsafe=%s  touchdown error %s m, |rel vz| %s m/s, "
        "sim %.1f s in %.1f s wall%s%s\n",
        static_cast<unsigned long long>(o.seed), o.end_reason.c_str(), o.landed ? "yes" : "no",
        o.unsafe ? "yes" : "no",
        o.touchdown_error_m ? std::to_string(*o.touchdown_error_m).c_str() : "-",
        o.touchdown_rel_vz_mps ? std::to_string(std::abs(*o.touchdown_rel_vz_mps)).c_str() : "-",
        o.sim_time_s, o.wall_time_s, ro.out_dir.empty() ? "" : ", outcome in ",
        ro.out_dir.empty() ? "" : (ro.out_dir + "/outcome.json").c_str());
    if (late_steps && *late_steps > 0) {
      ROS_WARN("deck_sim: %ld control steps went without a fresh setpoint", *late_steps);
    }
    std::fflush(stdout);
    ros::shutdown();  // after the outcome: sim.launch ends with this node
    return o.unsafe ? 3 : 0;
  } catch (const std::exception& e) {
    std::cerr << "deck_sim: " << e.what() << std::endl;
    return 1;
  }
}
