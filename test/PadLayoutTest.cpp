// Pad YAML: the shipped pads load, and each kind of bad file is refused with file, line and field.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "deckland/input_error.h"
#include "deckland/perception/pad_layout.h"

using deckland::InputError;
using deckland::PadLayout;

namespace {

// Parses `text`, expects an InputError, and returns its message.
std::string refusal(const std::string& text) {
  try {
    deckland::parsePadLayout(text, "bad.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return "";
}

}  // namespace

TEST(PadLayout, ShippedSimulatedPadIsThePapers) {
  const PadLayout pad = deckland::loadPadLayout(DECKLAND_SOURCE_DIR "/config/pad.yaml");
  EXPECT_EQ(pad.family, "tag36h11");
  ASSERT_EQ(pad.tags.size(), 5u);
  EXPECT_DOUBLE_EQ(pad.size_m.x(), 0.70);
  const auto* centre = pad.find(4);
  ASSERT_NE(centre, nullptr);
  EXPECT_LT(centre->position_m.norm(), 1e-12);
  for (int id = 0; id < 4; ++id) {
    ASSERT_NE(pad.find(id), nullptr);
    EXPECT_GT(pad.find(id)->size_m, centre->size_m);  // four large tags, one small at the centre
  }
  EXPECT_EQ(pad.find(99), nullptr);
}

TEST(PadLayout, ShippedRealPadHasFourMoreTags) {
  const PadLayout pad = deckland::loadPadLayout(DECKLAND_SOURCE_DIR "/config/pad_real.yaml");
  EXPECT_EQ(pad.tags.size(), 9u);
}

TEST(PadLayout, TagFrameAndCorners) {
  deckland::TagSpec t;
  t.id = 0;
  t.size_m = 0.2;
  t.position_m = {0.1, -0.2, 0.0};
  t.yaw_rad = M_PI / 2;
  const auto c = t.cornersInPad();
  // yaw 90 deg: the tag's x axis is the pad's y axis; bottom-left (-h,-h) maps to (+h,-h) + centre.
  EXPECT_NEAR(c[0].x(), 0.1 + 0.1, 1e-12);
  EXPECT_NEAR(c[0].y(), -0.2 - 0.1, 1e-12);
  EXPECT_NEAR(c[2].x(), 0.1 - 0.1, 1e-12);
  EXPECT_NEAR(c[2].y(), -0.2 + 0.1, 1e-12);
  const Eigen::Vector3d origin = t.pMt() * Eigen::Vector3d::Zero();
  EXPECT_NEAR((origin - t.position_m).norm(), 0.0, 1e-12);
}

TEST(PadLayout, YawDefaultsToZeroAndFamilyToTag36h11) {
  const PadLayout pad =
      deckland::parsePadLayout("tags:\n  - {id: 3, size: 0.1, position: [0, 0, 0]}\n");
  EXPECT_EQ(pad.family, "tag36h11");
  EXPECT_EQ(pad.tags[0].yaw_rad, 0.0);
}

TEST(PadLayout, RefusesDuplicateIds) {
  const std::string msg = refusal(
      "family: tag36h11\n"
      "tags:\n"
      "  - {id: 1, size: 0.1, position: [0.3, 0, 0]}\n"
      "  - {id: 1, size: 0.1, position: [-0.3, 0, 0]}\n");
  EXPECT_NE(msg.find("bad.yaml:4:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tags[1].id"), std::string::npos) << msg;
  EXPECT_NE(msg.find("duplicate id 1"), std::string::npos) << msg;
}

TEST(PadLayout, RefusesNonPositiveSize) {
  const std::string msg = refusal(
      "tags:\n"
      "  - id: 2\n"
      "    size: -0.2\n"
      "    position: [0, 0, 0]\n");
  EXPECT_NE(msg.find("bad.yaml:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tags[0].size"), std::string::npos) << msg;
  EXPECT_NE(msg.find("positive"), std::string::npos) << msg;
  EXPECT_NE(refusal("tags:\n  - {id: 2, size: 0, position: [0, 0, 0]}\n").find("positive"),
            std::string::npos);
}

TEST(PadLayout, RefusesOverlappingTags) {
  // 0.2 m tags 0.22 m apart: their printed 0.25 m squares cover each other's black squares.
  const std::string msg = refusal(
      "tags:\n"
      "  - {id: 0, size: 0.2, position: [0.0, 0, 0]}\n"
      "  - {id: 1, size: 0.2, position: [0.22, 0, 0]}\n");
  EXPECT_NE(msg.find("bad.yaml:3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("overlaps"), std::string::npos) << msg;
  // Rotated 45 degrees, a tag that clears another axis-aligned one can still overlap it.
  EXPECT_NE(refusal("tags:\n"
                    "  - {id: 0, size: 0.2, position: [0.0, 0, 0]}\n"
                    "  - {id: 1, size: 0.2, position: [0.27, 0, 0], yaw: 0.785398}\n")
                .find("overlaps"),
            std::string::npos);
  // Side by side with white borders touching is fine.
  EXPECT_NO_THROW(
      deckland::parsePadLayout("tags:\n"
                               "  - {id: 0, size: 0.2, position: [0.0, 0, 0]}\n"
                               "  - {id: 1, size: 0.2, position: [0.25, 0, 0]}\n"));
}

TEST(PadLayout, RefusesTagsOffThePad) {
  const std::string msg =
      refusal("size: [0.5, 0.5]\ntags:\n  - {id: 0, size: 0.2, position: [0.2, 0, 0]}\n");
  EXPECT_NE(msg.find("beyond the pad"), std::string::npos) << msg;
}

TEST(PadLayout, RefusesUnknownFamily) {
  const std::string msg =
      refusal("family: tag99h1\ntags:\n  - {id: 0, size: 0.1, position: [0, 0, 0]}\n");
  EXPECT_NE(msg.find("bad.yaml:1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown AprilTag family 'tag99h1'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tag36h11"), std::string::npos) << msg;  // lists what is accepted
}

TEST(PadLayout, RefusesIdOutsideFamily) {
  const std::string msg =
      refusal("family: tag16h5\ntags:\n  - {id: 40, size: 0.1, position: [0, 0, 0]}\n");
  EXPECT_NE(msg.find("tags[0].id"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0..29"), std::string::npos) << msg;
}

TEST(PadLayout, RefusesMissingKeys) {
  std::string msg = refusal("tags:\n  - {id: 0, position: [0, 0, 0]}\n");
  EXPECT_NE(msg.find("bad.yaml:2:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("tags[0].size: missing"), std::string::npos) << msg;
  msg = refusal("family: tag36h11\n");
  EXPECT_NE(msg.find("tags: missing"), std::string::npos) << msg;
  msg = refusal("tags:\n  - {id: 0, size: 0.1}\n");
  EXPECT_NE(msg.find("tags[0].position: missing"), std::string::npos) << msg;
}

TEST(PadLayout, RefusesUnknownKeys) {
  std::string msg = refusal("tags:\n  - {id: 0, size: 0.1, position: [0, 0, 0], colour: red}\n");
  EXPECT_NE(msg.find("tags[0].colour: unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("yaw"), std::string::npos) << msg;  // names the accepted keys
  msg = refusal("famliy: tag36h11\ntags:\n  - {id: 0, size: 0.1, position: [0, 0, 0]}\n");
  EXPECT_NE(msg.find("bad.yaml:1: famliy: unknown key"), std::string::npos) << msg;
}

TEST(PadLayout, RefusesWrongTypesAndShapes) {
  EXPECT_NE(refusal("tags:\n  - {id: zero, size: 0.1, position: [0, 0, 0]}\n").find("tags[0].id"),
            std::string::npos);
  EXPECT_NE(refusal("tags:\n  - {id: 0, size: 0.1, position: [0, 0]}\n").find("expected 3 numbers"),
            std::string::npos);
  EXPECT_NE(refusal("tags:\n  - {id: 0, size: .nan, position: [0, 0, 0]}\n").find("finite"),
            std::string::npos);
  EXPECT_NE(refusal("tags: 5\n").find("expected a list"), std::string::npos);
  EXPECT_NE(refusal("tags: []\n").find("at least one tag"), std::string::npos);
  EXPECT_NE(refusal("").find("empty"), std::string::npos);
  EXPECT_NE(refusal("tags: [\n").find("not valid YAML"), std::string::npos);
}

TEST(PadLayout, MissingFileIsNamed) {
  try {
    deckland::loadPadLayout("/nonexistent/pad.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/pad.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(PadLayout, ValidateCatchesLayoutsBuiltInCode) {
  PadLayout pad;
  deckland::TagSpec t;
  t.id = 0;
  t.size_m = 0.1;
  pad.tags = {t, t};
  EXPECT_THROW(pad.validate(), InputError);
  pad.tags[1].id = 1;
  pad.tags[1].position_m.x() = 0.5;
  EXPECT_NO_THROW(pad.validate());
}
