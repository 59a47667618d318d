#include <gtest/gtest.h>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include <cmath>
#include <map>

#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland_sim/renderer.h"

using namespace deckland;
using namespace deckland::sim;

namespace {
struct Detected {
  std::array<Eigen::Vector2d, 4> corners;
};
std::map<int, Detected> detect(const GrayImage& img) {
  apriltag_family_t* tf = tag36h11_create();
  apriltag_detector_t* td = apriltag_detector_create();
  apriltag_detector_add_family(td, tf);
  td->quad_decimate = 1.0;
  td->nthreads = 1;
  image_u8_t im{img.width, img.height, img.width, const_cast<uint8_t*>(img.pixels.data())};
  zarray_t* dets = apriltag_detector_detect(td, &im);
  std::map<int, Detected> out;
  for (int i = 0; i < zarray_size(dets); ++i) {
    apriltag_detection_t* d;
    zarray_get(dets, i, &d);
    Detected x;
    // libapriltag puts pixel centres at (0.5, 0.5) (AprilRobotics/apriltag#121); deckland and ROS
    // at (0, 0).
    for (int k = 0; k < 4; ++k) x.corners[k] = Eigen::Vector2d(d->p[k][0] - 0.5, d->p[k][1] - 0.5);
    out[d->id] = x;
  }
  apriltag_detections_destroy(dets);
  apriltag_detector_destroy(td);
  tag36h11_destroy(tf);
  return out;
}

// Camera looking down from `height` above the pad, image top towards the pad's +x, tilted.
Eigen::Isometry3d cameraAbove(const Eigen::Vector3d& over, double height, double tilt_deg) {
  Eigen::Matrix3d wRc;
  wRc.col(0) = Eigen::Vector3d(0, -1, 0);
  wRc.col(1) = Eigen::Vector3d(-1, 0, 0);
  wRc.col(2) = Eigen::Vector3d(0, 0, -1);
  Eigen::Isometry3d wMc = Eigen::Isometry3d::Identity();
  wMc.linear() = Eigen::AngleAxisd(tilt_deg * M_PI / 180, Eigen::Vector3d::UnitY()) * wRc;
  wMc.translation() = over + Eigen::Vector3d(0, 0, height);
  return wMc;
}

struct RenderCase {
  double height, tilt_deg, deck_roll_deg, dx, dy;
};
void PrintTo(const RenderCase& c, std::ostream* os) {
  *os << "h" << c.height << "_tilt" << c.tilt_deg << "_roll" << c.deck_roll_deg;
}
class RenderTest : public ::testing::TestWithParam<RenderCase> {};
}  // namespace

TEST_P(RenderTest, DetectedTagCornersAreWhereTheGroundTruthProjectsThem) {
  const CameraModel cam = loadCameraModel(std::string(DECKLAND_SOURCE_DIR) + "/config/camera.yaml");
  const PadLayout pad = loadPadLayout(std::string(DECKLAND_SOURCE_DIR) + "/config/pad.yaml");
  ASSERT_TRUE(cam.hasDistortion());
  Renderer r(cam, pad, RenderOptions{});
  const RenderCase c = GetParam();
  Eigen::Isometry3d wMd = Eigen::Isometry3d::Identity();
  wMd.linear() =
      Eigen::AngleAxisd(c.deck_roll_deg * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  wMd.translation() = Eigen::Vector3d(2.0, -1.0, 0.5);
  const Eigen::Isometry3d wMc =
      cameraAbove(wMd.translation() + Eigen::Vector3d(c.dx, c.dy, 0), c.height, c.tilt_deg);
  const GrayImage img = r.render(wMc, wMd);
  ASSERT_EQ(img.width, 640);
  ASSERT_EQ(img.height, 480);
  const std::map<int, Detected> det = detect(img);
  const Eigen::Isometry3d cMp = wMc.inverse() * wMd;
  int expected_visible = 0;
  for (const TagSpec& t : pad.tags) {
    const auto corners = t.cornersInPad();
    bool inside = true;
    std::array<Eigen::Vector2d, 4> px;
    for (int k = 0; k < 4; ++k) {
      px[k] = cam.project(cMp * corners[k]);
      inside = inside && px[k].x() > 10 && px[k].y() > 10 && px[k].x() < 630 && px[k].y() < 470;
    }
    if (!inside) continue;
    ++expected_visible;
    SCOPED_TRACE("tag " + std::to_string(t.id));
    ASSERT_EQ(det.count(t.id), 1u);
    for (int k = 0; k < 4; ++k)
      EXPECT_LT((det.at(t.id).corners[k] - px[k]).norm(), 1.0)
          << "corner " << k << " d " << (det.at(t.id).corners[k] - px[k]).transpose();
  }
  EXPECT_GE(expected_visible, 1);
  EXPECT_EQ(static_cast<int>(det.size()), expected_visible);
}

INSTANTIATE_TEST_SUITE_P(Views, RenderTest,
                         ::testing::Values(RenderCase{2.0, 0.0, 0.0, 0.0, 0.0},
                                           RenderCase{3.0, 8.0, 3.0, 0.3, -0.2},
                                           RenderCase{1.2, -5.0, -3.0, -0.1, 0.1},
                                           RenderCase{0.5, 0.0, 0.0, 0.0, 0.0}));

TEST(RenderNoise, NoiseAndBlurChangeTheImageDeterministically) {
  const CameraModel cam = loadCameraModel(std::string(DECKLAND_SOURCE_DIR) + "/config/camera.yaml");
  const PadLayout pad = loadPadLayout(std::string(DECKLAND_SOURCE_DIR) + "/config/pad.yaml");
  RenderOptions o;
  Renderer clean(cam, pad, o);
  o.noise_std = 5;
  o.blur_sigma_px = 1.0;
  const Eigen::Isometry3d wMc = cameraAbove(Eigen::Vector3d(0, 0, 0.5), 2.0, 0);
  Eigen::Isometry3d wMd = Eigen::Isometry3d::Identity();
  wMd.translation().z() = 0.5;
  const GrayImage a = clean.render(wMc, wMd);
  GrayImage b, b2;
  {
    Renderer noisy(cam, pad, o);
    b = noisy.render(wMc, wMd);
  }
  {
    Renderer noisy(cam, pad, o);
    b2 = noisy.render(wMc, wMd);
  }
  EXPECT_EQ(b.pixels, b2.pixels);
  double diff = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    diff += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
  EXPECT_GT(diff / a.pixels.size(), 2.0);
  // Still a detectable pad.
  EXPECT_GE(detect(b).size(), 4u);
}
