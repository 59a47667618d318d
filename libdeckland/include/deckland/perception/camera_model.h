#pragma once
/// \file
/// \brief Pinhole camera with plumb_bob distortion, read from a ROS `camera_calibration` YAML.
///
/// Points are in the REP-103 optical frame `camera_optical` (z along the optical axis, x right,
/// y down in the image). Pixels have their origin at the centre of the top-left pixel, as in ROS
/// and OpenCV. The distortion is OpenCV's / ROS's plumb_bob: radial k1, k2, k3 and tangential p1,
/// p2.

#include <Eigen/Core>

#include <array>
#include <string>

namespace deckland {

/// Intrinsics of one camera. Inverse of project(): undistortPixel() (up to depth).
struct CameraModel {
  std::string name;
  int width_px = 0;
  int height_px = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< camera_matrix, pixels
  /// plumb_bob coefficients {k1, k2, p1, p2, k3} (all zero: no distortion)
  std::array<double, 5> distortion{{0, 0, 0, 0, 0}};

  /// Normalised image coordinates (x/z, y/z) with distortion applied.
  Eigen::Vector2d distortNormalized(const Eigen::Vector2d& xn) const;
  /// Undo distortNormalized() by fixed-point iteration (converges for the mild lenses of drones).
  Eigen::Vector2d undistortNormalized(const Eigen::Vector2d& xd) const;

  /// A point of the camera_optical frame (m, z > 0) to its distorted pixel.
  Eigen::Vector2d project(const Eigen::Vector3d& p_c) const;
  /// A distorted pixel to undistorted normalised coordinates (x/z, y/z).
  Eigen::Vector2d undistortPixel(const Eigen::Vector2d& px) const;
  /// A distorted pixel to the pixel an ideal (distortion-free) camera with the same K would see.
  Eigen::Vector2d undistortToIdealPixel(const Eigen::Vector2d& px) const;

  bool hasDistortion() const;
  /// Positive size and focal lengths, principal point inside the image. Throws InputError.
  void validate() const;
};

/// Read a ROS camera_calibration YAML (the file camera_calibration / camera_info_manager write).
/// Only the `plumb_bob` distortion model is supported. Throws InputError naming file, line and key.
CameraModel loadCameraModel(const std::string& path);
/// The same, from YAML text; `name` stands for the file name in messages.
CameraModel parseCameraModel(const std::string& yaml_text, const std::string& name = "<camera>");

}  // namespace deckland
