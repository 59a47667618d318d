#pragma once
/// \file
/// \brief A CPU renderer of the pad as a camera sees it (tests, demo, evaluation; no OpenGL).
///
/// Ray casting: every pixel is split into `supersampling` x `supersampling` sub-pixels; each
/// sub-pixel is undistorted with the CameraModel (plumb_bob), cast as a ray from the camera
/// optical centre and intersected with the pad plane (z = 0 of the pad frame). The hit shows the
/// cell of a tag bitmap (deckland::tagBitmap, the AprilTag library's own image), the white pad
/// surface, or the darker sea around it. Sub-pixel values are averaged (anti-aliasing), then an
/// optional Gaussian blur and seeded Gaussian noise are applied.

#include <Eigen/Geometry>

#include <cstdint>

#include "deckland/perception/camera_model.h"
#include "deckland/image.h"
#include "deckland/perception/pad_layout.h"

namespace deckland {

/// How a synthetic view looks. Intensities are 8-bit grey levels.
struct SyntheticViewConfig {
  int supersampling = 3;       ///< sub-pixels per pixel edge (1: no anti-aliasing)
  double black_level = 25.0;   ///< tag black cells
  double white_level = 230.0;  ///< tag white cells and the pad surface
  double sea_level = 70.0;     ///< background outside the pad (and behind the camera)
  double sea_texture = 15.0;   ///< amplitude of a smooth pattern on the sea (0: uniform)
  double blur_sigma_px = 0.0;  ///< Gaussian blur after sampling, pixels (0: none)
  double noise_sigma = 0.0;    ///< additive Gaussian noise, grey levels (0: none)
  std::uint32_t seed = 1;      ///< seed of the noise

  /// Positive supersampling (<= 8), levels in [0, 255], non-negative blur and noise.
  /// Throws InputError.
  void validate() const;
};

/// \brief Render the pad seen by `camera` with the pad at pose `cMp` (pad in camera optical, m).
///
/// When `layout.size_m` is 0 x 0 the pad surface is the tags' bounding box plus a 5 cm margin.
GrayImage renderPadView(const PadLayout& layout, const CameraModel& camera,
                        const Eigen::Isometry3d& cMp, const SyntheticViewConfig& config = {});

/// \brief A camera pose looking at the pad: the camera's optical centre at `height_m` above the
/// pad point (`x_m`, `y_m`) (pad frame), tilted `off_nadir_rad` from looking straight down, the
/// tilt towards the azimuth `tilt_azimuth_rad` (about the pad's z), and the image's "up" turned by
/// `yaw_rad` about the optical axis. Returns cMp (pad in camera optical).
Eigen::Isometry3d lookDownPose(double height_m, double x_m, double y_m, double off_nadir_rad,
                               double tilt_azimuth_rad, double yaw_rad);

/// The same tilt and turn, with the camera placed so that its optical axis meets the pad plane at
/// pad point (`aim_x_m`, `aim_y_m`) (the image centre shows that point); `height_m` is still the
/// optical centre's height above the pad plane.
Eigen::Isometry3d aimedPose(double height_m, double aim_x_m, double aim_y_m, double off_nadir_rad,
                            double tilt_azimuth_rad, double yaw_rad);

}  // namespace deckland
