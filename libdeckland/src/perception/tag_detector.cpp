#include "deckland/perception/tag_detector.h"

#include <apriltag/apriltag.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "deckland/input_error.h"
#include "deckland/perception/tag_family.h"
#include "perception/planar_pose.h"
#include "perception/shared_tag_family.h"

namespace deckland {

void DetectorConfig::validate() const {
  auto bad = [](const std::string& field, const std::string& msg) {
    throw InputError("", 0, field, msg);
  };
  if (!(decimation >= 1.0 && decimation <= 8.0)) bad("decimation", "expected 1 .. 8");
  if (threads < 1 || threads > 64) bad("threads", "expected 1 .. 64");
  if (!(quad_sigma >= 0.0 && quad_sigma <= 10.0)) bad("quad_sigma", "expected 0 .. 10 pixels");
  if (!(decode_sharpening >= 0.0 && decode_sharpening <= 10.0))
    bad("decode_sharpening", "expected 0 .. 10");
  if (!(min_decision_margin >= 0.0 && min_decision_margin <= 255.0))
    bad("min_decision_margin", "expected 0 .. 255 grey levels");
  if (!(ambiguity_ratio >= 1.0 && ambiguity_ratio <= 100.0))
    bad("ambiguity_ratio", "expected 1 .. 100");
  if (!(ambiguity_margin_px >= 0.0 && ambiguity_margin_px <= 100.0))
    bad("ambiguity_margin_px", "expected 0 .. 100 pixels");
}

namespace {

struct TagModel {
  const TagSpec* spec = nullptr;
  std::vector<std::uint8_t> bitmap;
  int cells = 0;
  double cell_m = 0.0;
  std::vector<detail::Correspondence> corners;  // object points; ideal_px filled per detection
};

double bilinear(const GrayImageView& im, double x, double y, bool* inside) {
  if (!(x >= 0.0 && y >= 0.0 && x <= im.width - 1.0 && y <= im.height - 1.0)) {
    *inside = false;
    return 0.0;
  }
  *inside = true;
  const int x0 = std::min(static_cast<int>(x), im.width - 2 < 0 ? 0 : im.width - 2);
  const int y0 = std::min(static_cast<int>(y), im.height - 2 < 0 ? 0 : im.height - 2);
  const double ax = x - x0, ay = y - y0;
  const std::uint8_t* r0 = im.data + static_cast<std::size_t>(y0) * im.stride;
  const std::uint8_t* r1 = r0 + im.stride;
  const int x1 = std::min(x0 + 1, im.width - 1);
  const double top = (1 - ax) * r0[x0] + ax * r0[x1];
  const double bot = (1 - ax) * r1[x0] + ax * r1[x1];
  return (1 - ay) * top + ay * bot;
}

// Homography from the tag plane (tag frame x, y in m) to image pixels through 4 corners.
Eigen::Matrix3d cornerHomography(const std::array<Eigen::Vector3d, 4>& obj,
                                 const std::array<Eigen::Vector2d, 4>& px) {
  // Four correspondences fix H exactly; with H(2,2) = 1 (the tag centre is in front of the
  // camera, so it does not map to infinity) that is an 8x8 linear system.
  Eigen::Matrix<double, 8, 8> A;
  Eigen::Matrix<double, 8, 1> b;
  for (int i = 0; i < 4; ++i) {
    const double X = obj[i].x(), Y = obj[i].y(), x = px[i].x(), y = px[i].y();
    A.row(2 * i) << X, Y, 1, 0, 0, 0, -x * X, -x * Y;
    A.row(2 * i + 1) << 0, 0, 0, X, Y, 1, -y * X, -y * Y;
    b(2 * i) = x;
    b(2 * i + 1) = y;
  }
  const Eigen::Matrix<double, 8, 1> h = A.partialPivLu().solve(b);
  Eigen::Matrix3d H;
  H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  return H;
}

// See the file comment of tag_detector.h.
double decisionMargin(const GrayImageView& im, const TagModel& model,
                      const std::array<Eigen::Vector2d, 4>& corners_px) {
  const double s = model.spec->size_m;
  const std::array<Eigen::Vector3d, 4> obj{
      {{-s / 2, -s / 2, 0}, {s / 2, -s / 2, 0}, {s / 2, s / 2, 0}, {-s / 2, s / 2, 0}}};
  const Eigen::Matrix3d H = cornerHomography(obj, corners_px);
  const int n = model.cells;
  const double half = 0.5 * n * model.cell_m;
  double sum_w = 0, sum_b = 0;
  int cnt_w = 0, cnt_b = 0;
  std::vector<std::pair<double, bool>> samples;
  samples.reserve(n * n);
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < n; ++col) {
      const double u = (col + 0.5) * model.cell_m - half;
      const double v = half - (row + 0.5) * model.cell_m;
      const Eigen::Vector3d p = H * Eigen::Vector3d(u, v, 1.0);
      bool inside = false;
      const double val = bilinear(im, p.x() / p.z(), p.y() / p.z(), &inside);
      if (!inside) continue;
      const bool white = model.bitmap[static_cast<std::size_t>(row) * n + col] != 0;
      samples.emplace_back(val, white);
      if (white) {
        sum_w += val;
        ++cnt_w;
      } else {
        sum_b += val;
        ++cnt_b;
      }
    }
  }
  if (cnt_w == 0 || cnt_b == 0) return 0.0;
  const double thr = 0.5 * (sum_w / cnt_w + sum_b / cnt_b);
  std::vector<double> margins;
  margins.reserve(samples.size());
  for (const auto& [val, white] : samples) margins.push_back(white ? val - thr : thr - val);
  const std::size_t quarter = std::max<std::size_t>(1, margins.size() / 4);
  std::nth_element(margins.begin(), margins.begin() + quarter, margins.end());
  double worst = 0.0;
  for (std::size_t i = 0; i < quarter; ++i) worst += margins[i];
  return worst / quarter;
}

double quadArea(const std::array<Eigen::Vector2d, 4>& c) {
  double a = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& p = c[i];
    const Eigen::Vector2d& q = c[(i + 1) % 4];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * std::abs(a);
}

}  // namespace

struct TagDetector::Impl {
  PadLayout layout;
  CameraModel camera;
  DetectorConfig config;
  detail::Intrinsics k{};
  apriltag_detector_t* detector = nullptr;
  std::map<int, TagModel> models;

  Impl(PadLayout l, CameraModel c, DetectorConfig cfg)
      : layout(std::move(l)), camera(std::move(c)), config(cfg) {
    detector = detail::createTagDetector(layout.family);
  }
  ~Impl() { detail::destroyTagDetector(detector); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
};

TagDetector::TagDetector(PadLayout layout, CameraModel camera, DetectorConfig config) {
  layout.validate();
  camera.validate();
  config.validate();
  impl_ = std::make_unique<Impl>(std::move(layout), std::move(camera), config);
  Impl& m = *impl_;
  m.k = {m.camera.fx, m.camera.fy, m.camera.cx, m.camera.cy};
  m.detector->quad_decimate = static_cast<float>(config.decimation);
  m.detector->nthreads = config.threads;
  m.detector->quad_sigma = static_cast<float>(config.quad_sigma);
  m.detector->refine_edges = config.refine_edges;
  m.detector->decode_sharpening = config.decode_sharpening;
  const auto info = tagFamilyInfo(m.layout.family);
  for (const TagSpec& spec : m.layout.tags) {
    TagModel model;
    model.spec = &spec;
    model.bitmap = tagBitmap(m.layout.family, spec.id, &model.cells);
    model.cell_m = spec.size_m / info->width_at_border;
    const double s = spec.size_m;
    for (const Eigen::Vector3d& o :
         {Eigen::Vector3d(-s / 2, -s / 2, 0), Eigen::Vector3d(s / 2, -s / 2, 0),
          Eigen::Vector3d(s / 2, s / 2, 0), Eigen::Vector3d(-s / 2, s / 2, 0)}) {
      model.corners.push_back({o, Eigen::Vector2d::Zero()});
    }
    m.models.emplace(spec.id, std::move(model));
  }
}

TagDetector::~TagDetector() = default;
TagDetector::TagDetector(TagDetector&&) noexcept = default;
TagDetector& TagDetector::operator=(TagDetector&&) noexcept = default;

const PadLayout& TagDetector::layout() const { return impl_->layout; }
const CameraModel& TagDetector::camera() const { return impl_->camera; }
const DetectorConfig& TagDetector::config() const { return impl_->config; }

std::vector<TagDetection> TagDetector::detect(const GrayImageView& image) {
  return detectInRegion(image, {0, 0, image.width, image.height}, impl_->config.decimation);
}

std::vector<TagDetection> TagDetector::detectInRegion(const GrayImageView& image,
                                                      const ImageRegion& region,
                                                      double decimation) {
  Impl& m = *impl_;
  if (image.empty()) throw InputError("", 0, "image", "empty image (no data or zero size)");
  if (image.stride < image.width)
    throw InputError("", 0, "image",
                     "stride " + std::to_string(image.stride) + " is smaller than the width " +
                         std::to_string(image.width));
  if (image.width != m.camera.width_px || image.height != m.camera.height_px) {
    throw InputError("", 0, "image",
                     "image is " + std::to_string(image.width) + "x" +
                         std::to_string(image.height) + " but camera '" + m.camera.name +
                         "' is calibrated for " + std::to_string(m.camera.width_px) + "x" +
                         std::to_string(m.camera.height_px));
  }
  if (!(decimation >= 1.0 && decimation <= 8.0))
    throw InputError("", 0, "decimation", "expected 1 .. 8");
  const int x0 = std::clamp(region.x, 0, image.width);
  const int y0 = std::clamp(region.y, 0, image.height);
  const int x1 = std::clamp(region.x + std::max(region.width, 0), x0, image.width);
  const int y1 = std::clamp(region.y + std::max(region.height, 0), y0, image.height);
  if (x1 - x0 < 8 || y1 - y0 < 8) return {};
  m.detector->quad_decimate = static_cast<float>(decimation);
  // The region in place: AprilTag reads rows of `width` bytes `stride` apart and does not write
  // into the image.
  image_u8_t im{
      x1 - x0, y1 - y0, image.stride,
      const_cast<std::uint8_t*>(image.data + static_cast<std::size_t>(y0) * image.stride + x0)};
  zarray_t* found = apriltag_detector_detect(m.detector, &im);
  std::vector<int> ids;
  std::vector<std::array<Eigen::Vector2d, 4>> polys;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(found, i, &det);
    ids.push_back(det->id);
    std::array<Eigen::Vector2d, 4> p;
    for (int c = 0; c < 4; ++c) p[c] = Eigen::Vector2d(det->p[c][0], det->p[c][1]);
    polys.push_back(p);
  }
  apriltag_detections_destroy(found);

  std::map<int, TagDetection> best;
  for (std::size_t i = 0; i < ids.size() && i < polys.size(); ++i) {
    const auto it = m.models.find(ids[i]);
    if (it == m.models.end()) continue;  // not a tag of this pad
    TagModel& model = it->second;
    TagDetection d;
    d.id = ids[i];
    d.size_m = model.spec->size_m;
    for (int c = 0; c < 4; ++c) {
      // AprilTag puts pixel centres at +0.5 (the top-left pixel spans [0, 1]); deckland, ROS and
      // OpenCV put them at integer coordinates.
      d.corners_px[c] = polys[i][c] + Eigen::Vector2d(x0 - 0.5, y0 - 0.5);
      d.corners_ideal_px[c] = m.camera.undistortToIdealPixel(d.corners_px[c]);
      model.corners[c].ideal_px = d.corners_ideal_px[c];
    }
    d.decision_margin = decisionMargin(image, model, d.corners_px);
    if (!(d.decision_margin >= m.config.min_decision_margin)) continue;
    d.area_px2 = quadArea(d.corners_px);

    const detail::PoseFit init = detail::homographyPose(model.corners, m.k);
    if (!init.ok) continue;
    const detail::PoseFit fit = detail::refinePose(model.corners, m.k, init.cMo);
    if (!fit.ok) continue;
    constexpr double kDistinctRad = 1.0 * M_PI / 180.0;
    detail::PoseFit alt =
        detail::rivalPose(model.corners, m.k, fit, Eigen::Vector3d::Zero(), kDistinctRad);
    const bool has_rival = alt.ok;
    if (!has_rival) alt = fit;
    const bool swap = alt.rms_px < fit.rms_px;
    const detail::PoseFit& first = swap ? alt : fit;
    const detail::PoseFit& second = swap ? fit : alt;
    d.cMt = first.cMo;
    d.reprojection_error_px = first.rms_px;
    d.covariance = first.covariance;
    d.cMt_alt = second.cMo;
    d.alt_reprojection_error_px = second.rms_px;
    // No other minimum within +-20 deg: the pose stands. Otherwise it must fit clearly better.
    d.ambiguous = has_rival && !(second.rms_px > m.config.ambiguity_ratio * first.rms_px &&
                                 second.rms_px > first.rms_px + m.config.ambiguity_margin_px);
    auto [pos, inserted] = best.emplace(d.id, d);
    if (!inserted && d.decision_margin > pos->second.decision_margin) pos->second = d;
  }
  std::vector<TagDetection> out;
  out.reserve(best.size());
  for (auto& [id, d] : best) out.push_back(std::move(d));
  return out;
}

}  // namespace deckland
