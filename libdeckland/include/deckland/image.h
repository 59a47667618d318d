#pragma once
/// \file
/// \brief A grayscale image passed to deckland without a copy, and a small owning image.

#include <cstdint>
#include <vector>

namespace deckland {

/// \brief A non-owning view of an 8-bit grayscale image (row-major, row 0 on top).
///
/// `data[y * stride + x]` is the pixel of column x, row y. A ROS `sensor_msgs/Image` of encoding
/// mono8 or a simulator's frame buffer can be passed as it is: `stride` is its step in bytes.
struct GrayImageView {
  const std::uint8_t* data = nullptr;
  int width = 0;   ///< pixels
  int height = 0;  ///< pixels
  int stride = 0;  ///< bytes from one row to the next (>= width)

  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
};

/// A rectangle of an image: columns [x, x + width), rows [y, y + height), pixels.
struct ImageRegion {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;

  bool empty() const { return width <= 0 || height <= 0; }
};

/// An owning 8-bit grayscale image (stride == width).
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  ///< width * height bytes, row-major, row 0 on top

  GrayImage() = default;
  GrayImage(int w, int h, std::uint8_t fill = 0)
      : width(w), height(h), pixels(static_cast<std::size_t>(w) * h, fill) {}

  std::uint8_t& at(int x, int y) { return pixels[static_cast<std::size_t>(y) * width + x]; }
  std::uint8_t at(int x, int y) const { return pixels[static_cast<std::size_t>(y) * width + x]; }
  GrayImageView view() const { return {pixels.data(), width, height, width}; }
};

}  // namespace deckland
