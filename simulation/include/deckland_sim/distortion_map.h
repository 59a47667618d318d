#pragma once
/// \file
/// \brief The lens distortion as a precomputed integer lookup: for each pixel of the distorting
/// camera, where in an ideal pinhole image (the canvas) it looks, as a byte offset and three 8-bit
/// bilinear weights. Made once per camera model and process (campaign workers inherit it from
/// the parent), applied per frame with integer arithmetic only.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "deckland/perception/camera_model.h"

namespace deckland::sim {

/// The ideal canvas that holds every distorted pixel of the camera, and the taps into it. The
/// canvas is an 8-bit grey image, row 0 on top, `width` bytes a row; its top-left pixel is pixel
/// (u0, v0) of the ideal camera image.
struct DistortionMap {
  int u0 = 0, v0 = 0, width = 0, height = 0;
  /// Per output pixel (camera.width_px x camera.height_px, row 0 on top): the canvas byte of its
  /// top-left neighbour, and the weights (out of 256) of its right, lower and lower-right
  /// neighbours; the top-left's weight is 256 minus their sum.
  std::vector<std::int32_t> offset;
  std::vector<std::uint8_t> right, down, down_right;

  /// out[i] = the bilinear sample of `canvas` (width x height bytes) for output pixel i, over
  /// every pixel of the camera.
  void remap(const std::uint8_t* canvas, std::uint8_t* out) const;
};

/// The map of `camera` (CameraModel::undistortToIdealPixel() at every pixel). The last one made
/// in the process is kept and given again for the same camera model.
std::shared_ptr<const DistortionMap> distortionMap(const CameraModel& camera);

}  // namespace deckland::sim
