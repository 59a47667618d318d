#pragma once
/// \file
/// \brief pad_detector: AprilTag pad perception on ROS, one class for the node and the nodelet.
///
///   sub  image (sensor_msgs/Image: mono8, rgb8, bgr8), camera_info (sensor_msgs/CameraInfo)
///   pub  pad_pose (geometry_msgs/PoseWithCovarianceStamped, camera optical frame; reliable
///        estimates only), tf camera_optical -> pad, pad_detection (deckland/PadDetection, one per
///        image processed), debug_image (mono8 with the tags drawn), diagnostics
///
/// The standalone executable (`pad_detector`) and the nodelet (`deckland/PadDetectorNodelet`)
/// build the same PadDetector from their node handles. In a nodelet manager an image published
/// by another nodelet arrives as the publisher's shared pointer (no copy, no serialisation), and
/// mono8 images are read in place; everything published goes out as shared pointers too.

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/node_handle.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/transform_broadcaster.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "deckland/landing_pipeline.h"
#include "deckland/perception/pad_layout.h"
#include "deckland_ros/node_util.h"

namespace deckland_ros {

class PadDetector {
 public:
  /// Reads every parameter from `pnh` (throws ParameterError or deckland::InputError naming a
  /// missing or bad one), subscribes and advertises on `nh`. `name` is the node's (or nodelet's)
  /// name, used for the diagnostics.
  PadDetector(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name);

 private:
  void readParameters();
  void onCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& msg);
  void onImage(const sensor_msgs::Image::ConstPtr& msg);
  void publishDebug(const sensor_msgs::Image& in, const deckland::GrayImageView& view,
                    const deckland::PadEstimate& est);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  deckland::PadLayout pad_;
  deckland::PerceptionConfig perception_config_;
  std::optional<deckland::PadPerception> perception_;
  std::string pad_frame_, camera_frame_;
  bool publish_tf_ = true;
  StampGate gate_;
  std::vector<std::uint8_t> gray_storage_;
  std::uint64_t processed_ = 0, reliable_ = 0, unreliable_ = 0, bad_images_ = 0,
                no_camera_info_ = 0, bad_camera_info_ = 0;
  ros::Publisher pose_pub_, debug_pub_, detection_pub_;
  ros::Subscriber info_sub_, image_sub_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diag_timer_;
  double min_freq_ = 5.0, max_freq_ = 120.0;
  diagnostic_updater::FrequencyStatus image_freq_{
      diagnostic_updater::FrequencyStatusParam(&min_freq_, &max_freq_, 0.1, 10), "image input"};
};

}  // namespace deckland_ros
