#pragma once
/// \file
/// \brief AprilTag families known to deckland, and the printed bitmap of a tag.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace deckland {

/// Geometry of an AprilTag family, in bits (cells) of the printed tag.
struct TagFamilyInfo {
  std::string name;         ///< e.g. "tag36h11"
  int width_at_border = 0;  ///< cells across the outer black square (the tag "size" spans these)
  int total_width = 0;      ///< cells across the whole printed tag, white quiet border included
  bool reversed_border = false;  ///< true for families whose border is white inside black
  int code_count = 0;            ///< how many ids the family has (ids are 0 .. code_count-1)

  /// Printed edge (quiet border included) over the black-square edge: total_width /
  /// width_at_border.
  double printedOverBlack() const { return double(total_width) / double(width_at_border); }
};

/// The families deckland can detect, by AprilTag name.
std::vector<std::string> knownTagFamilies();

/// Facts of a family, or nothing for an unknown name.
std::optional<TagFamilyInfo> tagFamilyInfo(const std::string& family);

/// \brief The printed image of a tag, as `apriltag_to_image()` of the AprilTag library draws it.
///
/// One byte per cell, row-major, row 0 on top, 0 = black and 255 = white; `total_width` cells on a
/// side. Throws std::invalid_argument for an unknown family or an id out of range.
std::vector<std::uint8_t> tagBitmap(const std::string& family, int id, int* total_width);

}  // namespace deckland
