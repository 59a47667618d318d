// Camera YAML (ROS camera_calibration format) and the plumb_bob model.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "deckland/perception/camera_model.h"
#include "deckland/input_error.h"

using deckland::CameraModel;
using deckland::InputError;

namespace {

const char* kGood =
    "image_width: 640\n"
    "image_height: 480\n"
    "camera_name: test\n"
    "camera_matrix: {rows: 3, cols: 3, data: [500, 0, 320, 0, 510, 240, 0, 0, 1]}\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients: {rows: 1, cols: 5, data: [0.1, -0.2, 0.001, -0.002, 0.01]}\n"
    "rectification_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n"
    "projection_matrix: {rows: 3, cols: 4, data: [500, 0, 320, 0, 0, 510, 240, 0, 0, 0, 1, 0]}\n";

std::string refusal(const std::string& text) {
  try {
    deckland::parseCameraModel(text, "cam.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

}  // namespace

TEST(CameraModel, ReadsRosCalibration) {
  const CameraModel cam = deckland::parseCameraModel(kGood);
  EXPECT_EQ(cam.width_px, 640);
  EXPECT_EQ(cam.height_px, 480);
  EXPECT_EQ(cam.name, "test");
  EXPECT_DOUBLE_EQ(cam.fx, 500);
  EXPECT_DOUBLE_EQ(cam.fy, 510);
  EXPECT_DOUBLE_EQ(cam.cx, 320);
  EXPECT_DOUBLE_EQ(cam.cy, 240);
  EXPECT_DOUBLE_EQ(cam.distortion[0], 0.1);
  EXPECT_DOUBLE_EQ(cam.distortion[4], 0.01);
}

TEST(CameraModel, ShippedCameraIsAPiCamera) {
  const CameraModel cam = deckland::loadCameraModel(DECKLAND_SOURCE_DIR "/config/camera.yaml");
  EXPECT_EQ(cam.width_px, 640);
  EXPECT_EQ(cam.height_px, 480);
  const double hfov_deg = 2 * std::atan(cam.width_px / 2.0 / cam.fx) * 180 / M_PI;
  EXPECT_NEAR(hfov_deg, 62.2, 1.0);
}

TEST(CameraModel, ProjectsWithPlumbBobByHand) {
  CameraModel cam = deckland::parseCameraModel(kGood);
  // x = 0.2, y = -0.1 => r2 = 0.05; radial = 1 + 0.1*0.05 - 0.2*0.0025 + 0.01*0.000125
  const double x = 0.2, y = -0.1, r2 = 0.05;
  const double radial = 1 + 0.1 * r2 - 0.2 * r2 * r2 + 0.01 * r2 * r2 * r2;
  const double xd = x * radial + 2 * 0.001 * x * y + (-0.002) * (r2 + 2 * x * x);
  const double yd = y * radial + 0.001 * (r2 + 2 * y * y) + 2 * (-0.002) * x * y;
  const Eigen::Vector2d px = cam.project(Eigen::Vector3d(x * 2.0, y * 2.0, 2.0));
  EXPECT_NEAR(px.x(), 500 * xd + 320, 1e-9);
  EXPECT_NEAR(px.y(), 510 * yd + 240, 1e-9);
}

TEST(CameraModel, UndistortInvertsDistortOverTheImage) {
  const CameraModel cam = deckland::parseCameraModel(kGood);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6), v(-0.45, 0.45);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d xn(u(rng), v(rng));
    const Eigen::Vector2d px = cam.project(Eigen::Vector3d(xn.x(), xn.y(), 1.0));
    EXPECT_NEAR((cam.undistortPixel(px) - xn).norm(), 0.0, 1e-9);
  }
}

TEST(CameraModel, NoDistortionIsPinhole) {
  CameraModel cam;
  cam.width_px = 100;
  cam.height_px = 100;
  cam.fx = cam.fy = 100;
  cam.cx = cam.cy = 50;
  EXPECT_FALSE(cam.hasDistortion());
  const Eigen::Vector2d px = cam.project(Eigen::Vector3d(0.1, 0.2, 1.0));
  EXPECT_NEAR(px.x(), 60, 1e-12);
  EXPECT_NEAR(px.y(), 70, 1e-12);
  EXPECT_NEAR((cam.undistortToIdealPixel(px) - px).norm(), 0, 1e-12);
}

TEST(CameraModel, RefusesBadFiles) {
  EXPECT_NE(refusal(replaced(kGood, "image_width: 640\n", "")).find("image_width: missing"),
            std::string::npos);
  EXPECT_NE(
      refusal(replaced(kGood, "plumb_bob", "equidistant")).find("cam.yaml:5: distortion_model"),
      std::string::npos);
  EXPECT_NE(refusal(replaced(kGood, "data: [500, 0, 320", "data: [-500, 0, 320")).find("focal"),
            std::string::npos);
  EXPECT_NE(refusal(replaced(kGood, "rows: 3, cols: 3, data: [500", "rows: 2, cols: 3, data: [500"))
                .find("expected a 3x3 matrix"),
            std::string::npos);
  EXPECT_NE(refusal(replaced(kGood, "[0.1, -0.2, 0.001, -0.002, 0.01]", "[0.1, -0.2, 0.001]"))
                .find("distortion_coefficients.data"),
            std::string::npos);
  EXPECT_NE(refusal(std::string(kGood) + "lens: wide\n").find("cam.yaml:9: lens: unknown key"),
            std::string::npos);
  EXPECT_NE(
      refusal(replaced(kGood, "image_height: 480", "image_height: tall")).find("image_height"),
      std::string::npos);
  EXPECT_NE(
      refusal(replaced(kGood, "320, 0, 510, 240", "980, 0, 510, 240")).find("principal point"),
      std::string::npos);
}
