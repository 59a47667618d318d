#pragma once
// Views of the pad shared by the perception benchmark and evaluation: seeded random poses.
#include <cmath>
#include <random>
#include <vector>

#include "deckland/perception/synthetic_view.h"

namespace deckland_bench {

struct SweepView {
  double height_m, aim_x_m, aim_y_m, off_nadir_rad, azimuth_rad, yaw_rad, noise, blur;
  unsigned seed;
  Eigen::Isometry3d cMp() const {
    return deckland::aimedPose(height_m, aim_x_m, aim_y_m, off_nadir_rad, azimuth_rad, yaw_rad);
  }
};

/// `n` views: height uniform in [h_min, h_max] m, off nadir uniform in [0, max_tilt] rad, azimuth
/// and yaw uniform, the image centre on a pad point within +-aim_m of the centre, noise sigma
/// uniform in [0, 4] grey levels, blur sigma uniform in [0, 0.8] px.
inline std::vector<SweepView> sweepViews(int n, unsigned seed, double h_min = 0.3,
                                         double h_max = 4.0, double max_tilt = 30.0 * M_PI / 180.0,
                                         double aim_m = 0.3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<SweepView> out;
  for (int i = 0; i < n; ++i) {
    SweepView v;
    v.height_m = h_min + (h_max - h_min) * u(rng);
    v.aim_x_m = aim_m * (2 * u(rng) - 1);
    v.aim_y_m = aim_m * (2 * u(rng) - 1);
    v.off_nadir_rad = max_tilt * u(rng);
    v.azimuth_rad = 2 * M_PI * u(rng);
    v.yaw_rad = 2 * M_PI * u(rng);
    v.noise = 4.0 * u(rng);
    v.blur = 0.8 * u(rng);
    v.seed = seed * 7919u + static_cast<unsigned>(i);
    out.push_back(v);
  }
  return out;
}

inline deckland::GrayImage renderSweepView(const deckland::PadLayout& pad,
                                           const deckland::CameraModel& cam, const SweepView& v) {
  deckland::SyntheticViewConfig cfg;
  cfg.noise_sigma = v.noise;
  cfg.blur_sigma_px = v.blur;
  cfg.seed = v.seed;
  return deckland::renderPadView(pad, cam, v.cMp(), cfg);
}

}  // namespace deckland_bench
