#pragma once
/// \file
/// \brief The landing pad: which AprilTags it carries, where, and how big (docs/architecture.md).
///
/// Frames: `pad` has its origin at the pad centre on its surface, z up out of the pad, x towards
/// the vessel's bow. `tag_<id>` has its origin at the tag centre, x towards the right of the
/// printed tag image, y towards its top, z out of the pad; the printed image is the one
/// `apriltag_to_image()` returns (row 0 on top). `pMt` is the pose of a tag frame in the pad frame.

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace deckland {

/// One tag of the pad.
struct TagSpec {
  int id = 0;
  double size_m = 0.0;                                   ///< edge of the outer black square, m
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  ///< tag centre in the pad frame, m
  double yaw_rad = 0.0;  ///< rotation of the tag frame about the pad's z axis, rad

  /// Pose of this tag's frame in the pad frame (the fixed transform of the paper's eq. (1)).
  Eigen::Isometry3d pMt() const;

  /// Corners of the outer black square in the pad frame, m. Order: the printed image's
  /// bottom-left, bottom-right, top-right, top-left, i.e. tag-frame (-s/2,-s/2), (+s/2,-s/2),
  /// (+s/2,+s/2), (-s/2,+s/2): counter-clockwise seen from above the pad.
  std::array<Eigen::Vector3d, 4> cornersInPad() const;
};

/// The pad layout of a `pad.yaml`.
struct PadLayout {
  std::string family = "tag36h11";  ///< AprilTag family of every tag (see knownTagFamilies())
  std::vector<TagSpec> tags;
  /// Outer extent of the pad surface, m (x along the bow, y to port); 0 x 0 when not given.
  Eigen::Vector2d size_m = Eigen::Vector2d::Zero();
  std::string source;  ///< the file it was read from, for messages ("" if built in code)

  /// The tag with this id, or nullptr when the layout does not have it.
  const TagSpec* find(int id) const;

  /// Check the layout as loadPadLayout() does (known family, ids in range and unique, positive
  /// sizes, no tag overlapping another, tags on the pad). Throws InputError.
  void validate() const;
};

/// \brief Read and validate a pad YAML file (format in docs/architecture.md).
///
/// Keys: `family` (optional, default tag36h11), `size: [x, y]` (optional pad extent, m), `tags`
/// (a list of {id, size, position, yaw}). A duplicate id, a non-positive size, overlapping tags,
/// an unknown family, a missing or unknown key: InputError naming the file, line and field.
PadLayout loadPadLayout(const std::string& path);

/// The same, from YAML text; `name` stands for the file name in messages.
PadLayout parsePadLayout(const std::string& yaml_text, const std::string& name = "<pad>");

}  // namespace deckland
