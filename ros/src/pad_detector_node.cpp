// pad_detector: AprilTag pad perception as a node.
//   sub  image (sensor_msgs/Image: mono8, rgb8, bgr8), camera_info (sensor_msgs/CameraInfo)
//   pub  pad_pose (geometry_msgs/PoseWithCovarianceStamped, camera optical frame; reliable
//        estimates only), tf camera_optical -> pad, pad_detection (deckland/PadDetection, one per
//        image processed), debug_image (mono8 with the tags drawn)
#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

#include "deckland/PadDetection.h"
#include "deckland/input_error.h"
#include "deckland/landing_pipeline.h"
#include "deckland/pad_estimator.h"
#include "deckland/pad_layout.h"
#include "deckland_ros/conversions.h"
#include "deckland_ros/node_util.h"

namespace deckland_ros {

class PadDetectorNode {
 public:
  PadDetectorNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), pnh_(pnh), gate_(1.0, 0.2) {
    readParameters();
    pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pad_pose", 10);
    debug_pub_ = nh_.advertise<sensor_msgs::Image>("debug_image", 1);
    detection_pub_ = nh_.advertise<deckland::PadDetection>("pad_detection", 10);
    info_sub_ = nh_.subscribe("camera_info", 1, &PadDetectorNode::onCameraInfo, this);
    image_sub_ = nh_.subscribe("image", 2, &PadDetectorNode::onImage, this);
    diagnostics_.setHardwareID("camera");
    diagnostics_.add(image_freq_);
    diagnostics_.add("pad detector", this, &PadDetectorNode::diagnose);
    diag_timer_ = nh_.createTimer(ros::Duration(1.0), [this](const ros::TimerEvent&) { diagnostics_.update(); });
  }

 private:
  void readParameters() {
    pad_ = deckland::loadPadLayout(requiredFile(pnh_, "pad", "the pad layout YAML"));
    const std::string perception = optionalString(pnh_, "perception_config", "");
    if (!perception.empty()) perception_config_ = deckland::loadPerceptionConfig(perception);
    pad_frame_ = optionalString(pnh_, "pad_frame", "pad");
    camera_frame_ = optionalString(pnh_, "camera_frame", "");  // "" : the image's frame_id
    publish_tf_ = optionalBool(pnh_, "publish_tf", true);
    gate_ = StampGate(optionalDouble(pnh_, "max_age_s", 1.0, 0.0, 60.0),
                      optionalDouble(pnh_, "max_future_s", 0.2, 0.0, 60.0));
    perception_config_.validate();
  }

  void onCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& msg) {
    deckland::CameraModel cam;
    std::string error;
    if (!fromMsg(*msg, &cam, &error)) {
      ROS_WARN_THROTTLE(5.0, "pad_detector: %s: no estimate until a calibrated camera_info arrives",
                        error.c_str());
      ++bad_camera_info_;
      return;
    }
    if (perception_ && sameCamera(perception_->detector().camera(), cam)) return;
    perception_.emplace(pad_, cam, perception_config_.detector, perception_config_.estimator);
    ROS_INFO("pad_detector: camera %dx%d, fx %.1f fy %.1f", cam.width_px, cam.height_px, cam.fx, cam.fy);
  }

  static bool sameCamera(const deckland::CameraModel& a, const deckland::CameraModel& b) {
    return a.width_px == b.width_px && a.height_px == b.height_px && a.fx == b.fx && a.fy == b.fy &&
           a.cx == b.cx && a.cy == b.cy && a.distortion == b.distortion;
  }

  void onImage(const sensor_msgs::Image::ConstPtr& msg) {
    image_freq_.tick();
    if (!perception_) {
      ROS_WARN_THROTTLE(5.0, "pad_detector: no camera_info yet (or an uncalibrated one): no estimate");
      ++no_camera_info_;
      return;
    }
    std::string why;
    if (!gate_.accept(msg->header.stamp, ros::Time::now(), &why)) {
      ROS_WARN_THROTTLE(2.0, "pad_detector: dropped an image: %s", why.c_str());
      return;
    }
    deckland::GrayImageView view;
    if (!toGray(*msg, gray_storage_, &view, &why)) {
      ROS_ERROR_THROTTLE(5.0, "pad_detector: %s", why.c_str());
      ++bad_images_;
      return;
    }
    deckland::PadEstimate est;
    try {
      est = perception_->process(view, toSeconds(msg->header.stamp));
    } catch (const deckland::InputError& e) {
      ROS_ERROR_THROTTLE(5.0, "pad_detector: %s", e.what());
      ++bad_images_;
      return;
    }
    ++processed_;
    const std::string frame = camera_frame_.empty() ? msg->header.frame_id : camera_frame_;
    deckland::PadDetection detection;
    detection.header.stamp = msg->header.stamp;
    detection.header.frame_id = frame;
    detection.found = est.found;
    detection.reliable = est.found && est.reliable;
    detection.tags.assign(est.tags_used.begin(), est.tags_used.end());
    detection.reprojection_error_px = est.reprojection_error_px;
    if (est.found && est.reliable) {
      ++reliable_;
      pose_pub_.publish(toMsg(est, frame));
      if (publish_tf_) {
        geometry_msgs::TransformStamped t = tf2::eigenToTransform(est.cMp);
        t.header.stamp = msg->header.stamp;
        t.header.frame_id = frame;
        t.child_frame_id = pad_frame_;
        tf_broadcaster_.sendTransform(t);
      }
    } else if (est.found) {
      ++unreliable_;
    }
    detection_pub_.publish(detection);
    if (debug_pub_.getNumSubscribers() > 0) publishDebug(*msg, view, est);
  }

  // The camera image in gray with each used tag's corners marked: white squares, grey if unreliable.
  void publishDebug(const sensor_msgs::Image& in, const deckland::GrayImageView& view,
                    const deckland::PadEstimate& est) {
    sensor_msgs::Image out;
    out.header = in.header;
    out.encoding = "mono8";
    out.width = view.width;
    out.height = view.height;
    out.step = view.width;
    out.data.resize(static_cast<std::size_t>(view.width) * view.height);
    for (int y = 0; y < view.height; ++y) {
      std::copy_n(view.data + static_cast<std::size_t>(y) * view.stride, view.width,
                  out.data.begin() + static_cast<std::size_t>(y) * view.width);
    }
    const std::uint8_t mark = est.reliable ? 255 : 128;
    for (const auto& d : perception_->lastDetections()) {
      for (const auto& c : d.corners_px) {
        const int cx = static_cast<int>(std::lround(c.x())), cy = static_cast<int>(std::lround(c.y()));
        for (int dy = -3; dy <= 3; ++dy) {
          for (int dx = -3; dx <= 3; ++dx) {
            const int x = cx + dx, y = cy + dy;
            if (x >= 0 && y >= 0 && x < view.width && y < view.height && (std::abs(dx) == 3 || std::abs(dy) == 3)) {
              out.data[static_cast<std::size_t>(y) * view.width + x] = mark;
            }
          }
        }
      }
    }
    debug_pub_.publish(out);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    if (!perception_) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no calibrated camera_info");
    } else if (bad_images_ > 0) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "images refused");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "running");
    }
    stat.add("images processed", processed_);
    stat.add("reliable estimates", reliable_);
    stat.add("unreliable estimates (not published)", unreliable_);
    stat.add("images refused (encoding, size)", bad_images_);
    stat.add("images without camera_info", no_camera_info_);
    stat.add("bad camera_info", bad_camera_info_);
    stat.add("dropped stamps too old", gate_.tooOld());
    stat.add("dropped stamps in the future", gate_.inFuture());
    stat.add("dropped stamps out of order", gate_.outOfOrder());
  }

  ros::NodeHandle nh_, pnh_;
  deckland::PadLayout pad_;
  deckland::PerceptionConfig perception_config_;
  std::optional<deckland::PadPerception> perception_;
  std::string pad_frame_, camera_frame_;
  bool publish_tf_ = true;
  StampGate gate_;
  std::vector<std::uint8_t> gray_storage_;
  std::uint64_t processed_ = 0, reliable_ = 0, unreliable_ = 0, bad_images_ = 0, no_camera_info_ = 0,
                bad_camera_info_ = 0;
  ros::Publisher pose_pub_, debug_pub_, detection_pub_;
  ros::Subscriber info_sub_, image_sub_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diag_timer_;
  double min_freq_ = 5.0, max_freq_ = 120.0;
  diagnostic_updater::FrequencyStatus image_freq_{
      diagnostic_updater::FrequencyStatusParam(&min_freq_, &max_freq_, 0.1, 10)};
};

}  // namespace deckland_ros

int main(int argc, char** argv) {
  ros::init(argc, argv, "pad_detector");
  try {
    deckland_ros::PadDetectorNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    // A node that cannot start says why on stderr (rosconsole may not be up yet) and exits 1.
    std::cerr << "pad_detector: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
