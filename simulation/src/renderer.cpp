#include "deckland_sim/renderer.h"

#define GL_GLEXT_PROTOTYPES 1  // the framebuffer objects of OpenGL 3.0, which OSMesa exports
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "deckland_sim/distortion_map.h"
#include "deckland_sim/pad_scene.h"

namespace deckland::sim {

void setLlvmpipeThreads() {
  // llvmpipe's worker threads cost more than they give on frames this small (docs/perf.md):
  // rasterise on the calling thread unless the user chose otherwise.
  setenv("LP_NUM_THREADS", "0", 0);
}

struct Renderer::Gl {
  OSMesaContext ctx = nullptr;
  std::uint8_t osmesa_buffer[4] = {0, 0, 0, 0};  // OSMesa's own 1x1 buffer: frames go to the FBO
  GLuint fbo = 0, colour = 0;                    // the canvas: an 8-bit single-channel renderbuffer
  std::shared_ptr<const DistortionMap> map;      // the canvas' size and the taps into it
  std::vector<std::uint8_t> grey;                // the canvas read back (row 0 on top)
  std::unique_ptr<PadScene> scene;
  std::vector<float> blur_in, blur_tmp;  // noise and blur: the frame in floating point
};

Renderer::Renderer(const CameraModel& camera, const PadLayout& pad, const RenderOptions& options)
    : camera_(camera), pad_(pad), opt_(options), gl_(std::make_unique<Gl>()), rng_(options.seed) {
  camera_.validate();
  gl_->map = distortionMap(camera_);
  const DistortionMap& m = *gl_->map;
  gl_->grey.resize(static_cast<std::size_t>(m.width) * m.height);

  setLlvmpipeThreads();
  gl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);
  if (!gl_->ctx) throw std::runtime_error("OSMesa: cannot create a context");
  if (!OSMesaMakeCurrent(gl_->ctx, gl_->osmesa_buffer, GL_UNSIGNED_BYTE, 1, 1))
    throw std::runtime_error("OSMesa: cannot make the context current");
  glGenRenderbuffers(1, &gl_->colour);
  glBindRenderbuffer(GL_RENDERBUFFER, gl_->colour);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_R8, m.width, m.height);
  glGenFramebuffers(1, &gl_->fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, gl_->fbo);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, gl_->colour);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("OSMesa: cannot render into an 8-bit framebuffer");
  gl_->scene = std::make_unique<PadScene>(pad_, opt_.deck_size_m);
  PadScene::setProjection(camera_, m.u0, m.v0, m.width, m.height, true);
}

Renderer::~Renderer() {
  if (!gl_ || !gl_->ctx) return;
  OSMesaMakeCurrent(gl_->ctx, gl_->osmesa_buffer, GL_UNSIGNED_BYTE, 1, 1);
  gl_->scene.reset();
  glDeleteFramebuffers(1, &gl_->fbo);
  glDeleteRenderbuffers(1, &gl_->colour);
  OSMesaDestroyContext(gl_->ctx);
}

GrayImage Renderer::render(const Eigen::Isometry3d& wMc, const Eigen::Isometry3d& wMd) {
  Gl& g = *gl_;
  if (OSMesaGetCurrentContext() != g.ctx)
    OSMesaMakeCurrent(g.ctx, g.osmesa_buffer, GL_UNSIGNED_BYTE, 1, 1);
  g.scene->draw(wMc, wMd);
  const DistortionMap& m = *g.map;
  glReadPixels(0, 0, m.width, m.height, GL_RED, GL_UNSIGNED_BYTE, g.grey.data());
  GrayImage out(camera_.width_px, camera_.height_px);
  m.remap(g.grey.data(), out.pixels.data());
  if (opt_.blur_sigma_px <= 0 && opt_.noise_std <= 0) return out;
  // Scratch images kept from frame to frame: no allocation, no page to clear, per frame.
  std::vector<float>& fimg = g.blur_in;
  fimg.assign(out.pixels.begin(), out.pixels.end());
  if (opt_.blur_sigma_px > 0) {  // separable Gaussian, the taps summed in order from -rad
    const int rad = static_cast<int>(std::ceil(3 * opt_.blur_sigma_px));
    std::vector<float> k(2 * rad + 1);
    float ks = 0;
    for (int i = -rad; i <= rad; ++i)
      ks += k[i + rad] = std::exp(-0.5f * i * i / float(opt_.blur_sigma_px * opt_.blur_sigma_px));
    for (float& x : k) x /= ks;
    std::vector<float>& tmp = g.blur_tmp;
    tmp.resize(fimg.size());
    const int W = out.width, H = out.height;
    for (int v = 0; v < H; ++v) {
      const float* __restrict row = fimg.data() + static_cast<std::size_t>(v) * W;
      float* __restrict dst = tmp.data() + static_cast<std::size_t>(v) * W;
      auto clamped = [&](int u) {
        float s = 0;
        for (int i = -rad; i <= rad; ++i) s += k[i + rad] * row[std::clamp(u + i, 0, W - 1)];
        return s;
      };
      int u = 0;
      for (; u < std::min(rad, W); ++u) dst[u] = clamped(u);
      for (; u < W - rad; ++u) {
        float s = 0;
        for (int i = -rad; i <= rad; ++i) s += k[i + rad] * row[u + i];
        dst[u] = s;
      }
      for (; u < W; ++u) dst[u] = clamped(u);
    }
    for (int v = 0; v < H; ++v) {
      float* __restrict dst = fimg.data() + static_cast<std::size_t>(v) * W;
      std::fill(dst, dst + W, 0.0f);
      for (int i = -rad; i <= rad; ++i) {
        const float* __restrict src =
            tmp.data() + static_cast<std::size_t>(std::clamp(v + i, 0, H - 1)) * W;
        const float ki = k[i + rad];
        for (int u = 0; u < W; ++u) dst[u] += ki * src[u];
      }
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
