// Detection of the pad's tags: corner order, tag frame, filtering, bad input.
#include <gtest/gtest.h>

#include <algorithm>

#include "PerceptionTestUtil.h"
#include "deckland/input_error.h"
#include "deckland/perception/tag_detector.h"

using namespace deckland;
using namespace deckland_test;

namespace {

std::vector<int> idsOf(const std::vector<TagDetection>& dets) {
  std::vector<int> ids;
  for (const auto& d : dets) ids.push_back(d.id);
  return ids;
}

}  // namespace

// The corner order and the tag frame are fixed by docs/architecture.md; hold ViSP's output to them
// on views whose every corner is known, turned about the optical axis and tilted.
TEST(TagDetector, CornersAndTagFrameMatchTheLayout) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  for (const View& v : {View{"nadir", 1.4, 0.0, 0.0, 0, 0, 0, 0, 0},
                        View{"turned", 1.4, 0.05, -0.03, 0, 0, 70, 1.0, 0},
                        View{"tilted", 1.6, -0.4, 0.2, 20, 30, -120, 1.0, 0.5}}) {
    SCOPED_TRACE(v.name);
    const Eigen::Isometry3d cMp = poseOf(v);
    TagDetector detector(pad, cam);
    const auto dets = detector.detect(render(pad, cam, v).view());
    ASSERT_EQ(idsOf(dets), (std::vector<int>{0, 1, 2, 3, 4}));
    for (const TagDetection& d : dets) {
      SCOPED_TRACE(d.id);
      const TagSpec& spec = *pad.find(d.id);
      const auto corners = spec.cornersInPad();
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector2d truth = cam.project(cMp * corners[c]);
        EXPECT_LT((d.corners_px[c] - truth).norm(), 0.5) << "corner " << c;
        EXPECT_LT((d.corners_ideal_px[c] - cam.undistortToIdealPixel(truth)).norm(), 0.5);
      }
      const Eigen::Isometry3d cMt_true = cMp * spec.pMt();
      EXPECT_LT(positionError(d.cMt, cMt_true), 0.01);
      // A lone tag's orientation is the weak part of its pose (the reason for the joint method);
      // when the tag is ambiguous, one of its two solutions is the right one.
      EXPECT_LT(deg(std::min(angleError(d.cMt, cMt_true),
                             d.ambiguous ? angleError(d.cMt_alt, cMt_true) : 1e9)),
                3.0);
      EXPECT_EQ(d.size_m, spec.size_m);
      EXPECT_GT(d.decision_margin, 40.0);
      EXPECT_LT(d.reprojection_error_px, 0.5);
      EXPECT_LE(d.reprojection_error_px, d.alt_reprojection_error_px);
    }
  }
}

TEST(TagDetector, TagYawInTheLayoutTurnsTheTagFrame) {
  PadLayout pad = parsePadLayout(
      "family: tag36h11\n"
      "tags:\n"
      "  - {id: 7, size: 0.2, position: [0.1, -0.05, 0.0], yaw: 0.9}\n"
      "  - {id: 9, size: 0.12, position: [-0.2, 0.15, 0.0], yaw: -2.0}\n");
  const CameraModel cam = shippedCamera();
  const View v{"v", 1.2, 0.0, 0.0, 10, 200, 15, 1.0, 0};
  const Eigen::Isometry3d cMp = poseOf(v);
  TagDetector detector(pad, cam);
  const auto dets = detector.detect(render(pad, cam, v).view());
  ASSERT_EQ(idsOf(dets), (std::vector<int>{7, 9}));
  for (const TagDetection& d : dets) {
    const Eigen::Isometry3d cMt_true = cMp * pad.find(d.id)->pMt();
    EXPECT_LT(positionError(d.cMt, cMt_true), 0.01);
    EXPECT_LT(deg(angleError(d.cMt, cMt_true)), 2.0);
  }
}

TEST(TagDetector, DropsTagsNotInTheLayout) {
  const PadLayout full = shippedPad();
  PadLayout part = full;
  part.tags.erase(std::remove_if(part.tags.begin(), part.tags.end(),
                                 [](const TagSpec& t) { return t.id == 2 || t.id == 4; }),
                  part.tags.end());
  const CameraModel cam = shippedCamera();
  TagDetector detector(part, cam);
  const auto dets =
      detector.detect(render(full, cam, View{"v", 1.5, 0, 0, 0, 0, 0, 1.0, 0}).view());
  EXPECT_EQ(idsOf(dets), (std::vector<int>{0, 1, 3}));
}

TEST(TagDetector, DropsDetectionsUnderTheDecisionMargin) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  SyntheticViewConfig faint;
  faint.black_level = 124;
  faint.white_level = 142;
  faint.sea_level = 110;
  faint.sea_texture = 0;
  const GrayImage im = renderPadView(pad, cam, lookDownPose(1.2, 0, 0, 0, 0, 0), faint);
  DetectorConfig lenient;
  lenient.min_decision_margin = 4.0;
  const auto seen = TagDetector(pad, cam, lenient).detect(im.view());
  ASSERT_FALSE(seen.empty());  // AprilTag does find the faint tags ...
  for (const auto& d : seen) EXPECT_LT(d.decision_margin, DetectorConfig{}.min_decision_margin);
  EXPECT_TRUE(
      TagDetector(pad, cam).detect(im.view()).empty());  // ... the default margin drops them
}

TEST(TagDetector, ReadsPaddedRowsLikePackedOnes) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  const GrayImage im = render(pad, cam, View{"v", 2.0, 0.1, 0, 15, 45, 10, 2.0, 0.5});
  const int stride = im.width + 13;
  std::vector<std::uint8_t> padded(static_cast<std::size_t>(stride) * im.height, 99);
  for (int y = 0; y < im.height; ++y)
    std::copy_n(&im.pixels[static_cast<std::size_t>(y) * im.width], im.width,
                &padded[static_cast<std::size_t>(y) * stride]);
  TagDetector detector(pad, cam);
  const auto a = detector.detect(im.view());
  const auto b = detector.detect(GrayImageView{padded.data(), im.width, im.height, stride});
  ASSERT_EQ(idsOf(a), idsOf(b));
  ASSERT_FALSE(a.empty());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].corners_px[2], b[i].corners_px[2]);
    EXPECT_TRUE(a[i].cMt.isApprox(b[i].cMt));
  }
}

TEST(TagDetector, RefusesBadImages) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  TagDetector detector(pad, cam);
  EXPECT_THROW(detector.detect(GrayImageView{}), InputError);
  const GrayImage small(320, 240, 128);
  try {
    detector.detect(small.view());
    ADD_FAILURE() << "a 320x240 image was accepted for a 640x480 camera";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
  const GrayImage ok(640, 480, 128);
  EXPECT_THROW(detector.detect(GrayImageView{ok.pixels.data(), 640, 480, 600}), InputError);
  EXPECT_TRUE(detector.detect(ok.view()).empty());  // a blank image: no tag, no error
}

TEST(TagDetector, RefusesBadConfig) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  DetectorConfig c;
  c.decimation = 0.5;
  EXPECT_THROW(TagDetector(pad, cam, c), InputError);
  c = {};
  c.threads = 0;
  EXPECT_THROW(TagDetector(pad, cam, c), InputError);
  c = {};
  c.ambiguity_ratio = 0.5;
  EXPECT_THROW(c.validate(), InputError);
  CameraModel bad = cam;
  bad.width_px = 0;
  EXPECT_THROW(TagDetector(pad, bad), InputError);
}
