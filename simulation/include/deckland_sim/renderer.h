#pragma once
/// \file
/// \brief Offscreen camera (OSMesa, fixed-function OpenGL): 8-bit grey frames of the pad on its
/// deck on the sea, with the intrinsics and plumb_bob distortion of the camera YAML.
///
/// The scene (PadScene) is rendered through an ideal pinhole camera with the same K (glFrustum from
/// fx, fy, cx, cy, on a canvas large enough to hold every distorted pixel) into an 8-bit
/// single-channel framebuffer, read back as it is, then remapped through the camera's
/// DistortionMap (CameraModel::undistortToIdealPixel() at every pixel, precomputed; bilinear,
/// fixed-point): pixel (u, v) of the output is what the real, distorting lens shows. Tags are
/// textured with deckland::tagBitmap() (nearest neighbour), so the detector sees the real codes.
/// The context, the framebuffer, the textures and the map are made once, in the constructor. One
/// OSMesa context a renderer; create renderers after fork(), never share one across processes.
/// The first renderer calls setLlvmpipeThreads().

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "deckland/perception/camera_model.h"
#include "deckland/image.h"
#include "deckland/perception/pad_layout.h"

namespace deckland::sim {

struct RenderOptions {
  Eigen::Vector2d deck_size_m{4.0, 3.0};  ///< grey deck around the pad
  double noise_std = 0.0;                 ///< Gaussian pixel noise, grey levels
  double blur_sigma_px = 0.0;             ///< Gaussian blur, pixels
  std::uint64_t seed = 1;                 ///< noise stream
};

/// Sets LP_NUM_THREADS=0 unless the environment already has it: llvmpipe then rasterises on the
/// calling thread, without worker threads, which is fastest for these frames (docs/perf.md) and
/// gives each campaign worker process one rendering thread. Takes effect only before the process'
/// first OSMesa context.
void setLlvmpipeThreads();

class Renderer {
 public:
  Renderer(const CameraModel& camera, const PadLayout& pad, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// The frame (deckland::GrayImage, row 0 on top) seen by a camera at wMc (camera_optical in the
  /// world) with the deck at wMd.
  GrayImage render(const Eigen::Isometry3d& wMc, const Eigen::Isometry3d& wMd);

  const CameraModel& camera() const { return camera_; }

 private:
  struct Gl;
  CameraModel camera_;
  PadLayout pad_;
  RenderOptions opt_;
  std::unique_ptr<Gl> gl_;
  std::mt19937_64 rng_;
};

/// Write a grey image as an 8-bit PNG. Throws std::runtime_error when the file cannot be written.
void writePng(const std::string& path, const GrayImage& image);

}  // namespace deckland::sim
