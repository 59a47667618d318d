#pragma once
// Shared helpers of the perception tests: the shipped pad and camera, views at known poses, errors.
#include <Eigen/Geometry>

#include <cmath>
#include <ostream>
#include <string>

#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/synthetic_view.h"

namespace deckland_test {

inline deckland::PadLayout shippedPad() {
  return deckland::loadPadLayout(DECKLAND_SOURCE_DIR "/config/pad.yaml");
}
inline deckland::CameraModel shippedCamera() {
  return deckland::loadCameraModel(DECKLAND_SOURCE_DIR "/config/camera.yaml");
}

inline double deg(double rad) { return rad * 180.0 / M_PI; }
inline double rad(double deg) { return deg * M_PI / 180.0; }

inline double positionError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}
inline double angleError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

/// A view of the pad: the camera `height_m` above the pad, tilted and turned, its image centre on
/// pad point (x, y).
struct View {
  std::string name;
  double height_m;
  double x_m, y_m;
  double off_nadir_deg, azimuth_deg, yaw_deg;
  double noise;
  double blur;
};

inline void PrintTo(const View& v, std::ostream* os) { *os << v.name; }

inline Eigen::Isometry3d poseOf(const View& v) {
  return deckland::aimedPose(v.height_m, v.x_m, v.y_m, rad(v.off_nadir_deg), rad(v.azimuth_deg),
                             rad(v.yaw_deg));
}

inline deckland::GrayImage render(const deckland::PadLayout& pad, const deckland::CameraModel& cam,
                                  const View& v, unsigned seed = 7) {
  deckland::SyntheticViewConfig cfg;
  cfg.noise_sigma = v.noise;
  cfg.blur_sigma_px = v.blur;
  cfg.seed = seed;
  return deckland::renderPadView(pad, cam, poseOf(v), cfg);
}

}  // namespace deckland_test
