// The fuzz target over the ROS message conversions (fuzz/ros_fuzz_targets.h) in the normal build
// (and under scripts/test --sanitize, through ASan and UBSan): its seeds, made in code, and every
// saved input of fuzz/regressions/ros_messages/ and fuzz/corpus/ros_messages/. The target aborts
// (and this test dies) when a conversion misbehaves on an input.
#include <gtest/gtest.h>
#include <ros/serialization.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "deckland_ros/sensor_conversions.h"
#include "ros_fuzz_targets.h"

namespace fs = std::filesystem;

namespace {

std::vector<std::uint8_t> bytesOf(const std::string& name) {
  for (const auto& [n, bytes] : deckland::fuzz::rosMessageSeeds()) {
    if (n == name) return bytes;
  }
  ADD_FAILURE() << "no seed " << name;
  return {};
}

}  // namespace

TEST(RosFuzzRegression, SeedsAreHandled) {
  const auto seeds = deckland::fuzz::rosMessageSeeds();
  ASSERT_GE(seeds.size(), 6u);
  for (const auto& [name, bytes] : seeds) {
    SCOPED_TRACE(name);
    deckland::fuzz::rosMessages(bytes.data(), bytes.size());  // aborts on a bug
  }
}

// The seeds are what they say: the wrapping image deserialises to the message that crashed the
// node, and is refused as too large; the valid image is accepted.
TEST(RosFuzzRegression, SeedsDeserialiseToTheirMessages) {
  for (const auto& [name, expected] :
       {std::pair<std::string, deckland_ros::ImageProblem>{"image_rgb8_width_wraps",
                                                           deckland_ros::ImageProblem::kTooLarge},
        {"image_rgb8", deckland_ros::ImageProblem::kNone},
        {"image_mono8", deckland_ros::ImageProblem::kNone}}) {
    std::vector<std::uint8_t> bytes = bytesOf(name);
    ASSERT_GT(bytes.size(), 1u);
    EXPECT_EQ(bytes[0], static_cast<std::uint8_t>(deckland::fuzz::RosMessage::kImage));
    sensor_msgs::Image img;
    ros::serialization::IStream in(bytes.data() + 1, static_cast<std::uint32_t>(bytes.size() - 1));
    ros::serialization::deserialize(in, img);
    EXPECT_EQ(deckland_ros::checkImage(img, nullptr), expected) << name;
    if (name == "image_rgb8_width_wraps") {
      EXPECT_EQ(img.width, 0x55555556u);
      EXPECT_EQ(img.step, 2u);
      EXPECT_EQ(img.data.size(), 2u);
    }
  }
}

// Truncated inputs and arrays that claim more elements than bytes remain are refused at
// deserialisation, without allocating what they claim.
TEST(RosFuzzRegression, TruncatedAndOverlongInputsAreHandled) {
  std::vector<std::uint8_t> bytes = bytesOf("image_mono8");
  for (std::size_t n = 0; n < bytes.size(); n += 7) deckland::fuzz::rosMessages(bytes.data(), n);
  // The data array's length (the last 4 bytes before the 60 pixels) set to 2^32 - 1.
  const std::size_t len_at = bytes.size() - 60 - 4;
  for (int i = 0; i < 4; ++i) bytes[len_at + i] = 0xff;
  deckland::fuzz::rosMessages(bytes.data(), bytes.size());
}

TEST(RosFuzzRegression, EverySavedInputIsHandled) {
  int files = 0;
  for (const char* dir : {"fuzz/regressions/ros_messages", "fuzz/corpus/ros_messages"}) {
    const fs::path d = fs::path(DECKLAND_SOURCE_DIR) / dir;
    if (!fs::is_directory(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (!e.is_regular_file()) continue;
      SCOPED_TRACE(e.path().string());
      std::ifstream in(e.path(), std::ios::binary);
      ASSERT_TRUE(in);
      const std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      deckland::fuzz::rosMessages(reinterpret_cast<const std::uint8_t*>(b.data()), b.size());
      ++files;
    }
  }
  RecordProperty("inputs", files);
}
