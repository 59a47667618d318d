#pragma once
/// \file
/// \brief The camera's scene in fixed-function OpenGL: the sea, the grey deck, the white pad and
/// its tags (textured with deckland::tagBitmap(), nearest neighbour), under a fixed directional
/// light. Renderer draws it on its canvas; bench/stage_bench draws it on a bare OSMesa context as
/// the floor that Renderer's frame is measured against.

#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"

namespace deckland::sim {

class PadScene {
 public:
  /// Needs the OpenGL context it will draw in to be current: makes the tag textures there and sets
  /// the state every frame shares (light, material, texture mode, no depth test).
  PadScene(const PadLayout& pad, const Eigen::Vector2d& deck_size_m);
  ~PadScene();
  PadScene(const PadScene&) = delete;
  PadScene& operator=(const PadScene&) = delete;

  /// The projection of an ideal pinhole camera with the intrinsics of `camera` onto a viewport of
  /// width x height pixels whose top-left pixel is pixel (u0, v0) of the camera image. With
  /// top_row_first (for a framebuffer object) the image is drawn upside down, so that its row 0
  /// is the image's top and every pixel is what it is in an OSMesa buffer (a window).
  static void setProjection(const CameraModel& camera, int u0, int v0, int width, int height,
                            bool top_row_first);

  /// Clears the colour buffer and draws the scene seen by a camera at wMc (camera_optical in the
  /// world) with the deck at wMd, back to front (no depth buffer).
  void draw(const Eigen::Isometry3d& wMc, const Eigen::Isometry3d& wMd);

 private:
  PadLayout pad_;
  Eigen::Vector2d deck_size_m_;
  Eigen::Vector2d pad_half_;
  double printed_over_black_ = 1.0;  // the printed tag's side over its black square's
  std::vector<unsigned> tag_tex_;
  long sea_i0_ = 0, sea_j0_ = 0;          // the sea grid's first cell, when sea_xyz_ is filled
  std::vector<float> sea_xyz_, sea_rgb_;  // the sea grid around the camera (vertex arrays)
};

}  // namespace deckland::sim
