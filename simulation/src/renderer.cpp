#include "deckland_sim/renderer.h"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <png.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "deckland/perception/tag_family.h"

namespace deckland::sim {

struct Renderer::Gl {
  OSMesaContext ctx = nullptr;
  int width = 0, height = 0;        // the ideal canvas
  int u0 = 0, v0 = 0;               // pixel of the camera image at the canvas' top-left
  std::vector<std::uint8_t> rgba;   // canvas, OSMesa's buffer (row 0 at the bottom)
  std::vector<float> map_u, map_v;  // per output pixel: where in the canvas to sample
  // The same, precomputed for bilinear sampling of OSMesa's buffer: byte offset of the top-left
  // neighbour's red channel and four 8-bit weights (summing to 256).
  std::vector<std::int32_t> offset;
  std::vector<std::array<std::uint16_t, 4>> weight;
  std::vector<GLuint> tag_tex;
  std::vector<float> sea_xyz, sea_rgb;  // the sea grid of the current frame (vertex arrays)
};

namespace {

void drawQuad(double x0, double y0, double x1, double y1, double z, double s_rep = 1.0,
              double t_rep = 1.0) {
  glBegin(GL_QUADS);
  glNormal3d(0, 0, 1);
  glTexCoord2d(0, 0);
  glVertex3d(x0, y0, z);
  glTexCoord2d(s_rep, 0);
  glVertex3d(x1, y0, z);
  glTexCoord2d(s_rep, t_rep);
  glVertex3d(x1, y1, z);
  glTexCoord2d(0, t_rep);
  glVertex3d(x0, y1, z);
  glEnd();
}

void loadMatrix(const Eigen::Matrix4d& m) { glLoadMatrixd(m.data()); }  // Eigen: column-major

}  // namespace

Renderer::Renderer(const CameraModel& camera, const PadLayout& pad, const RenderOptions& options)
    : camera_(camera), pad_(pad), opt_(options), gl_(std::make_unique<Gl>()), rng_(options.seed) {
  camera_.validate();
  const int W = camera_.width_px, H = camera_.height_px;
  // Where each distorted output pixel lies in the ideal image; the canvas covers all of them.
  gl_->map_u.resize(static_cast<std::size_t>(W) * H);
  gl_->map_v.resize(gl_->map_u.size());
  double umin = 0, vmin = 0, umax = W - 1, vmax = H - 1;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector2d p = camera_.undistortToIdealPixel(Eigen::Vector2d(u, v));
      gl_->map_u[static_cast<std::size_t>(v) * W + u] = static_cast<float>(p.x());
      gl_->map_v[static_cast<std::size_t>(v) * W + u] = static_cast<float>(p.y());
      umin = std::min(umin, p.x());
      umax = std::max(umax, p.x());
      vmin = std::min(vmin, p.y());
      vmax = std::max(vmax, p.y());
    }
  umin = std::max(umin, -0.5 * W);
  vmin = std::max(vmin, -0.5 * H);
  umax = std::min(umax, 1.5 * W);
  vmax = std::min(vmax, 1.5 * H);
  gl_->u0 = static_cast<int>(std::floor(umin)) - 1;
  gl_->v0 = static_cast<int>(std::floor(vmin)) - 1;
  gl_->width = static_cast<int>(std::ceil(umax)) + 2 - gl_->u0;
  gl_->height = static_cast<int>(std::ceil(vmax)) + 2 - gl_->v0;
  for (std::size_t i = 0; i < gl_->map_u.size(); ++i) {
    gl_->map_u[i] -= static_cast<float>(gl_->u0);
    gl_->map_v[i] -= static_cast<float>(gl_->v0);
  }
  gl_->rgba.resize(static_cast<std::size_t>(gl_->width) * gl_->height * 4);
  gl_->offset.resize(gl_->map_u.size());
  gl_->weight.resize(gl_->map_u.size());
  for (std::size_t i = 0; i < gl_->map_u.size(); ++i) {
    const double u = std::clamp<double>(gl_->map_u[i], 0.0, gl_->width - 1.001);
    const double v = std::clamp<double>(gl_->map_v[i], 0.0, gl_->height - 1.001);
    const int iu = static_cast<int>(u), iv = static_cast<int>(v);
    const double a = u - iu, b = v - iv;
    // OSMesa's row 0 is the bottom of the image.
    gl_->offset[i] = ((gl_->height - 1 - iv) * gl_->width + iu) * 4;
    const int w10 = static_cast<int>(std::lround(256 * a * (1 - b)));
    const int w01 = static_cast<int>(std::lround(256 * (1 - a) * b));
    const int w11 = static_cast<int>(std::lround(256 * a * b));
    gl_->weight[i] = {static_cast<std::uint16_t>(256 - w10 - w01 - w11),
                      static_cast<std::uint16_t>(w10), static_cast<std::uint16_t>(w01),
                      static_cast<std::uint16_t>(w11)};
  }
  std::vector<float>().swap(gl_->map_u);
  std::vector<float>().swap(gl_->map_v);

  // llvmpipe's worker threads cost more than they give on frames this small (docs/architecture.md):
  // render on the calling thread unless the user chose otherwise.
  setenv("LP_NUM_THREADS", "0", 0);
  // No depth buffer: the scene is drawn back to front (sea, deck sides, deck top, pad, tags), which
  // is its visibility order for a camera above the deck; it halves llvmpipe's per-pixel work.
  gl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (!gl_->ctx) throw std::runtime_error("OSMesa: cannot create a context");
  if (!OSMesaMakeCurrent(gl_->ctx, gl_->rgba.data(), GL_UNSIGNED_BYTE, gl_->width, gl_->height))
    throw std::runtime_error("OSMesa: cannot make the context current");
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
    gl_->tag_tex.push_back(tex);
  }
}

Renderer::~Renderer() {
  if (gl_ && gl_->ctx) OSMesaDestroyContext(gl_->ctx);
}

GrayImage Renderer::render(const Eigen::Isometry3d& wMc, const Eigen::Isometry3d& wMd) {
  Gl& g = *gl_;
  OSMesaMakeCurrent(g.ctx, g.rgba.data(), GL_UNSIGNED_BYTE, g.width, g.height);
  glViewport(0, 0, g.width, g.height);
  glClearColor(0.5f, 0.5f, 0.5f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_DEPTH_TEST);
  // Projection: the ideal pinhole of K over the canvas' pixel edges.
  const double n = 0.01, f = 1000.0;
  const double fx = camera_.fx, fy = camera_.fy, cx = camera_.cx, cy = camera_.cy;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glFrustum((g.u0 - 0.5 - cx) / fx * n, (g.u0 + g.width - 0.5 - cx) / fx * n,
            (cy - (g.v0 + g.height - 0.5)) / fy * n, (cy - (g.v0 - 0.5)) / fy * n, n, f);
  // View: camera_optical (x right, y down, z forward) to GL eye (x right, y up, z backward).
  glMatrixMode(GL_MODELVIEW);
  Eigen::Matrix4d flip = Eigen::Matrix4d::Identity();
  flip(1, 1) = -1;
  flip(2, 2) = -1;
  const Eigen::Matrix4d eMw = flip * wMc.inverse().matrix();
  // Light: directional, from high above and a little to the side, fixed in the world.
  loadMatrix(eMw);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  const GLfloat light_dir[4] = {0.2f, 0.1f, 1.0f, 0.0f};
  const GLfloat ambient[4] = {0.35f, 0.35f, 0.35f, 1.0f};
  const GLfloat diffuse[4] = {0.7f, 0.7f, 0.7f, 1.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  glEnable(GL_NORMALIZE);
  glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
  // Sea: a plane at z = 0, a grid of smooth grey swells fixed in the world (vertex colours,
  // Gouraud-shaded: low-contrast gradients, no texture edges for a tag detector to chase).
  const Eigen::Vector3d cw = wMc.translation();
  const double cell = 1.5;
  const int n_cells = 24;  // +-18 m: beyond the view at 5 m with 30 deg of tilt
  const long ix0 = static_cast<long>(std::floor(cw.x() / cell)) - n_cells / 2;
  const long iy0 = static_cast<long>(std::floor(cw.y() / cell)) - n_cells / 2;
  auto swell = [](long i, long j) {  // deterministic grey in [0.22, 0.36] per grid node
    std::uint64_t h = static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ULL ^
                      static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4FULL;
    h ^= h >> 29;
    h *= 0xBF58476D1CE4E5B9ULL;
    h ^= h >> 32;
    return static_cast<float>(0.22 + 0.14 * static_cast<double>(h & 0xFFFF) / 65535.0);
  };
  // One vertex array for the whole grid (immediate mode cost about 0.1 us per call, 4600 calls).
  g.sea_xyz.clear();
  g.sea_rgb.clear();
  for (long i = ix0; i < ix0 + n_cells; ++i)
    for (long j = iy0; j < iy0 + n_cells; ++j) {
      const long ci[4] = {i, i + 1, i + 1, i}, cj[4] = {j, j, j + 1, j + 1};
      for (int k = 0; k < 4; ++k) {
        const float gr = swell(ci[k], cj[k]);
        g.sea_rgb.insert(g.sea_rgb.end(), {gr, gr, gr});
        g.sea_xyz.insert(g.sea_xyz.end(), {static_cast<float>(ci[k] * cell),
                                           static_cast<float>(cj[k] * cell), 0.0f});
      }
    }
  glNormal3d(0, 0, 1);
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_COLOR_ARRAY);
  glVertexPointer(3, GL_FLOAT, 0, g.sea_xyz.data());
  glColorPointer(3, GL_FLOAT, 0, g.sea_rgb.data());
  glDrawArrays(GL_QUADS, 0, static_cast<GLsizei>(g.sea_xyz.size() / 3));
  glDisableClientState(GL_COLOR_ARRAY);
  glDisableClientState(GL_VERTEX_ARRAY);
  {  // beyond the grid, out to the horizon: flat
    const double R = 500.0, x0 = ix0 * cell, y0 = iy0 * cell, x1 = x0 + n_cells * cell,
                 y1 = y0 + n_cells * cell;
    glColor3f(0.29f, 0.29f, 0.29f);
    drawQuad(cw.x() - R, cw.y() - R, cw.x() + R, y0, -0.001);
    drawQuad(cw.x() - R, y1, cw.x() + R, cw.y() + R, -0.001);
    drawQuad(cw.x() - R, y0, x0, y1, -0.001);
    drawQuad(x1, y0, cw.x() + R, y1, -0.001);
  }
  // Deck: a grey box whose top face is the pad surface (deck frame z = 0).
  loadMatrix(eMw * wMd.matrix());
  const double dx = opt_.deck_size_m.x() / 2, dy = opt_.deck_size_m.y() / 2, dz = 0.2;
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
  Eigen::Vector2d half = pad_.size_m / 2;
  if (half.minCoeff() <= 0) {
    half = Eigen::Vector2d::Zero();
    for (const TagSpec& t : pad_.tags)
      for (const Eigen::Vector3d& c : t.cornersInPad())
        half = half.cwiseMax(c.head<2>().cwiseAbs() * 1.3);
  }
  glColor3f(0.95f, 0.95f, 0.95f);
  drawQuad(-half.x(), -half.y(), half.x(), half.y(), -0.001);
  const TagFamilyInfo info = *tagFamilyInfo(pad_.family);
  glEnable(GL_TEXTURE_2D);
  glColor3f(1.0f, 1.0f, 1.0f);
  for (std::size_t i = 0; i < pad_.tags.size(); ++i) {
    const TagSpec& t = pad_.tags[i];
    const double h = 0.5 * t.size_m * info.printedOverBlack();
    loadMatrix(eMw * wMd.matrix() * t.pMt().matrix());
    glBindTexture(GL_TEXTURE_2D, g.tag_tex[i]);
    drawQuad(-h, -h, h, h, 0.0);
  }
  glDisable(GL_TEXTURE_2D);
  glDisable(GL_LIGHTING);
  glFinish();
  // Distortion: sample the ideal canvas (grey scene: R = G = B) where each real pixel looks.
  GrayImage out(camera_.width_px, camera_.height_px);
  // Raw restrict pointers: through std::vector the compiler must assume that each byte stored may
  // alias the tables, and reloads their addresses at every pixel.
  const std::uint8_t* __restrict src = g.rgba.data();
  const std::int32_t* __restrict offset = g.offset.data();
  const std::array<std::uint16_t, 4>* __restrict weight = g.weight.data();
  std::uint8_t* __restrict dst = out.pixels.data();
  const std::int32_t down = -4 * g.width;  // one image row down in OSMesa's bottom-up buffer
  const std::size_t n_px = out.pixels.size();
  for (std::size_t i = 0; i < n_px; ++i) {
    const std::uint8_t* p = src + offset[i];
    const std::array<std::uint16_t, 4>& w = weight[i];
    dst[i] = static_cast<std::uint8_t>(
        (w[0] * p[0] + w[1] * p[4] + w[2] * p[down] + w[3] * p[down + 4] + 128) >> 8);
  }
  if (opt_.blur_sigma_px <= 0 && opt_.noise_std <= 0) return out;
  std::vector<float> fimg(out.pixels.begin(), out.pixels.end());
  if (opt_.blur_sigma_px > 0) {  // separable Gaussian
    const int rad = static_cast<int>(std::ceil(3 * opt_.blur_sigma_px));
    std::vector<float> k(2 * rad + 1);
    float ks = 0;
    for (int i = -rad; i <= rad; ++i)
      ks += k[i + rad] = std::exp(-0.5f * i * i / float(opt_.blur_sigma_px * opt_.blur_sigma_px));
    for (float& x : k) x /= ks;
    std::vector<float> tmp(fimg.size());
    const int W = out.width, H = out.height;
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        float s = 0;
        for (int i = -rad; i <= rad; ++i)
          s += k[i + rad] * fimg[v * W + std::clamp(u + i, 0, W - 1)];
        tmp[v * W + u] = s;
      }
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        float s = 0;
        for (int i = -rad; i <= rad; ++i)
          s += k[i + rad] * tmp[std::clamp(v + i, 0, H - 1) * W + u];
        fimg[v * W + u] = s;
      }
  }
  std::normal_distribution<float> n01(0.0f, 1.0f);
  const float ns = static_cast<float>(opt_.noise_std);
  for (std::size_t i = 0; i < fimg.size(); ++i) {
    const float x = fimg[i] + (ns > 0 ? ns * n01(rng_) : 0.0f);
    out.pixels[i] = static_cast<std::uint8_t>(std::clamp(x + 0.5f, 0.0f, 255.0f));
  }
  return out;
}

void writePng(const std::string& path, const GrayImage& img) {
  FILE* fp = std::fopen(path.c_str(), "wb");
  if (!fp) throw std::runtime_error("cannot write " + path);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(fp);
    throw std::runtime_error("libpng failed on " + path);
  }
  png_init_io(png, fp);
  png_set_IHDR(png, info, img.width, img.height, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int r = 0; r < img.height; ++r)
    png_write_row(
        png, const_cast<png_bytep>(img.pixels.data() + static_cast<std::size_t>(r) * img.width));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(fp);
}

}  // namespace deckland::sim
