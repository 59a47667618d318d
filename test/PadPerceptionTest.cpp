// PadPerception with tracking: the same pose as the whole-frame search, and the track recovered
// after a loss.
#include <gtest/gtest.h>

#include "PerceptionTestUtil.h"
#include "deckland/input_error.h"
#include "deckland/perception/pad_estimator.h"

using namespace deckland;
using namespace deckland_test;

namespace {

// `im` moved `dx` px to the right (uncovered pixels: the sea's grey).
GrayImage shifted(const GrayImage& im, int dx) {
  GrayImage out(im.width, im.height, 70);
  for (int y = 0; y < im.height; ++y)
    for (int x = 0; x < im.width; ++x)
      if (x - dx >= 0 && x - dx < im.width) out.at(x, y) = im.at(x - dx, y);
  return out;
}

TrackingConfig tracking(double max_decimation) {
  TrackingConfig t;
  t.enabled = true;
  t.max_decimation = max_decimation;
  return t;
}

}  // namespace

TEST(PadPerception, RegionAtTheSameDecimationGivesThePoseOfTheWholeFrame) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  // Regions at decimation 2 only (as the whole-frame search): the same corners and pose, to
  // AprilTag's single-precision arithmetic (a region at another decimation moves corners by
  // hundredths of a pixel).
  TrackingConfig t = tracking(2.0);
  t.min_decimated_tag_px = 4.0;
  PadPerception tracked(pad, cam, {}, {}, t);
  PadPerception whole(pad, cam);
  const View views[] = {{"2.5 m", 2.5, 0.1, 0.05, 10, 30, 20, 2.0, 0.3},
                        {"2.4 m", 2.4, 0.1, 0.05, 10, 30, 21, 2.0, 0.3},
                        {"2.3 m", 2.3, 0.1, 0.05, 10, 30, 22, 2.0, 0.3}};
  double stamp = 0.0;
  int regions = 0;
  for (const View& v : views) {
    const GrayImage im = render(pad, cam, v);
    const PadEstimate a = tracked.process(im.view(), stamp);
    const PadEstimate b = whole.process(im.view(), stamp);
    stamp += 1.0 / 30;
    ASSERT_TRUE(a.found && b.found) << v.name;
    regions += tracked.lastPlan().full_frame ? 0 : 1;
    ASSERT_EQ(tracked.lastDetections().size(), whole.lastDetections().size()) << v.name;
    for (std::size_t i = 0; i < whole.lastDetections().size(); ++i)
      for (int c = 0; c < 4; ++c)
        EXPECT_LT(
            (tracked.lastDetections()[i].corners_px[c] - whole.lastDetections()[i].corners_px[c])
                .norm(),
            1e-3);
    EXPECT_LT(positionError(a.cMp, b.cMp), 1e-6) << v.name;
    EXPECT_LT(angleError(a.cMp, b.cMp), 1e-5) << v.name;
    EXPECT_EQ(a.reliable, b.reliable);
  }
  EXPECT_EQ(regions, 2);  // frames 2 and 3 were searched in the region
}

TEST(PadPerception, TrackedDescentStaysInTheRegionAndCloseToTheTruth) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  PadPerception perception(pad, cam, {}, {}, tracking(4.0));
  int regions = 0;
  for (int i = 0; i < 10; ++i) {
    const View v{"descent", 3.0 - 0.15 * i, 0.05 * i, -0.02 * i, 8, 20, 3.0 * i, 1.5, 0.3};
    const PadEstimate e = perception.process(render(pad, cam, v, 11 + i).view(), i / 30.0);
    ASSERT_TRUE(e.found) << i;
    EXPECT_LT(positionError(e.cMp, poseOf(v)), 0.01) << i;
    EXPECT_LT(deg(angleError(e.cMp, poseOf(v))), 1.0) << i;
    regions += perception.lastPlan().full_frame ? 0 : 1;
  }
  EXPECT_GE(regions, 8);
}

TEST(PadPerception, SmallCentreTagFoundFarIsSearchedOnItsOwnAtFullResolution) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  // From 3 m the centre tag is ~18 px and the 0.20 m tags ~35 px. The first frame, at full
  // resolution, finds all five tags.
  DetectorConfig full_res;
  full_res.decimation = 1.0;
  PadPerception tracked(pad, cam, full_res, {}, tracking(8.0));
  const View v{"3 m", 3.0, 0.05, 0.02, 5, 30, 10, 1.0, 0.3};
  const GrayImage im = render(pad, cam, v, 7);
  ASSERT_TRUE(tracked.process(im.view(), 0.0).found);
  ASSERT_EQ(tracked.lastDetections().size(), 5u);
  // Tracked: the region at the decimation of the 0.20 m tags (2, with min_decimated_tag_px 16),
  // the centre tag in its own box at 1; all five found, the pose as close to the truth as the
  // full-resolution search's.
  const PadEstimate e = tracked.process(im.view(), 1.0 / 30);
  ASSERT_TRUE(e.found);
  const SearchPlan& plan = tracked.lastPlan();
  ASSERT_TRUE(plan.inRegion());
  EXPECT_DOUBLE_EQ(plan.decimation, 2.0);
  ASSERT_EQ(plan.tag_searches.size(), 1u);
  EXPECT_EQ(plan.tag_searches[0].id, 4);
  EXPECT_DOUBLE_EQ(plan.tag_searches[0].decimation, 1.0);
  EXPECT_EQ(tracked.lastSearches(), 2);
  ASSERT_EQ(tracked.lastDetections().size(), 5u);
  EXPECT_EQ(tracked.lastDetections().back().id, 4);
  PadPerception whole(pad, cam, full_res);
  const PadEstimate w = whole.process(im.view(), 0.0);
  ASSERT_TRUE(w.found);
  EXPECT_LT(positionError(e.cMp, poseOf(v)), positionError(w.cMp, poseOf(v)) + 0.002);
  EXPECT_LT(deg(angleError(e.cMp, poseOf(v))), deg(angleError(w.cMp, poseOf(v))) + 0.2);
}

TEST(PadPerception, TrackRecoversWithinThreeFramesOfALoss) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  PadPerception perception(pad, cam, {}, {}, tracking(4.0));
  const View here{"here", 2.0, 0.0, 0.0, 5, 0, 0, 1.0, 0.2};
  const GrayImage centred = render(pad, cam, here);
  double t = 0.0;
  for (int i = 0; i < 3; ++i, t += 1.0 / 30)
    ASSERT_TRUE(perception.process(centred.view(), t).found);
  ASSERT_FALSE(perception.lastPlan().full_frame);
  // A frame without the pad loses the track.
  EXPECT_FALSE(perception.process(GrayImage(640, 480, 70).view(), t).found);
  EXPECT_FALSE(perception.tracker().tracking());
  t += 1.0 / 30;
  // The pad shows again elsewhere in the image: found at once by the whole-frame search, and
  // tracked in its region from the next frame.
  const GrayImage moved = shifted(centred, 150);
  int frames_to_recover = -1;
  for (int i = 0; i < 3; ++i, t += 1.0 / 30) {
    const PadEstimate e = perception.process(moved.view(), t);
    if (e.found && frames_to_recover < 0) frames_to_recover = i;
  }
  EXPECT_EQ(frames_to_recover, 0);
  EXPECT_FALSE(perception.lastPlan().full_frame);
  // The pad jumps 300 px (a jolt of the vehicle), beyond the region: the region gives nothing, and
  // the whole frame is searched again in the same frame.
  const PadEstimate e = perception.process(shifted(centred, -150).view(), t);
  EXPECT_TRUE(e.found);
  EXPECT_EQ(perception.lastSearches(), 2);
  EXPECT_EQ(perception.lastPlan().reason, SearchReason::kRegionGaveNone);
}

TEST(PadPerception, PadComingIntoViewAfterALongAbsenceIsFoundWithinThreeFrames) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  TrackingConfig t = tracking(8.0);
  t.untracked_search_every = 3;
  t.untracked_after_frames = 5;
  const GrayImage sea(640, 480, 70);
  const GrayImage in_view = render(pad, cam, {"here", 2.0, 0.0, 0.0, 5, 0, 0, 1.0, 0.2});
  // The pad comes into view at each frame of the every-third-frame cycle: found within three
  // frames every time.
  for (int offset = 0; offset < 3; ++offset) {
    PadPerception perception(pad, cam, {}, {}, t);
    double stamp = 0.0;
    int not_searched = 0;
    for (int i = 0; i < 20 + offset; ++i, stamp += 1.0 / 30) {
      EXPECT_FALSE(perception.process(sea.view(), stamp).found);
      if (perception.lastSearches() == 0) {
        ++not_searched;
        EXPECT_FALSE(perception.lastPlan().searched());
        EXPECT_TRUE(perception.lastDetections().empty());
      }
    }
    EXPECT_GE(not_searched, 10) << offset;
    int frames_to_find = -1;
    for (int i = 0; i < 3 && frames_to_find < 0; ++i, stamp += 1.0 / 30)
      if (perception.process(in_view.view(), stamp).found) frames_to_find = i;
    EXPECT_GE(frames_to_find, 0) << offset;
    EXPECT_LE(frames_to_find, 2) << offset;
    // Tracked from the next frame.
    EXPECT_TRUE(perception.process(in_view.view(), stamp).found);
    EXPECT_TRUE(perception.lastPlan().inRegion()) << offset;
  }
  // A wrongly sized image is refused on a frame that is not searched too.
  PadPerception perception(pad, cam, {}, {}, t);
  double stamp = 0.0;
  while (perception.lastSearches() != 0 || stamp == 0.0) {
    perception.process(sea.view(), stamp);
    stamp += 1.0 / 30;
  }
  ASSERT_FALSE(perception.tracker().plan(stamp).searched());
  EXPECT_THROW(perception.process(GrayImage(320, 240, 70).view(), stamp), InputError);
}
