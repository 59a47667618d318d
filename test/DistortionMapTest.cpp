#include <gtest/gtest.h>

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cmath>
#include <random>

#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland_sim/distortion_map.h"
#include "deckland_sim/pad_scene.h"
#include "deckland_sim/renderer.h"

using namespace deckland;
using namespace deckland::sim;

namespace {

CameraModel shippedCamera() {
  return loadCameraModel(std::string(DECKLAND_SOURCE_DIR) + "/config/camera.yaml");
}

// A small camera of odd size (pixels left over after the 8-pixel blocks) and strong distortion.
CameraModel oddCamera() {
  CameraModel c = shippedCamera();
  c.width_px = 37;
  c.height_px = 23;
  c.fx = c.fy = 30;
  c.cx = 18;
  c.cy = 11;
  c.distortion = {-0.25, 0.08, 0.001, -0.002, 0.0};
  return c;
}

// The bilinear sample of the canvas where pixel (u, v) looks, in floating point.
double bilinear(const std::vector<std::uint8_t>& canvas, const DistortionMap& m,
                const CameraModel& cam, int u, int v) {
  const Eigen::Vector2d p = cam.undistortToIdealPixel(Eigen::Vector2d(u, v));
  const double x = std::clamp(p.x() - m.u0, 0.0, m.width - 1.001);
  const double y = std::clamp(p.y() - m.v0, 0.0, m.height - 1.001);
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const double a = x - ix, b = y - iy;
  auto at = [&](int cx, int cy) { return double(canvas[std::size_t(cy) * m.width + cx]); };
  return (1 - a) * (1 - b) * at(ix, iy) + a * (1 - b) * at(ix + 1, iy) +
         (1 - a) * b * at(ix, iy + 1) + a * b * at(ix + 1, iy + 1);
}

}  // namespace

TEST(DistortionMap, RemapIsTheBilinearSampleWhereEachPixelLooks) {
  for (const CameraModel& cam : {shippedCamera(), oddCamera()}) {
    const std::shared_ptr<const DistortionMap> map = distortionMap(cam);
    const DistortionMap& m = *map;
    ASSERT_EQ(m.offset.size(), std::size_t(cam.width_px) * cam.height_px);
    // The canvas holds every pixel's sample.
    for (int v = 0; v < cam.height_px; v += cam.height_px - 1)
      for (int u = 0; u < cam.width_px; u += cam.width_px - 1) {
        const Eigen::Vector2d p = cam.undistortToIdealPixel(Eigen::Vector2d(u, v));
        EXPECT_GE(p.x() - m.u0, 0.0);
        EXPECT_LT(p.x() - m.u0, m.width - 1.0);
        EXPECT_GE(p.y() - m.v0, 0.0);
        EXPECT_LT(p.y() - m.v0, m.height - 1.0);
      }
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> grey(0, 255);
    std::vector<std::uint8_t> canvas(std::size_t(m.width) * m.height);
    for (std::uint8_t& c : canvas) c = static_cast<std::uint8_t>(grey(rng));
    std::vector<std::uint8_t> out(m.offset.size());
    m.remap(canvas.data(), out.data());
    double worst = 0;
    for (int v = 0; v < cam.height_px; ++v)
      for (int u = 0; u < cam.width_px; ++u)
        worst = std::max(worst, std::abs(out[std::size_t(v) * cam.width_px + u] -
                                         bilinear(canvas, m, cam, u, v)));
    // Three weights rounded to 1/256 each, and the result: within two grey levels.
    EXPECT_LT(worst, 2.0) << cam.width_px << "x" << cam.height_px;
  }
}

TEST(DistortionMap, OneMapPerCameraModel) {
  const CameraModel a = shippedCamera();
  CameraModel b = a;
  EXPECT_EQ(distortionMap(a).get(), distortionMap(b).get());
  b.distortion[0] += 0.01;
  EXPECT_NE(distortionMap(a).get(), distortionMap(b).get());
}

TEST(DistortionMap, TheFrameIsTheSceneDrawnInAnOsmesaBufferAndRemapped) {
  // Renderer draws upside down into an 8-bit framebuffer object: every pixel must be what the
  // same scene drawn in OSMesa's own RGBA buffer gives, remapped.
  const CameraModel cam = shippedCamera();
  const PadLayout pad = loadPadLayout(std::string(DECKLAND_SOURCE_DIR) + "/config/pad.yaml");
  RenderOptions o;
  Renderer renderer(cam, pad, o);
  const DistortionMap& m = *distortionMap(cam);
  std::vector<std::uint8_t> rgba(std::size_t(m.width) * m.height * 4);
  OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  ASSERT_NE(ctx, nullptr);
  ASSERT_TRUE(OSMesaMakeCurrent(ctx, rgba.data(), GL_UNSIGNED_BYTE, m.width, m.height));
  {
    PadScene scene(pad, o.deck_size_m);
    PadScene::setProjection(cam, m.u0, m.v0, m.width, m.height, false);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 6; ++k) {
      Eigen::Isometry3d wMd = Eigen::Isometry3d::Identity();
      wMd.linear() = Eigen::AngleAxisd(0.05 * u(rng), Eigen::Vector3d::UnitX()).toRotationMatrix();
      wMd.translation() = Eigen::Vector3d(u(rng), u(rng), 0.5);
      Eigen::Isometry3d wMc = Eigen::Isometry3d::Identity();
      wMc.linear() = (Eigen::AngleAxisd(0.3 * u(rng), Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
      wMc.translation() =
          wMd.translation() + Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 1.5 + u(rng));
      const GrayImage frame = renderer.render(wMc, wMd);
      ASSERT_TRUE(OSMesaMakeCurrent(ctx, rgba.data(), GL_UNSIGNED_BYTE, m.width, m.height));
      scene.draw(wMc, wMd);
      glFinish();
      // OSMesa's row 0 is the bottom; the canvas' is the top. Grey scene: R = G = B.
      std::vector<std::uint8_t> canvas(std::size_t(m.width) * m.height);
      for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x)
          canvas[std::size_t(y) * m.width + x] =
              rgba[(std::size_t(m.height - 1 - y) * m.width + x) * 4];
      std::vector<std::uint8_t> expected(frame.pixels.size());
      m.remap(canvas.data(), expected.data());
      int differing = 0;
      for (std::size_t i = 0; i < expected.size(); ++i) differing += expected[i] != frame.pixels[i];
      EXPECT_EQ(differing, 0) << "view " << k;
      // Not a blank frame: the pad is in view.
      int white = 0;
      for (std::uint8_t p : frame.pixels) white += p > 200;
      EXPECT_GT(white, 1000) << "view " << k;
    }
  }
  OSMesaDestroyContext(ctx);
}
