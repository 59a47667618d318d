// PadScene: the sea cells the deck top hides, and those out of view, are left out of the frame
// without changing a pixel.

#include <gtest/gtest.h>

#include <GL/osmesa.h>
#include <GL/gl.h>

#include <cmath>
#include <cstring>
#include <random>

#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland_sim/distortion_map.h"
#include "deckland_sim/pad_scene.h"

using namespace deckland;
using namespace deckland::sim;

namespace {

enum class ViewKind { kLow, kHigh, kTilted, kRolledDeck, kPastTheEdge };
constexpr int kViewKinds = 5;

struct View {
  ViewKind kind;
  Eigen::Isometry3d wMc, wMd;
};

// A random view of the kind: the deck somewhere on the sea (its top 0.25-0.75 m above it), the
// camera above the deck looking down, tilted about a random horizontal axis.
View randomView(ViewKind kind, const Eigen::Vector2d& deck_size_m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  auto between = [&](double lo, double hi) { return lo + (hi - lo) * u01(rng); };
  const double deg = M_PI / 180;
  double tilt_deg = between(0, 15), height_m = between(0.03, 1.0), tilt_rp_deg = 3;
  const double hx = deck_size_m.x() / 2, hy = deck_size_m.y() / 2;
  Eigen::Vector2d over(between(-0.8, 0.8) * hx, between(-0.8, 0.8) * hy);  // in the deck frame
  switch (kind) {
    case ViewKind::kLow:
      break;
    case ViewKind::kHigh:
      height_m = between(1.0, 6.0);
      tilt_deg = between(0, 20);
      break;
    case ViewKind::kTilted:
      height_m = between(0.2, 3.0);
      tilt_deg = between(20, 60);
      break;
    case ViewKind::kRolledDeck:
      height_m = between(0.1, 3.0);
      tilt_rp_deg = 15;
      break;
    case ViewKind::kPastTheEdge:
      height_m = between(0.1, 3.0);
      tilt_deg = between(0, 40);
      over = Eigen::Vector2d(between(-1, 1) * (hx + 3),
                             (u01(rng) < 0.5 ? -1 : 1) * between(hy, hy + 3));
      if (u01(rng) < 0.5) over = Eigen::Vector2d(over.y() * hx / hy, over.x() * hy / hx);
      break;
  }
  View v{kind, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  v.wMd.linear() =
      (Eigen::AngleAxisd(between(-M_PI, M_PI), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(between(-tilt_rp_deg, tilt_rp_deg) * deg, Eigen::Vector3d::UnitX()) *
       Eigen::AngleAxisd(between(-tilt_rp_deg, tilt_rp_deg) * deg, Eigen::Vector3d::UnitY()))
          .toRotationMatrix();
  v.wMd.translation() = Eigen::Vector3d(between(-20, 20), between(-20, 20), between(0.25, 0.75));
  // camera_optical looking straight down (x, y, z = -y, -x, -z of the world), then yawed and
  // tilted.
  Eigen::Matrix3d down;
  down << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  const double axis = between(-M_PI, M_PI);
  v.wMc.linear() =
      Eigen::AngleAxisd(tilt_deg * deg, Eigen::Vector3d(std::cos(axis), std::sin(axis), 0)) *
      Eigen::AngleAxisd(between(-M_PI, M_PI), Eigen::Vector3d::UnitZ()) * down;
  v.wMc.translation() =
      v.wMd * Eigen::Vector3d(over.x(), over.y(), 0) + Eigen::Vector3d(0, 0, height_m);
  return v;
}

class PadSceneTest : public ::testing::Test {
 protected:
  void SetUp() override {
    cam_ = loadCameraModel(std::string(DECKLAND_SOURCE_DIR) + "/config/camera.yaml");
    pad_ = loadPadLayout(std::string(DECKLAND_SOURCE_DIR) + "/config/pad.yaml");
    map_ = distortionMap(cam_);
    rgba_.resize(std::size_t(map_->width) * map_->height * 4);
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
    ASSERT_NE(ctx_, nullptr);
    ASSERT_TRUE(OSMesaMakeCurrent(ctx_, rgba_.data(), GL_UNSIGNED_BYTE, map_->width, map_->height));
  }
  void TearDown() override {
    if (ctx_) OSMesaDestroyContext(ctx_);
  }
  // The frame of the view, drawn with the sea no pixel shows left out or not; the cells hidden by
  // the deck and those out of view.
  std::vector<std::uint8_t> frame(PadScene& scene, const View& v, bool cull, int* hidden,
                                  int* out_of_view = nullptr) {
    scene.setSeaCulling(cull);
    scene.draw(v.wMc, v.wMd);
    glFinish();
    *hidden = scene.hiddenSeaCells();
    if (out_of_view) *out_of_view = scene.outOfViewSeaCells();
    return rgba_;
  }

  CameraModel cam_;
  PadLayout pad_;
  std::shared_ptr<const DistortionMap> map_;
  std::vector<std::uint8_t> rgba_;
  OSMesaContext ctx_ = nullptr;
};

}  // namespace

TEST_F(PadSceneTest, LeavingOutTheSeaTheDeckHidesChangesNoPixel) {
  const Eigen::Vector2d deck_size_m(4.0, 3.0);
  PadScene scene(pad_, deck_size_m);
  std::mt19937_64 rng(7);
  int low_views = 0, low_views_culled = 0, views_culled = 0, views_out_of_view = 0;
  long cells_hidden = 0, cells_out_of_view = 0;
  // The simulator's canvas (drawn upside down into a framebuffer object) and a window's view.
  for (const bool top_row_first : {true, false}) {
    PadScene::setProjection(cam_, map_->u0, map_->v0, map_->width, map_->height, top_row_first);
    for (int k = 0; k < 150; ++k) {
      const View v = randomView(static_cast<ViewKind>(k % kViewKinds), deck_size_m, rng);
      int hidden = 0, out = 0, hidden_off = 0, out_off = 0;
      const std::vector<std::uint8_t> culled = frame(scene, v, true, &hidden, &out);
      const std::vector<std::uint8_t> whole = frame(scene, v, false, &hidden_off, &out_off);
      EXPECT_EQ(hidden_off + out_off, 0);
      long differing = 0;
      for (std::size_t i = 0; i < whole.size(); i += 4)
        differing += std::memcmp(&whole[i], &culled[i], 4) != 0;
      EXPECT_EQ(differing, 0) << "view " << k << " (kind " << k % kViewKinds << "), " << hidden
                              << " cells hidden, camera at " << v.wMc.translation().transpose()
                              << ", deck at " << v.wMd.translation().transpose();
      if (v.kind == ViewKind::kLow) {
        ++low_views;
        low_views_culled += hidden > 0;
      }
      views_culled += hidden > 0;
      views_out_of_view += out > 0;
      cells_hidden += hidden;
      cells_out_of_view += out;
    }
  }
  // The test leaves cells out, or it would prove nothing: hidden by the deck in most low views,
  // and in some of the others; out of view in most views.
  EXPECT_GE(low_views_culled, low_views * 9 / 10) << low_views << " low views";
  EXPECT_GT(views_culled, low_views_culled);
  EXPECT_GE(views_out_of_view, 270);
  std::printf(
      "sea hidden by the deck in %d of %d low views and %d of 300 views (%ld cells in all), out "
      "of view in %d of 300 (%ld cells)\n",
      low_views_culled, low_views, views_culled, cells_hidden, views_out_of_view,
      cells_out_of_view);
}

TEST_F(PadSceneTest, ALowViewOverTheDeckLeavesOutTheSeaUnderIt) {
  // 0.5 m over the pad, looking straight down, the deck's top 0.5 m above the sea: its shadow on
  // the sea is 8 m x 6 m, over a dozen of the sea's 1.5 m cells.
  const Eigen::Vector2d deck_size_m(4.0, 3.0);
  PadScene scene(pad_, deck_size_m);
  PadScene::setProjection(cam_, map_->u0, map_->v0, map_->width, map_->height, true);
  View v{ViewKind::kLow, Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  v.wMd.translation() = Eigen::Vector3d(0.3, -0.2, 0.5);
  v.wMc.linear() << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  v.wMc.translation() = Eigen::Vector3d(0.3, -0.2, 1.0);
  int hidden = 0, hidden_off = 0;
  const std::vector<std::uint8_t> culled = frame(scene, v, true, &hidden);
  EXPECT_GE(hidden, 12);
  EXPECT_EQ(culled, frame(scene, v, false, &hidden_off));
  // High above it, the deck hides less of the sea than at 0.5 m.
  v.wMc.translation().z() = 5.5;
  int hidden_high = 0;
  frame(scene, v, true, &hidden_high);
  EXPECT_LT(hidden_high, hidden);
}
