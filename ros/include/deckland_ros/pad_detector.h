#pragma once
/// \file
/// \brief pad_detector: AprilTag pad perception on ROS, one class for the node and the nodelet.
///
///   sub  image (sensor_msgs/Image: mono8, rgb8, bgr8, rgba8, bgra8; through image_transport,
///        `~image_transport` raw by default), camera_info (sensor_msgs/CameraInfo)
///   pub  pad_pose (geometry_msgs/PoseWithCovarianceStamped, camera optical frame; reliable
///        estimates only), tf camera_optical -> pad, pad_detection (deckland/PadDetection, one per
///        image processed), debug_image (rgb8: the tags' corners and ids, the pad's axes),
///        diagnostics
///
/// Every image and camera_info passes a StampGate and the size checks of
/// deckland_ros/sensor_conversions.h first; what is refused is counted on /diagnostics by reason.
/// With `~rectified` true the image is taken as rectified (image_proc's image_rect): the camera
/// model comes from camera_info's P, without distortion, whatever its model (equidistant too).
///
/// The standalone executable (`pad_detector`) and the nodelet (`deckland/PadDetectorNodelet`)
/// build the same PadDetector from their node handles. In a nodelet manager an image published
/// by another nodelet arrives as the publisher's shared pointer (no copy, no serialisation), and
/// mono8 images are read in place; everything published goes out as shared pointers too.

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <image_transport/image_transport.h>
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
#include "deckland_ros/sensor_conversions.h"

namespace deckland_ros {

class PadDetector {
 public:
  /// Reads every parameter from `pnh` (throws ParameterError or deckland::InputError naming a
  /// missing or bad one), subscribes and advertises on `nh`. `name` is the node's (or nodelet's)
  /// name, used for the diagnostics. An image transport that cannot be loaded is a ParameterError
  /// naming `~image_transport`.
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
  std::string pad_frame_, camera_frame_, transport_;
  bool publish_tf_ = true;
  bool rectified_ = false;
  double pad_radius_m_ = 0.0;  ///< the length of the axes drawn on the debug image
  StampGate gate_, info_gate_;
  std::vector<std::uint8_t> gray_storage_;
  std::uint64_t processed_ = 0, reliable_ = 0, unreliable_ = 0, bad_images_ = 0,
                no_camera_info_ = 0, bad_camera_info_ = 0;
  /// Images refused by checkImage(), by ImageProblem (index: the enum's value).
  std::uint64_t image_problems_[6] = {};
  ros::Publisher pose_pub_, debug_pub_, detection_pub_;
  ros::Subscriber info_sub_;
  image_transport::ImageTransport image_transport_;
  image_transport::Subscriber image_sub_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  diagnostic_updater::Updater diagnostics_;
  ros::Timer diag_timer_;
  double min_freq_ = 5.0, max_freq_ = 120.0;
  diagnostic_updater::FrequencyStatus image_freq_{
      diagnostic_updater::FrequencyStatusParam(&min_freq_, &max_freq_, 0.1, 10), "image input"};
};

}  // namespace deckland_ros
