#include "deckland/perception/synthetic_view.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "deckland/input_error.h"
#include "deckland/perception/tag_family.h"

namespace deckland {

void SyntheticViewConfig::validate() const {
  auto bad = [](const std::string& field, const std::string& msg) {
    throw InputError("", 0, field, msg);
  };
  if (supersampling < 1 || supersampling > 8) bad("supersampling", "expected 1 .. 8");
  for (double level : {black_level, white_level, sea_level}) {
    if (!(level >= 0.0 && level <= 255.0)) bad("levels", "expected grey levels in [0, 255]");
  }
  if (!(sea_texture >= 0.0 && sea_texture <= 255.0)) bad("sea_texture", "expected [0, 255]");
  if (!(blur_sigma_px >= 0.0 && blur_sigma_px <= 20.0)) bad("blur_sigma_px", "expected [0, 20]");
  if (!(noise_sigma >= 0.0 && noise_sigma <= 128.0)) bad("noise_sigma", "expected [0, 128]");
}

namespace {

struct TagRaster {
  Eigen::Matrix2d R_tp;  // pad plane (x, y) to tag plane (x, y)
  Eigen::Vector2d t_tp;
  double half_printed_m = 0.0;  // half the printed edge (quiet border included)
  double cell_m = 0.0;
  int cells = 0;
  std::vector<std::uint8_t> bitmap;
};

// Separable Gaussian blur of a float image, borders clamped.
void gaussianBlur(std::vector<float>& img, int w, int h, double sigma) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<float> kernel(2 * radius + 1);
  float sum = 0.0f;
  for (int i = -radius; i <= radius; ++i) {
    kernel[i + radius] = static_cast<float>(std::exp(-0.5 * i * i / (sigma * sigma)));
    sum += kernel[i + radius];
  }
  for (float& k : kernel) k /= sum;
  std::vector<float> tmp(img.size());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float acc = 0.0f;
      for (int i = -radius; i <= radius; ++i) {
        const int xx = std::clamp(x + i, 0, w - 1);
        acc += kernel[i + radius] * img[static_cast<std::size_t>(y) * w + xx];
      }
      tmp[static_cast<std::size_t>(y) * w + x] = acc;
    }
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      float acc = 0.0f;
      for (int i = -radius; i <= radius; ++i) {
        const int yy = std::clamp(y + i, 0, h - 1);
        acc += kernel[i + radius] * tmp[static_cast<std::size_t>(yy) * w + x];
      }
      img[static_cast<std::size_t>(y) * w + x] = acc;
    }
  }
}

}  // namespace

GrayImage renderPadView(const PadLayout& layout, const CameraModel& camera,
                        const Eigen::Isometry3d& cMp, const SyntheticViewConfig& config) {
  camera.validate();
  config.validate();
  const auto info = tagFamilyInfo(layout.family);
  if (!info)
    throw InputError(layout.source, 0, "family", "unknown AprilTag family " + layout.family);

  std::vector<TagRaster> tags;
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  for (const TagSpec& spec : layout.tags) {
    TagRaster r;
    const Eigen::Isometry3d tMp = spec.pMt().inverse();
    r.R_tp = tMp.linear().topLeftCorner<2, 2>();
    r.t_tp = tMp.translation().head<2>();
    r.bitmap = tagBitmap(layout.family, spec.id, &r.cells);
    r.cell_m = spec.size_m / info->width_at_border;
    r.half_printed_m = 0.5 * r.cell_m * r.cells;
    for (const auto& c : spec.cornersInPad()) {
      lo = lo.cwiseMin(c.head<2>());
      hi = hi.cwiseMax(c.head<2>());
    }
    tags.push_back(std::move(r));
  }
  Eigen::Vector2d pad_lo, pad_hi;
  if (layout.size_m.x() > 0 && layout.size_m.y() > 0) {
    pad_lo = -0.5 * layout.size_m;
    pad_hi = 0.5 * layout.size_m;
  } else {
    pad_lo = lo - Eigen::Vector2d(0.05, 0.05);
    pad_hi = hi + Eigen::Vector2d(0.05, 0.05);
  }

  // A pad-plane point (X, Y, 0) images at [r1 r2 t] (X, Y, 1) ~ (x, y, 1): G = [r1 r2 t]^-1 maps a
  // normalised image point back to the plane; the third coordinate is 1/depth (> 0 in front).
  Eigen::Matrix3d M;
  M.col(0) = cMp.linear().col(0);
  M.col(1) = cMp.linear().col(1);
  M.col(2) = cMp.translation();
  const Eigen::Matrix3d G = M.inverse();
  const bool plane_invertible = G.allFinite();
  const int w = camera.width_px, h = camera.height_px, ss = config.supersampling;

  auto shade = [&](const Eigen::Vector2d& ideal_xn) -> double {
    if (!plane_invertible) return config.sea_level;
    const Eigen::Vector3d g = G * Eigen::Vector3d(ideal_xn.x(), ideal_xn.y(), 1.0);
    if (!(g.z() > 1e-12)) return config.sea_level;  // the ray misses the plane (or hits behind)
    const Eigen::Vector2d hit(g.x() / g.z(), g.y() / g.z());
    if (hit.x() >= pad_lo.x() && hit.x() <= pad_hi.x() && hit.y() >= pad_lo.y() &&
        hit.y() <= pad_hi.y()) {
      for (const TagRaster& t : tags) {
        const Eigen::Vector2d q = t.R_tp * hit + t.t_tp;
        if (std::abs(q.x()) < t.half_printed_m && std::abs(q.y()) < t.half_printed_m) {
          const int col =
              std::clamp(static_cast<int>((q.x() + t.half_printed_m) / t.cell_m), 0, t.cells - 1);
          const int row =
              std::clamp(static_cast<int>((t.half_printed_m - q.y()) / t.cell_m), 0, t.cells - 1);
          return t.bitmap[static_cast<std::size_t>(row) * t.cells + col] ? config.white_level
                                                                         : config.black_level;
        }
      }
      return config.white_level;
    }
    // A smooth, cheap pattern on the sea: the product of two triangle waves (periods ~0.9, 1.3 m).
    auto tri = [](double a) { return 2.0 * std::abs(a - std::floor(a) - 0.5) * 2.0 - 1.0; };
    return config.sea_level +
           config.sea_texture * tri(1.1 * hit.x() + 0.2) * tri(0.8 * hit.y() + 0.1);
  };

  // Undistort the pixel-corner lattice once (corners at half-integer pixel coordinates) and
  // interpolate the sub-pixels bilinearly: the lens mapping is smooth at the scale of a pixel.
  std::vector<Eigen::Vector2d> lattice(static_cast<std::size_t>(w + 1) * (h + 1));
  for (int y = 0; y <= h; ++y) {
    for (int x = 0; x <= w; ++x) {
      lattice[static_cast<std::size_t>(y) * (w + 1) + x] =
          camera.undistortPixel(Eigen::Vector2d(x - 0.5, y - 0.5));
    }
  }
  std::vector<float> acc(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const Eigen::Vector2d& c00 = lattice[static_cast<std::size_t>(y) * (w + 1) + x];
      const Eigen::Vector2d& c10 = lattice[static_cast<std::size_t>(y) * (w + 1) + x + 1];
      const Eigen::Vector2d& c01 = lattice[static_cast<std::size_t>(y + 1) * (w + 1) + x];
      const Eigen::Vector2d& c11 = lattice[static_cast<std::size_t>(y + 1) * (w + 1) + x + 1];
      double sum = 0.0;
      for (int sy = 0; sy < ss; ++sy) {
        const double ay = (sy + 0.5) / ss;
        for (int sx = 0; sx < ss; ++sx) {
          // Pixel centres are at integer coordinates (ROS / OpenCV convention).
          const double ax = (sx + 0.5) / ss;
          const Eigen::Vector2d xn =
              (1 - ay) * ((1 - ax) * c00 + ax * c10) + ay * ((1 - ax) * c01 + ax * c11);
          sum += shade(xn);
        }
      }
      acc[static_cast<std::size_t>(y) * w + x] = static_cast<float>(sum / (ss * ss));
    }
  }
  if (config.blur_sigma_px > 0.0) gaussianBlur(acc, w, h, config.blur_sigma_px);

  GrayImage out(w, h);
  std::mt19937 rng(config.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (std::size_t i = 0; i < acc.size(); ++i) {
    double v = acc[i];
    if (config.noise_sigma > 0.0) v += config.noise_sigma * noise(rng);
    out.pixels[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
  return out;
}

Eigen::Isometry3d lookDownPose(double height_m, double x_m, double y_m, double off_nadir_rad,
                               double tilt_azimuth_rad, double yaw_rad) {
  // Straight down: image up (-y of the optical frame) along the pad's +x, image right along -y.
  Eigen::Matrix3d pRc0;
  pRc0.col(0) = Eigen::Vector3d(0, -1, 0);
  pRc0.col(1) = Eigen::Vector3d(-1, 0, 0);
  pRc0.col(2) = Eigen::Vector3d(0, 0, -1);
  const Eigen::Vector3d tilt_axis(std::sin(tilt_azimuth_rad), -std::cos(tilt_azimuth_rad), 0.0);
  Eigen::Isometry3d pMc = Eigen::Isometry3d::Identity();
  pMc.linear() = Eigen::AngleAxisd(off_nadir_rad, tilt_axis).toRotationMatrix() * pRc0 *
                 Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pMc.translation() = Eigen::Vector3d(x_m, y_m, height_m);
  return pMc.inverse();
}

Eigen::Isometry3d aimedPose(double height_m, double aim_x_m, double aim_y_m, double off_nadir_rad,
                            double tilt_azimuth_rad, double yaw_rad) {
  const double reach = height_m * std::tan(off_nadir_rad);
  return lookDownPose(height_m, aim_x_m - reach * std::cos(tilt_azimuth_rad),
                      aim_y_m - reach * std::sin(tilt_azimuth_rad), off_nadir_rad, tilt_azimuth_rad,
                      yaw_rad);
}

}  // namespace deckland
