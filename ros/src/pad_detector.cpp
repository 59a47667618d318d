// PadDetector: the body of the pad_detector node and of deckland/PadDetectorNodelet.
#include "deckland_ros/pad_detector.h"

#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>

#include <boost/make_shared.hpp>
#include <algorithm>
#include <array>
#include <cmath>

#include "deckland/PadDetection.h"
#include "deckland/input_error.h"
#include "deckland/perception/pad_estimator.h"
#include "deckland_ros/conversions.h"

namespace deckland_ros {
namespace {

struct Rgb {
  std::uint8_t r, g, b;
};

// An rgb8 copy of a gray image to draw on; whatever falls outside it is clipped.
class DebugCanvas {
 public:
  DebugCanvas(const deckland::GrayImageView& view, sensor_msgs::Image* out) : out_(out) {
    out->encoding = "rgb8";
    out->width = static_cast<unsigned>(view.width);
    out->height = static_cast<unsigned>(view.height);
    out->step = out->width * 3;
    out->data.resize(static_cast<std::size_t>(out->step) * out->height);
    for (int y = 0; y < view.height; ++y) {
      for (int x = 0; x < view.width; ++x) {
        const std::uint8_t v = view.data[static_cast<std::size_t>(y) * view.stride + x];
        std::uint8_t* p = pixel(x, y);
        p[0] = p[1] = p[2] = v;
      }
    }
  }
  void dot(int x, int y, Rgb c) {
    if (x < 0 || y < 0 || x >= static_cast<int>(out_->width) || y >= static_cast<int>(out_->height))
      return;
    std::uint8_t* p = pixel(x, y);
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
  }
  // The outline of a square of half side `half` px around `at`.
  void square(const Eigen::Vector2d& at, int half, Rgb c) {
    if (!at.allFinite() || at.cwiseAbs().maxCoeff() > 1e6) return;
    const int cx = static_cast<int>(std::lround(at.x())),
              cy = static_cast<int>(std::lround(at.y()));
    for (int d = -half; d <= half; ++d) {
      dot(cx + d, cy - half, c);
      dot(cx + d, cy + half, c);
      dot(cx - half, cy + d, c);
      dot(cx + half, cy + d, c);
    }
  }
  // A 3 px wide line from a to b (sampled every half pixel, at most 4096 px long).
  void line(const Eigen::Vector2d& a, const Eigen::Vector2d& b, Rgb c) {
    if (!a.allFinite() || !b.allFinite()) return;
    const double length = std::min((b - a).norm(), 4096.0);
    const Eigen::Vector2d dir =
        length > 0 ? Eigen::Vector2d((b - a).normalized()) : Eigen::Vector2d::Zero();
    for (double s = 0; s <= length; s += 0.5) {
      const Eigen::Vector2d p = a + s * dir;
      const int x = static_cast<int>(std::lround(p.x())), y = static_cast<int>(std::lround(p.y()));
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) dot(x + dx, y + dy, c);
    }
  }
  // `value` in digits of a 3x5 font scaled by 2, centred on `at`.
  void number(const Eigen::Vector2d& at, int value, Rgb c) {
    // Each digit's 5 rows of 3 bits (most significant: left).
    static const std::uint8_t kFont[10][5] = {
        {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
        {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
    if (!at.allFinite() || at.cwiseAbs().maxCoeff() > 1e6) return;
    const std::string digits = std::to_string(value);
    const int scale = 2, advance = 4 * scale;
    const int x0 =
        static_cast<int>(std::lround(at.x())) - static_cast<int>(digits.size()) * advance / 2;
    const int y0 = static_cast<int>(std::lround(at.y())) - 5 * scale / 2;
    for (std::size_t i = 0; i < digits.size(); ++i) {
      if (digits[i] < '0' || digits[i] > '9') continue;  // the sign of a negative id
      const std::uint8_t* glyph = kFont[digits[i] - '0'];
      for (int row = 0; row < 5; ++row) {
        for (int col = 0; col < 3; ++col) {
          if (!(glyph[row] & (4 >> col))) continue;
          for (int sy = 0; sy < scale; ++sy)
            for (int sx = 0; sx < scale; ++sx)
              dot(x0 + static_cast<int>(i) * advance + col * scale + sx, y0 + row * scale + sy, c);
        }
      }
    }
  }

 private:
  std::uint8_t* pixel(int x, int y) {
    return out_->data.data() + static_cast<std::size_t>(y) * out_->step +
           static_cast<std::size_t>(x) * 3;
  }
  sensor_msgs::Image* out_;
};

bool sameCamera(const deckland::CameraModel& a, const deckland::CameraModel& b) {
  return a.width_px == b.width_px && a.height_px == b.height_px && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.distortion == b.distortion;
}

}  // namespace

PadDetector::PadDetector(ros::NodeHandle nh, ros::NodeHandle pnh, const std::string& name)
    : nh_(nh),
      pnh_(pnh),
      gate_(1.0, 0.2),
      info_gate_(10.0, 0.2),
      image_transport_(nh),
      diagnostics_(nh, pnh, name) {
  readParameters();
  pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pad_pose", 10);
  debug_pub_ = nh_.advertise<sensor_msgs::Image>("debug_image", 1);
  detection_pub_ = nh_.advertise<deckland::PadDetection>("pad_detection", 10);
  info_sub_ = nh_.subscribe("camera_info", 1, &PadDetector::onCameraInfo, this);
  try {
    // The transport comes from ~image_transport (read by the hints from the private handle).
    image_sub_ = image_transport_.subscribe("image", 2, &PadDetector::onImage, this,
                                            image_transport::TransportHints(transport_, {}, pnh_));
  } catch (const image_transport::TransportLoadException& e) {
    std::string known;
    for (const std::string& t : image_transport_.getLoadableTransports()) {
      known += (known.empty() ? "" : ", ") + t.substr(t.rfind('/') + 1);
    }
    throw ParameterError("parameter " + pnh_.resolveName("image_transport") + " = '" + transport_ +
                         "': this image transport cannot be loaded (installed: " + known +
                         "; compressed needs the compressed_image_transport plugin)");
  }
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
  const double max_future_s = optionalDouble(pnh_, "max_future_s", 0.2, 0.0, 60.0);
  gate_ = StampGate(optionalDouble(pnh_, "max_age_s", 1.0, 0.0, 60.0), max_future_s);
  gate_.setReorderTolerance(optionalDouble(pnh_, "reorder_tolerance_s", 0.0, 0.0, 60.0));
  info_gate_ =
      StampGate(optionalDouble(pnh_, "camera_info_max_age_s", 10.0, 0.0, 1e9), max_future_s);
  info_gate_.allowOutOfOrder(true);  // a calibration does not age by arriving late
  transport_ = optionalString(pnh_, "image_transport", "raw");
  if (transport_.empty()) {
    throw ParameterError("parameter " + pnh_.resolveName("image_transport") +
                         ": expected a transport name (raw, compressed, ...)");
  }
  rectified_ = optionalBool(pnh_, "rectified", false);
  perception_config_.validate();
  for (const deckland::TagSpec& t : pad_.tags) {
    for (const Eigen::Vector3d& c : t.cornersInPad())
      pad_radius_m_ = std::max(pad_radius_m_, c.norm());
  }
}

void PadDetector::onCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& msg) {
  deckland::CameraModel cam;
  std::string error;
  // A zero stamp is a static calibration (a latched camera_info, published once): not gated.
  if (!msg->header.stamp.isZero() &&
      !info_gate_.accept(msg->header.stamp, ros::Time::now(), &error)) {
    ROS_WARN_THROTTLE(5.0, "pad_detector: dropped a camera_info: %s", error.c_str());
    return;
  }
  if (!(rectified_ ? rectifiedFromMsg(*msg, &cam, &error) : fromMsg(*msg, &cam, &error))) {
    ROS_WARN_THROTTLE(5.0, "pad_detector: %s: no estimate until a calibrated camera_info arrives",
                      error.c_str());
    ++bad_camera_info_;
    return;
  }
  if (perception_ && sameCamera(perception_->detector().camera(), cam)) return;
  perception_.emplace(pad_, cam, perception_config_.detector, perception_config_.estimator,
                      perception_config_.tracking);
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
  ImageProblem problem = ImageProblem::kNone;
  if (!toGray(*msg, gray_storage_, &view, &why, &problem)) {
    ROS_ERROR_THROTTLE(5.0, "pad_detector: %s", why.c_str());
    ++bad_images_;
    ++image_problems_[static_cast<int>(problem)];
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

// The camera image in gray, in colour marks: each tag's corners (white squares, grey when the
// estimate is not reliable) and id (yellow), and the pad's axes x, y, z (red, green, blue) from
// the estimate's cMp when one was found.
void PadDetector::publishDebug(const sensor_msgs::Image& in, const deckland::GrayImageView& view,
                               const deckland::PadEstimate& est) {
  auto out = boost::make_shared<sensor_msgs::Image>();
  out->header = in.header;
  DebugCanvas canvas(view, &*out);
  const Rgb mark = est.reliable ? Rgb{255, 255, 255} : Rgb{128, 128, 128};
  for (const auto& d : perception_->lastDetections()) {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const auto& c : d.corners_px) {
      canvas.square(c, 3, mark);
      centre += c / 4.0;
    }
    canvas.number(centre, d.id, Rgb{255, 220, 0});
  }
  if (est.found && pad_radius_m_ > 0.0) {
    const deckland::CameraModel& camera = perception_->detector().camera();
    const Eigen::Vector3d o_c = est.cMp * Eigen::Vector3d::Zero();
    const std::array<Rgb, 3> colours = {Rgb{255, 0, 0}, Rgb{0, 255, 0}, Rgb{0, 80, 255}};
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d end_c = est.cMp * (pad_radius_m_ * Eigen::Vector3d::Unit(axis));
      if (o_c.z() > 0.01 && end_c.z() > 0.01) {  // in front of the camera
        canvas.line(camera.project(o_c), camera.project(end_c), colours[axis]);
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
  for (ImageProblem p : {ImageProblem::kEncoding, ImageProblem::kEmpty, ImageProblem::kTooLarge,
                         ImageProblem::kStepTooShort, ImageProblem::kTruncated}) {
    stat.add(std::string("images refused: ") + toString(p), image_problems_[static_cast<int>(p)]);
  }
  stat.add("images without camera_info", no_camera_info_);
  stat.add("bad camera_info", bad_camera_info_);
  stat.add("dropped stamps too old", gate_.tooOld());
  stat.add("dropped stamps in the future", gate_.inFuture());
  stat.add("dropped stamps out of order", gate_.outOfOrder());
  stat.add("dropped stamps zero", gate_.zero());
  stat.add("camera_info dropped (stamps)", info_gate_.rejected());
  stat.add("image transport", transport_);
  stat.add("rectified input", rectified_ ? "yes" : "no");
}

}  // namespace deckland_ros
