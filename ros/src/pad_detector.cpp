// PadDetector: the body of the pad_detector node and of deckland/PadDetectorNodelet.
#include "deckland_ros/pad_detector.h"

#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>

#include <boost/make_shared.hpp>
#include <cmath>

#include "deckland/PadDetection.h"
#include "deckland/input_error.h"
#include "deckland/perception/pad_estimator.h"
#include "deckland_ros/conversions.h"

namespace deckland_ros {
namespace {

bool sameCamera(const deckland::CameraModel& a, const deckland::CameraModel& b) {
  return a.width_px == b.width_px && a.height_px == b.height_px && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.distortion == b.distortion;
}

}  // namespace

PadDetector::PadDetector(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh), pnh_(pnh), gate_(1.0, 0.2), diagnostics_(nh, pnh, name) {
  readParameters();
  pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pad_pose", 10);
  debug_pub_ = nh_.advertise<sensor_msgs::Image>("debug_image", 1);
  detection_pub_ = nh_.advertise<deckland::PadDetection>("pad_detection", 10);
  info_sub_ = nh_.subscribe("camera_info", 1, &PadDetector::onCameraInfo, this);
  image_sub_ = nh_.subscribe("image", 2, &PadDetector::onImage, this);
  diagnostics_.setHardwareID("camera");
  diagnostics_.add(image_freq_);
  diagnostics_.add("pad detector", this, &PadDetector::diagnose);
  diag_timer_ = nh_.createTimer(ros::Duration(1.0),
                                [this](const ros::TimerEvent&) { diagnostics_.update(); });
}

void PadDetector::readParameters() {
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

void PadDetector::onCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& msg) {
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
  ROS_INFO("pad_detector: camera %dx%d, fx %.1f fy %.1f", cam.width_px, cam.height_px, cam.fx,
           cam.fy);
}

void PadDetector::onImage(const sensor_msgs::Image::ConstPtr& msg) {
  image_freq_.tick();
  if (!perception_) {
    ROS_WARN_THROTTLE(5.0,
                      "pad_detector: no camera_info yet (or an uncalibrated one): no estimate");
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
  auto detection = boost::make_shared<deckland::PadDetection>();
  detection->header.stamp = msg->header.stamp;
  detection->header.frame_id = frame;
  detection->found = est.found;
  detection->reliable = est.found && est.reliable;
  detection->tags.assign(est.tags_used.begin(), est.tags_used.end());
  detection->reprojection_error_px = est.reprojection_error_px;
  if (est.found && est.reliable) {
    ++reliable_;
    pose_pub_.publish(
        boost::make_shared<geometry_msgs::PoseWithCovarianceStamped>(toMsg(est, frame)));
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
void PadDetector::publishDebug(const sensor_msgs::Image& in, const deckland::GrayImageView& view,
                               const deckland::PadEstimate& est) {
  auto out = boost::make_shared<sensor_msgs::Image>(
      toMsg(view, toSeconds(in.header.stamp), in.header.frame_id));
  out->header = in.header;
  const std::uint8_t mark = est.reliable ? 255 : 128;
  for (const auto& d : perception_->lastDetections()) {
    for (const auto& c : d.corners_px) {
      const int cx = static_cast<int>(std::lround(c.x())),
                cy = static_cast<int>(std::lround(c.y()));
      for (int dy = -3; dy <= 3; ++dy) {
        for (int dx = -3; dx <= 3; ++dx) {
          const int x = cx + dx, y = cy + dy;
          if (x >= 0 && y >= 0 && x < view.width && y < view.height &&
              (std::abs(dx) == 3 || std::abs(dy) == 3)) {
            out->data[static_cast<std::size_t>(y) * view.width + x] = mark;
          }
        }
      }
    }
  }
  debug_pub_.publish(out);
}

void PadDetector::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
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

}  // namespace deckland_ros
