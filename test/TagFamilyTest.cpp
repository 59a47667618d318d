// Tag families and bitmaps come from the AprilTag library itself.
#include <gtest/gtest.h>

#include "deckland/perception/tag_family.h"

TEST(TagFamily, Tag36h11Geometry) {
  const auto info = deckland::tagFamilyInfo("tag36h11");
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->width_at_border, 8);
  EXPECT_EQ(info->total_width, 10);
  EXPECT_EQ(info->code_count, 587);
  EXPECT_DOUBLE_EQ(info->printedOverBlack(), 1.25);
  EXPECT_FALSE(deckland::tagFamilyInfo("tag36h12").has_value());
}

TEST(TagFamily, BitmapHasBlackBorderInsideWhiteBorder) {
  int w = 0;
  const auto bmp = deckland::tagBitmap("tag36h11", 0, &w);
  ASSERT_EQ(w, 10);
  ASSERT_EQ(bmp.size(), 100u);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(bmp[i], 255);                       // top white quiet border
    EXPECT_EQ(bmp[10 + 1 + i * 0 + (i % 8)], 0);  // black border row 1, columns 1..8
  }
  EXPECT_EQ(bmp[5 * 10 + 1], 0);  // black border column 1
  EXPECT_EQ(bmp[5 * 10 + 0], 255);
  // Two ids differ in their data cells.
  EXPECT_NE(bmp, deckland::tagBitmap("tag36h11", 1, &w));
  EXPECT_THROW(deckland::tagBitmap("tag36h11", 587, &w), std::invalid_argument);
  EXPECT_THROW(deckland::tagBitmap("nope", 0, &w), std::invalid_argument);
}
