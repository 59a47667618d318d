#include "deckland_sim/pad_scene.h"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>

#include "deckland/perception/tag_family.h"

namespace deckland::sim {
namespace {

void drawQuad(double x0, double y0, double x1, double y1, double z) {
  glBegin(GL_QUADS);
  glNormal3d(0, 0, 1);
  glTexCoord2d(0, 0);
  glVertex3d(x0, y0, z);
  glTexCoord2d(1, 0);
  glVertex3d(x1, y0, z);
  glTexCoord2d(1, 1);
  glVertex3d(x1, y1, z);
  glTexCoord2d(0, 1);
  glVertex3d(x0, y1, z);
  glEnd();
}

void loadMatrix(const Eigen::Matrix4d& m) { glLoadMatrixd(m.data()); }  // Eigen: column-major

// The sea's grey in [0.22, 0.36] at grid node (i, j): deterministic, fixed in the world.
float swell(long i, long j) {
  std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL ^
                    static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 32;
  return static_cast<float>(0.22 + 0.14 * static_cast<double>(h & 0xFFFF) / 65535.0);
}

constexpr double kSeaCell_m = 1.5;
constexpr int kSeaCells = 24;  // +-18 m: beyond the view at 5 m with 30 deg of tilt

}  // namespace

PadScene::PadScene(const PadLayout& pad, const Eigen::Vector2d& deck_size_m)
    : pad_(pad), deck_size_m_(deck_size_m) {
  pad_half_ = pad_.size_m / 2;
  if (pad_half_.minCoeff() <= 0) {
    pad_half_ = Eigen::Vector2d::Zero();
    for (const TagSpec& t : pad_.tags)
      for (const Eigen::Vector3d& c : t.cornersInPad())
        pad_half_ = pad_half_.cwiseMax(c.head<2>().cwiseAbs() * 1.3);
  }
  printed_over_black_ = tagFamilyInfo(pad_.family)->printedOverBlack();
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  for (const TagSpec& t : pad_.tags) {
    int n = 0;
    const std::vector<std::uint8_t> bits = tagBitmap(pad_.family, t.id, &n);
    GLuint tex = 0;
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    // Row 0 of the bitmap is the top of the printed tag: texture t grows upwards, so flip rows.
    std::vector<std::uint8_t> flipped(bits.size());
    for (int r = 0; r < n; ++r)
      std::copy_n(bits.begin() + static_cast<long>(r) * n, n,
                  flipped.begin() + static_cast<long>(n - 1 - r) * n);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_LUMINANCE, n, n, 0, GL_LUMINANCE, GL_UNSIGNED_BYTE,
                 flipped.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    tag_tex_.push_back(tex);
  }
  // The state every frame shares. No depth buffer: the scene is drawn back to front (sea, deck
  // sides, deck top, pad, tags), its visibility order for a camera above the deck.
  glDisable(GL_DEPTH_TEST);
  glClearColor(0.5f, 0.5f, 0.5f, 1.0f);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  const GLfloat ambient[4] = {0.35f, 0.35f, 0.35f, 1.0f};
  const GLfloat diffuse[4] = {0.7f, 0.7f, 0.7f, 1.0f};
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_NORMALIZE);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
}

PadScene::~PadScene() {
  if (!tag_tex_.empty()) glDeleteTextures(static_cast<GLsizei>(tag_tex_.size()), tag_tex_.data());
}

void PadScene::setProjection(const CameraModel& camera, int u0, int v0, int width, int height,
                             bool top_row_first) {
  const double n = 0.01, f = 1000.0;
  const double fx = camera.fx, fy = camera.fy, cx = camera.cx, cy = camera.cy;
  glViewport(0, 0, width, height);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  // A framebuffer object's row 0 is the bottom of what is drawn, a window's (OSMesa's buffer) the
  // top: drawn upside down, the frame is rasterised exactly as in a window, top row first.
  if (top_row_first) glScaled(1, -1, 1);
  // Over the viewport's pixel edges.
  glFrustum((u0 - 0.5 - cx) / fx * n, (u0 + width - 0.5 - cx) / fx * n,
            (cy - (v0 + height - 0.5)) / fy * n, (cy - (v0 - 0.5)) / fy * n, n, f);
  glMatrixMode(GL_MODELVIEW);
}

void PadScene::draw(const Eigen::Isometry3d& wMc, const Eigen::Isometry3d& wMd) {
  glClear(GL_COLOR_BUFFER_BIT);
  // View: camera_optical (x right, y down, z forward) to GL eye (x right, y up, z backward).
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = -1;
  flip(2, 2) = -1;
  const Eigen::Matrix4d eMw = flip * wMc.inverse().matrix();
  // Light: directional, from high above and a little to the side, fixed in the world (its
  // direction is taken through the modelview matrix current when it is set).
  loadMatrix(eMw);
  const GLfloat light_dir[4] = {0.2f, 0.1f, 1.0f, 0.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  // Sea: a plane at z = 0, a grid of smooth grey swells fixed in the world (vertex colours,
  // Gouraud-shaded: low-contrast gradients, no texture edges for a tag detector to chase), around
  // the camera; the vertex arrays are filled again only when the camera moves to another cell.
  const Eigen::Vector3d cw = wMc.translation();
  const long ix0 = static_cast<long>(std::floor(cw.x() / kSeaCell_m)) - kSeaCells / 2;
  const long iy0 = static_cast<long>(std::floor(cw.y() / kSeaCell_m)) - kSeaCells / 2;
  if (sea_xyz_.empty() || ix0 != sea_i0_ || iy0 != sea_j0_) {
    sea_i0_ = ix0;
    sea_j0_ = iy0;
    sea_xyz_.clear();
    sea_rgb_.clear();
    for (long i = ix0; i < ix0 + kSeaCells; ++i)
      for (long j = iy0; j < iy0 + kSeaCells; ++j) {
        const long ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};
        for (int k = 0; k < 4; ++k) {
          const float gr = swell(ci[k], cj[k]);
          sea_rgb_.insert(sea_rgb_.end(), {gr, gr, gr});
          sea_xyz_.insert(sea_xyz_.end(), {static_cast<float>(ci[k] * kSeaCell_m),
                                           static_cast<float>(cj[k] * kSeaCell_m), 0.0f});
        }
      }
  }
  glNormal3d(0, 0, 1);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, sea_xyz_.data());
  glColorPointer(3, GL_FLOAT, 0, sea_rgb_.data());
  glDrawArrays(GL_QUADS, 0, static_cast<GLsizei>(sea_xyz_.size() / 3));
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  {  // beyond the grid, out to the horizon: flat
    const double R = 500.0, x0 = ix0 * kSeaCell_m, y0 = iy0 * kSeaCell_m,
                 x1 = x0 + kSeaCells * kSeaCell_m, y1 = y0 + kSeaCells * kSeaCell_m;
    glColor3f(0.29f, 0.29f, 0.29f);
    drawQuad(cw.x() - R, cw.y() - R, cw.x() + R, y0, -0.001);
    drawQuad(cw.x() - R, y1, cw.x() + R, cw.y() + R, -0.001);
    drawQuad(cw.x() - R, y0, x0, y1, -0.001);
    drawQuad(x1, y0, cw.x() + R, y1, -0.001);
  }
  // Deck: a grey box whose top face is the pad surface (deck frame z = 0).
  const Eigen::Matrix4d eMd = eMw * wMd.matrix();
  loadMatrix(eMd);
  const double dx = deck_size_m_.x() / 2, dy = deck_size_m_.y() / 2, dz = 0.2;
  glBegin(GL_QUADS);
  glColor3f(0.3f, 0.3f, 0.3f);
  const double xs[5] = {-dx, dx, dx, -dx, -dx}, ys[5] = {-dy, -dy, dy, dy, -dy};
  for (int i = 0; i < 4; ++i) {
    const double nx = (ys[i + 1] - ys[i]), ny = -(xs[i + 1] - xs[i]);
    glNormal3d(nx, ny, 0);
    glVertex3d(xs[i], ys[i], -0.002);
    glVertex3d(xs[i], ys[i], -dz);
    glVertex3d(xs[i + 1], ys[i + 1], -dz);
    glVertex3d(xs[i + 1], ys[i + 1], -0.002);
  }
  glEnd();
  glColor3f(0.45f, 0.45f, 0.45f);
  drawQuad(-dx, -dy, dx, dy, -0.002);
  // Pad: a white board, then each tag with its printed bitmap (quiet border included).
  glColor3f(0.95f, 0.95f, 0.95f);
  drawQuad(-pad_half_.x(), -pad_half_.y(), pad_half_.x(), pad_half_.y(), -0.001);
  glEnable(GL_TEXTURE_2D);
  glColor3f(1.0f, 1.0f, 1.0f);
  for (std::size_t i = 0; i < pad_.tags.size(); ++i) {
    const TagSpec& t = pad_.tags[i];
    const double h = 0.5 * t.size_m * printed_over_black_;
    loadMatrix(eMd * t.pMt().matrix());
    glBindTexture(GL_TEXTURE_2D, tag_tex_[i]);
    drawQuad(-h, -h, h, h, 0.0);
  }
  glDisable(GL_TEXTURE_2D);
}

}  // namespace deckland::sim
