#pragma once
/// \file
/// \brief AprilTag detection of the pad's tags (the AprilTag library) with per-tag poses.
///
/// For each tag of the PadLayout found in an image: its id, its four corners, a decision margin,
/// its area in the image and its pose `cMt` in the tag frame of docs/architecture.md (x towards the
/// right of the printed image, y towards its top, z out of the pad), together with the second
/// solution of the planar pose ambiguity.
///
/// Corner order: the same as TagSpec::cornersInPad(), i.e. the printed image's bottom-left,
/// bottom-right, top-right, top-left (tag frame (-s/2,-s/2), (+s/2,-s/2), (+s/2,+s/2),
/// (-s/2,+s/2)). AprilTag returns its corners `p[0..3]` in this order; test/TagDetectorTest.cpp
/// checks it on rendered views. Pixel coordinates follow ROS / OpenCV (the centre of the top-left
/// pixel is (0, 0)); AprilTag's are 0.5 px larger (its top-left pixel spans [0, 1]), which is
/// subtracted.
///
/// Lens distortion: the corners are undistorted (plumb_bob) with
/// CameraModel::undistortToIdealPixel() and the poses are computed for the distortion-free camera
/// of the same K: a planar homography (DLT) gives a first pose, which Gauss-Newton refines on the
/// reprojection error (the cost of ViSP's vpPose::VIRTUAL_VS, written with fixed-size Eigen
/// matrices because vpPose costs ~0.1 ms a call, a tenth of the whole detection budget).
///
/// Decision margin: deckland measures its own rather than taking AprilTag's `decision_margin` (a
/// mean over all cells, which a tag partly hidden or in texture lowers less): every cell of the
/// decoded tag's bitmap is sampled at its centre (bilinear, through the homography of the detected
/// corners); with the threshold midway between the mean black and mean white cell, a cell's margin
/// is its signed distance to the threshold (positive on the expected side), and the tag's decision
/// margin is the mean of its worst quarter of cells, in grey levels. A crisp tag of contrast C
/// scores about C/2; blur, noise, a partly hidden tag or a false detection in texture score lower.

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "deckland/perception/camera_model.h"
#include "deckland/image.h"
#include "deckland/perception/pad_layout.h"

namespace deckland {

/// Settings of the AprilTag detector and of the per-tag pose.
struct DetectorConfig {
  /// AprilTag quad_decimate: detect quads on an image this many times smaller (1: full size).
  /// 2 finds the 0.20 m tags of config/pad.yaml from 4 m at 640x480 and halves the time.
  double decimation = 2.0;
  int threads = 1;                  ///< AprilTag worker threads (>= 1)
  double quad_sigma = 0.0;          ///< Gaussian blur before quad detection, pixels (0: none)
  bool refine_edges = true;         ///< AprilTag refine_edges
  double decode_sharpening = 0.25;  ///< AprilTag decode_sharpening
  /// Detections whose decision margin (see the file comment) is below this are dropped, grey
  /// levels. With 12, the 26 px tags of a 4 m view (contrast 205 grey levels, blurred by 1.5 px:
  /// margin ~30) and sharp tags of contrast >= ~30 pass; faint quads whose cells barely clear the
  /// threshold do not.
  double min_decision_margin = 12.0;
  /// The second pose of the planar ambiguity counts as a rival (TagDetection::ambiguous) unless
  /// its RMS reprojection error exceeds both ambiguity_ratio x and ambiguity_margin_px + the
  /// best's.
  double ambiguity_ratio = 2.0;
  double ambiguity_margin_px = 0.3;

  /// Decimation in [1, 8], threads in [1, 64], non-negative margin and blur, ratio >= 1.
  /// Throws InputError naming the field.
  void validate() const;
};

/// One tag of the layout found in an image.
struct TagDetection {
  int id = 0;
  double size_m = 0.0;  ///< edge of the black square (from the layout), m
  /// Corners as detected (distorted pixels), in the order of TagSpec::cornersInPad().
  std::array<Eigen::Vector2d, 4> corners_px;
  /// The same corners undistorted: pixels of the distortion-free camera with the same K.
  std::array<Eigen::Vector2d, 4> corners_ideal_px;
  double decision_margin = 0.0;  ///< grey levels (see the file comment)
  double area_px2 = 0.0;         ///< area of the corner quadrilateral in the image, px^2
  Eigen::Isometry3d cMt = Eigen::Isometry3d::Identity();  ///< tag in camera optical, m (best)
  double reprojection_error_px = 0.0;                     ///< RMS over the 4 corners, of cMt
  /// Covariance of [t (m); theta-u (rad)] of cMt in the camera frame, from the residuals.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  /// The other local minimum of the planar pose problem (the "flipped" pose) and its error.
  Eigen::Isometry3d cMt_alt = Eigen::Isometry3d::Identity();
  double alt_reprojection_error_px = 0.0;
  /// true when cMt_alt fits the corners almost as well as cMt: this tag alone cannot tell which
  /// of the two is right (typical of a small tag seen nearly head-on).
  bool ambiguous = false;
};

/// \brief Finds the tags of one pad layout in grayscale images of one camera.
///
/// \code
///   deckland::TagDetector detector(layout, camera);
///   for (const deckland::TagDetection& d : detector.detect(view)) use(d.id, d.cMt);
/// \endcode
/// Not thread-safe (one detector per thread); movable, not copyable.
class TagDetector {
 public:
  /// Validates the layout, the camera and the config (InputError).
  TagDetector(PadLayout layout, CameraModel camera, DetectorConfig config = {});
  ~TagDetector();
  TagDetector(TagDetector&&) noexcept;
  TagDetector& operator=(TagDetector&&) noexcept;
  TagDetector(const TagDetector&) = delete;
  TagDetector& operator=(const TagDetector&) = delete;

  /// \brief Detect the layout's tags in `image`, ascending by id (one detection per id at most:
  /// when an id is seen twice, the one of larger margin is kept).
  ///
  /// Throws InputError when the image is empty, its stride is below its width, or its size is not
  /// the camera's (a pose from a wrongly sized image would be silently wrong).
  std::vector<TagDetection> detect(const GrayImageView& image);

  /// \brief The same, searching only `region` of `image` (clipped to it; a region under 8 px on a
  /// side gives nothing) at the quad decimation `decimation` [1, 8] for this call. Corners and
  /// poses are in the whole image's pixels, as detect() gives them; with the region's origin on a
  /// multiple of 4 x decimation, tags well inside it come out as detect() finds them at that
  /// decimation.
  std::vector<TagDetection> detectInRegion(const GrayImageView& image, const ImageRegion& region,
                                           double decimation);

  /// \brief Builds `family`'s decoding table now, once per process (tens of milliseconds and
  /// ~19 MB for tag36h11), where the first detector of the family would build it; every detector
  /// of the process shares it. A program that forks workers calls this first so that they inherit
  /// the table. Throws InputError for an unknown family.
  static void prepareFamily(const std::string& family);

  const PadLayout& layout() const;
  const CameraModel& camera() const;
  const DetectorConfig& config() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace deckland
