// The CPU renderer of synthetic pad views.
#include <gtest/gtest.h>

#include "PerceptionTestUtil.h"
#include "deckland/input_error.h"
#include "deckland/perception/synthetic_view.h"

using namespace deckland;
using namespace deckland_test;

TEST(SyntheticView, NadirPoseLooksAtThePadCentre) {
  const CameraModel cam = shippedCamera();
  const Eigen::Isometry3d cMp = lookDownPose(2.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(cMp.translation().z(), 2.0, 1e-12);
  const Eigen::Vector2d c = cam.project(cMp * Eigen::Vector3d::Zero());
  EXPECT_NEAR(c.x(), cam.cx, 1e-9);
  EXPECT_NEAR(c.y(), cam.cy, 1e-9);
  // Image up is the pad's +x (the bow): a point ahead of the centre is higher in the image.
  EXPECT_LT(cam.project(cMp * Eigen::Vector3d(0.2, 0, 0)).y(), cam.cy - 10);
  // The pad's z points back at the camera.
  EXPECT_LT(cMp.linear().col(2).z(), -0.99);
}

TEST(SyntheticView, DrawsTagsPadAndSea) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  const Eigen::Isometry3d cMp = lookDownPose(1.5, 0.0, 0.0, 0.0, 0.0, 0.0);
  SyntheticViewConfig cfg;
  cfg.sea_texture = 0.0;
  const GrayImage im = renderPadView(pad, cam, cMp, cfg);
  ASSERT_EQ(im.width, cam.width_px);
  ASSERT_EQ(im.height, cam.height_px);
  auto at = [&](const Eigen::Vector3d& p_pad) {
    const Eigen::Vector2d px = cam.project(cMp * p_pad);
    return static_cast<int>(
        im.at(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y()))));
  };
  const TagSpec& tag0 = *pad.find(0);
  // A point just inside the black square's edge is black; the pad between tags is white; the
  // sea beyond the pad is sea.
  EXPECT_NEAR(at(tag0.position_m + Eigen::Vector3d(0.095, 0.0, 0.0)), cfg.black_level, 2);
  EXPECT_NEAR(at(Eigen::Vector3d(0.0, 0.21, 0.0)), cfg.white_level, 2);
  EXPECT_NEAR(at(Eigen::Vector3d(0.0, 0.45, 0.0)), cfg.sea_level, 2);
}

TEST(SyntheticView, NoiseIsSeeded) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  const View v{"n", 1.0, 0, 0, 10, 30, 0, 4.0, 0.6};
  const GrayImage a = render(pad, cam, v, 3), b = render(pad, cam, v, 3),
                  c = render(pad, cam, v, 4);
  EXPECT_EQ(a.pixels, b.pixels);
  EXPECT_NE(a.pixels, c.pixels);
}

TEST(SyntheticView, RefusesBadConfig) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  SyntheticViewConfig cfg;
  cfg.supersampling = 0;
  EXPECT_THROW(renderPadView(pad, cam, Eigen::Isometry3d::Identity(), cfg), InputError);
  cfg = {};
  cfg.noise_sigma = -1;
  EXPECT_THROW(cfg.validate(), InputError);
  CameraModel bad = cam;
  bad.fx = 0;
  EXPECT_THROW(renderPadView(pad, bad, Eigen::Isometry3d::Identity()), InputError);
}
