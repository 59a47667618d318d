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
  /// world) with the deck at wMd, back to front (no depth buffer). The cells of the sea no pixel
  /// shows are not drawn: those the deck top hides from the camera (hiddenSeaCells(): in the image
  /// each lies inside the deck top by more than kHiddenMargin_px, so the deck top, drawn after the
  /// sea, overwrites every pixel the cell would have covered) and those out of view
  /// (outOfViewSeaCells(): beyond an edge of the viewport by more than kHiddenMargin_px, or behind
  /// the camera). The frame is the same pixel for pixel.
  void draw(const Eigen::Isometry3d& wMc, const Eigen::Isometry3d& wMd);

  /// For tests and benchmarks: with false, every cell of the sea is drawn (the frames are the same
  /// either way).
  void setSeaCulling(bool on) { cull_sea_ = on; }
  /// The sea cells the last draw() left out as hidden by the deck top.
  int hiddenSeaCells() const { return hidden_sea_cells_; }
  /// The sea cells the last draw() left out as out of view (not counting those hidden).
  int outOfViewSeaCells() const { return out_of_view_sea_cells_; }

  /// How far inside the deck top's image, or beyond the viewport, a sea cell's image must lie to
  /// be left out, pixels.
  static constexpr double kHiddenMargin_px = 2.0;

 private:
  /// Fills sea_index_ with the vertices of the cells of the sea grid that are neither hidden by
  /// the deck top from the camera (eMw: the world in GL eye coordinates, eMd: the deck) nor out of
  /// view, by the projection and viewport current in the context, and counts the others; leaves
  /// sea_index_ as it was if no cell is left out.
  void selectVisibleSea(const Eigen::Matrix4d& eMw, const Eigen::Matrix4d& eMd);

  PadLayout pad_;
  Eigen::Vector2d deck_size_m_;
  Eigen::Vector2d pad_half_;
  double printed_over_black_ = 1.0;  // the printed tag's side over its black square's
  std::vector<unsigned> tag_tex_;
  long sea_i0_ = 0, sea_j0_ = 0;          // the sea grid's first cell, when sea_xyz_ is filled
  std::vector<float> sea_xyz_, sea_rgb_;  // the sea grid around the camera (vertex arrays)
  std::vector<unsigned> sea_index_;       // the vertices of the cells drawn, when some are hidden
  std::vector<unsigned char> sea_node_;   // per grid node, scratch of selectVisibleSea()
  bool cull_sea_ = true;
  int hidden_sea_cells_ = 0, out_of_view_sea_cells_ = 0;
};

}  // namespace deckland::sim
