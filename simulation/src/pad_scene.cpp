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
constexpr double kNear_m = 0.01, kFar_m = 1000.0;  // setProjection's clipping planes
// The deck top as the hidden-sea test takes it: what lies this far in front of the camera, twice
// the near plane at which OpenGL clips it.
constexpr double kFront_m = 2 * kNear_m;
constexpr double kDeckTopZ_m = -0.002;  // the deck top in the deck frame, under the pad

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
  const double n = kNear_m, f = kFar_m;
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

void PadScene::selectVisibleSea(const Eigen::Matrix4d& eMw, const Eigen::Matrix4d& eMd) {
  hidden_sea_cells_ = out_of_view_sea_cells_ = 0;
  GLdouble proj[16];
  GLint vp[4];
  glGetDoublev(GL_PROJECTION_MATRIX, proj);
  glGetIntegerv(GL_VIEWPORT, vp);
  const Eigen::Map<const Eigen::Matrix4d> P(proj);  // column-major, as OpenGL's
  // The point at eye coordinates e in window coordinates (pixels), as OpenGL maps it.
  auto window = [&](const Eigen::Vector3d& e) {
    const Eigen::Vector4d c = P * e.homogeneous();
    return Eigen::Vector2d((c.x() / c.w() + 1) / 2 * vp[2] + vp[0],
                           (c.y() / c.w() + 1) / 2 * vp[3] + vp[1]);
  };
  // The deck top in eye coordinates (the camera looks along -z), clipped to its part at least
  // kFront_m in front of the camera: OpenGL draws all of that part, and its image is convex.
  const double dx = deck_size_m_.x() / 2, dy = deck_size_m_.y() / 2;
  const double xs[4] = {-dx, dx, dx, -dx}, ys[4] = {-dy, -dy, dy, dy};
  Eigen::Vector3d top[4], clipped[5];
  for (int k = 0; k < 4; ++k)
    top[k] = (eMd * Eigen::Vector4d(xs[k], ys[k], kDeckTopZ_m, 1)).head<3>();
  int m = 0;
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector3d &a = top[k], &b = top[(k + 1) % 4];
    const double da = -a.z() - kFront_m, db = -b.z() - kFront_m;  // >= 0: in front
    if (da >= 0) clipped[m++] = a;
    if ((da >= 0) != (db >= 0)) clipped[m++] = a + (b - a) * (da / (da - db));
  }
  // Its image: the edges' inward unit normals n and offsets c, n.p - c the distance inside.
  Eigen::Vector2d q[5], n[5];
  double c[5], area2 = 0;
  for (int k = 0; k < m; ++k) q[k] = window(clipped[k]);
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector2d& a = q[k];
    const Eigen::Vector2d& b = q[(k + 1) % m];
    area2 += a.x() * b.y() - a.y() * b.x();
  }
  int edges = 0;
  const bool top_seen = m >= 3 && std::abs(area2) >= 2.0;  // not behind, not seen edge on
  for (int k = 0; top_seen && k < m; ++k) {
    const Eigen::Vector2d e = q[(k + 1) % m] - q[k];
    if (e.norm() < 1e-9) continue;  // a clipped corner repeated
    n[edges] = (area2 > 0 ? 1.0 : -1.0) * Eigen::Vector2d(-e.y(), e.x()) / e.norm();
    c[edges] = n[edges].dot(q[k]);
    ++edges;
  }
  // Each node of the grid: hidden (kHidden) if its image lies inside the deck top's by
  // kHiddenMargin_px; and on which side of the view it lies, beyond an edge of the viewport by
  // kHiddenMargin_px or behind the camera (a plane of clip space each: its bits).
  enum : unsigned char {
    kLeft = 1,
    kRight = 2,
    kBelow = 4,
    kAbove = 8,
    kBehind = 16,
    kHidden = 32
  };
  const double ex = 1 + 2 * kHiddenMargin_px / vp[2], ey = 1 + 2 * kHiddenMargin_px / vp[3];
  constexpr int kNodes = kSeaCells + 1;
  sea_node_.assign(static_cast<std::size_t>(kNodes) * kNodes, 0);
  bool any = false;
  for (int a = 0; a < kNodes; ++a)
    for (int b = 0; b < kNodes; ++b) {
      // The node where the vertex arrays put it (in float).
      const double x = static_cast<float>((sea_i0_ + a) * kSeaCell_m);
      const double y = static_cast<float>((sea_j0_ + b) * kSeaCell_m);
      const Eigen::Vector3d e = (eMw * Eigen::Vector4d(x, y, 0, 1)).head<3>();
      const Eigen::Vector4d cl = P * e.homogeneous();
      unsigned char f = 0;
      if (cl.x() < -ex * cl.w()) f |= kLeft;
      if (cl.x() > ex * cl.w()) f |= kRight;
      if (cl.y() < -ey * cl.w()) f |= kBelow;
      if (cl.y() > ey * cl.w()) f |= kAbove;
      if (-e.z() < kNear_m / 2) f |= kBehind;
      if (edges > 0 && -e.z() >= kFront_m) {
        const Eigen::Vector2d p = window(e);
        bool inside = true;
        for (int k = 0; k < edges && inside; ++k) inside = n[k].dot(p) - c[k] >= kHiddenMargin_px;
        if (inside) f |= kHidden;
      }
      sea_node_[static_cast<std::size_t>(a) * kNodes + b] = f;
      any = any || f != 0;
    }
  if (!any) return;
  // A cell is hidden if its four corners are (the image of a cell in front of the camera is
  // convex), out of view if they lie beyond the same plane.
  sea_index_.clear();
  for (int a = 0; a < kSeaCells; ++a)
    for (int b = 0; b < kSeaCells; ++b) {
      const unsigned char* f = &sea_node_[static_cast<std::size_t>(a) * kNodes + b];
      const unsigned char all = f[0] & f[1] & f[kNodes] & f[kNodes + 1];
      if (all & kHidden) {
        ++hidden_sea_cells_;
      } else if (all) {
        ++out_of_view_sea_cells_;
      } else {
        const unsigned first = 4u * static_cast<unsigned>(a * kSeaCells + b);  // as draw() fills
        sea_index_.insert(sea_index_.end(), {first, first + 1, first + 2, first + 3});
      }
    }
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
  // The cells the deck top hides, and those out of view, are left out (drawn by an index list of
  // the others).
  const Eigen::Matrix4d eMd = eMw * wMd.matrix();
  hidden_sea_cells_ = out_of_view_sea_cells_ = 0;
  if (cull_sea_) selectVisibleSea(eMw, eMd);
  const bool whole_sea = hidden_sea_cells_ == 0 && out_of_view_sea_cells_ == 0;
  glNormal3d(0, 0, 1);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, sea_xyz_.data());
  glColorPointer(3, GL_FLOAT, 0, sea_rgb_.data());
  if (whole_sea)
    glDrawArrays(GL_QUADS, 0, static_cast<GLsizei>(sea_xyz_.size() / 3));
  else if (!sea_index_.empty())
    glDrawElements(GL_QUADS, static_cast<GLsizei>(sea_index_.size()), GL_UNSIGNED_INT,
                   sea_index_.data());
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
  loadMatrix(eMd);
  const double dx = deck_size_m_.x() / 2, dy = deck_size_m_.y() / 2, dz = 0.2;
  glBegin(GL_QUADS);
  glColor3f(0.3f, 0.3f, 0.3f);
  const double xs[5] = {-dx, dx, dx, -dx, -dx}, ys[5] = {-dy, -dy, dy, dy, -dy};
  for (int i = 0; i < 4; ++i) {
    const double nx = (ys[i + 1] - ys[i]), ny = -(xs[i + 1] - xs[i]);
    glNormal3d(nx, ny, 0);
    glVertex3d(xs[i], ys[i], kDeckTopZ_m);
    glVertex3d(xs[i], ys[i], -dz);
    glVertex3d(xs[i + 1], ys[i + 1], -dz);
    glVertex3d(xs[i + 1], ys[i + 1], kDeckTopZ_m);
  }
  glEnd();
  glColor3f(0.45f, 0.45f, 0.45f);
  drawQuad(-dx, -dy, dx, dy, kDeckTopZ_m);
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
