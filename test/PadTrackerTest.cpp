// PadTracker: the predicted region, its decimation, and when the whole frame is searched instead.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "PerceptionTestUtil.h"
#include "deckland/input_error.h"
#include "deckland/perception/pad_tracker.h"

using namespace deckland;
using namespace deckland_test;

namespace {

// A found estimate at `cMp` and the detections it would come from (the corners projected).
struct Frame {
  PadEstimate estimate;
  std::vector<TagDetection> detections;
};

Frame frameAt(const PadLayout& pad, const CameraModel& cam, const Eigen::Isometry3d& cMp,
              double stamp_s, const Eigen::Vector2d& shift_px = Eigen::Vector2d::Zero()) {
  Frame f;
  f.estimate.found = true;
  f.estimate.reliable = true;
  f.estimate.stamp_s = stamp_s;
  f.estimate.cMp = cMp;
  for (const TagSpec& t : pad.tags) {
    TagDetection d;
    d.id = t.id;
    const auto corners = t.cornersInPad();
    bool inside = true;
    for (int c = 0; c < 4; ++c) {
      d.corners_px[c] = cam.project(cMp * corners[c]) + shift_px;
      inside = inside && d.corners_px[c].x() >= 0 && d.corners_px[c].y() >= 0 &&
               d.corners_px[c].x() <= cam.width_px - 1 && d.corners_px[c].y() <= cam.height_px - 1;
    }
    if (inside) f.detections.push_back(d);
  }
  f.estimate.tags_used.clear();
  for (const auto& d : f.detections) f.estimate.tags_used.push_back(d.id);
  return f;
}

bool regionHolds(const ImageRegion& r, const Eigen::Vector2d& p) {
  return p.x() >= r.x && p.y() >= r.y && p.x() < r.x + r.width && p.y() < r.y + r.height;
}

TrackingConfig tracked() {
  TrackingConfig c;
  c.enabled = true;
  return c;
}

}  // namespace

TEST(PadTracker, FirstFrameAndDisabledSearchTheWholeFrame) {
  PadTracker off(shippedPad(), shippedCamera(), TrackingConfig{false}, 2.0);
  PadTracker on(shippedPad(), shippedCamera(), tracked(), 2.0);
  const SearchPlan a = on.plan(0.0);
  EXPECT_TRUE(a.full_frame);
  EXPECT_EQ(a.reason, SearchReason::kNoTrack);
  EXPECT_EQ(a.region.width, 640);
  EXPECT_EQ(a.region.height, 480);
  EXPECT_DOUBLE_EQ(a.decimation, 2.0);
  const Frame f = frameAt(shippedPad(), shippedCamera(), lookDownPose(2.0, 0, 0, 0, 0, 0), 0.0);
  off.update(off.plan(0.0), f.detections, f.estimate, 0.0);
  EXPECT_EQ(off.plan(1.0 / 30).reason, SearchReason::kDisabled);
  EXPECT_TRUE(off.plan(1.0 / 30).full_frame);
}

TEST(PadTracker, RegionHoldsEveryPredictedTagAndIsSmallerThanTheFrame) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  PadTracker tracker(pad, cam, tracked(), 2.0);
  const Eigen::Isometry3d cMp = aimedPose(3.0, 0.3, -0.2, rad(15), rad(40), rad(30));
  const Frame f = frameAt(pad, cam, cMp, 0.0);
  ASSERT_EQ(f.detections.size(), 5u);
  tracker.update(tracker.plan(0.0), f.detections, f.estimate, 0.0);
  const SearchPlan p = tracker.plan(1.0 / 30);
  ASSERT_FALSE(p.full_frame);
  EXPECT_EQ(p.reason, SearchReason::kTracked);
  for (const auto& d : f.detections)
    for (const auto& c : d.corners_px) EXPECT_TRUE(regionHolds(p.region, c)) << d.id;
  EXPECT_LT(p.region.width * p.region.height, 640 * 480 / 4);
  // The origin on AprilTag's threshold tiles of the decimated image.
  const int align = 4 * static_cast<int>(p.decimation);
  EXPECT_EQ(p.region.x % align, 0);
  EXPECT_EQ(p.region.y % align, 0);
  std::vector<int> expected = p.expected;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(expected, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(PadTracker, RegionFollowsTheImageVelocity) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  PadTracker tracker(pad, cam, tracked(), 2.0);
  const double dt = 1.0 / 30;
  // The pad moves 12 px right a frame in the image.
  const Eigen::Isometry3d cMp0 = lookDownPose(3.0, 0.2, 0, 0, 0, 0);
  const Eigen::Vector2d step(12.0, 0.0);
  Frame f0 = frameAt(pad, cam, cMp0, 0.0);
  tracker.update(tracker.plan(0.0), f0.detections, f0.estimate, 0.0);
  Frame f1 = frameAt(pad, cam, cMp0, dt, step);
  // The estimate of frame 1 as the shifted corners make it: the pad further right.
  f1.estimate.cMp.translation().x() += 3.0 * 12.0 / cam.fx;
  tracker.update(tracker.plan(dt), f1.detections, f1.estimate, dt);
  EXPECT_NEAR(tracker.imageVelocityPxPerS().x(), 12.0 / dt, 1e-6);
  EXPECT_NEAR(tracker.imageVelocityPxPerS().y(), 0.0, 1e-6);
  const SearchPlan p = tracker.plan(2 * dt);
  ASSERT_FALSE(p.full_frame);
  // Frame 2's tags (another 12 px on) lie in the region, whose right edge moved on with them.
  const Frame f2 = frameAt(pad, cam, f1.estimate.cMp, 2 * dt, step);
  for (const auto& d : f2.detections)
    for (const auto& c : d.corners_px) EXPECT_TRUE(regionHolds(p.region, c));
  PadTracker unmoved(pad, cam, tracked(), 2.0);
  unmoved.update(unmoved.plan(0.0), f1.detections, f1.estimate, dt);
  const SearchPlan q = unmoved.plan(2 * dt);
  EXPECT_NEAR((p.region.x + p.region.width) - (q.region.x + q.region.width), 12.0, 1.5);
}

TEST(PadTracker, DecimationFollowsTheFoundTagsApparentSize) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  TrackingConfig c = tracked();
  c.min_decimated_tag_px = 10.0;
  c.max_decimation = 4.0;
  auto planAt = [&](double height_m, bool centre_found) {
    PadTracker tracker(pad, cam, c, 2.0);
    Frame f = frameAt(pad, cam, lookDownPose(height_m, 0, 0, 0, 0, 0), 0.0);
    if (!centre_found) {
      f.detections.erase(std::remove_if(f.detections.begin(), f.detections.end(),
                                        [](const TagDetection& d) { return d.id == 4; }),
                         f.detections.end());
    }
    tracker.update(tracker.plan(0.0), f.detections, f.estimate, 0.0);
    const SearchPlan p = tracker.plan(1.0 / 30);
    EXPECT_FALSE(p.full_frame) << height_m;
    return p;
  };
  // From 4 m the 0.10 m centre tag is 13 px and the 0.20 m tags 26 px: the region at 2, which
  // the large tags allow, and the centre tag on its own at full resolution, in a box around it.
  const SearchPlan far = planAt(4.0, true);
  EXPECT_DOUBLE_EQ(far.decimation, 2.0);
  ASSERT_EQ(far.tag_searches.size(), 1u);
  EXPECT_EQ(far.tag_searches[0].id, 4);
  EXPECT_DOUBLE_EQ(far.tag_searches[0].decimation, 1.0);
  const ImageRegion& box = far.tag_searches[0].region;
  const Eigen::Vector2d centre_px = cam.project(lookDownPose(4.0, 0, 0, 0, 0, 0).translation());
  EXPECT_TRUE(centre_px.x() > box.x + 6.5 && centre_px.x() < box.x + box.width - 6.5 &&
              centre_px.y() > box.y + 6.5 && centre_px.y() < box.y + box.height - 6.5);
  EXPECT_LT(double(box.width) * box.height, 0.2 * far.region.width * far.region.height);
  EXPECT_EQ(std::count(far.expected.begin(), far.expected.end(), 4), 1);
  // Without the centre tag found, the region alone at 2.
  const SearchPlan far_without = planAt(4.0, false);
  EXPECT_DOUBLE_EQ(far_without.decimation, 2.0);
  EXPECT_TRUE(far_without.tag_searches.empty());
  // From 1.2 m the centre tag is 44 px: every tag allows 4 (the largest allowed here), one search;
  // with max_decimation 8 (the default), from 0.5 m (106 px): 8.
  const SearchPlan near = planAt(1.2, true);
  EXPECT_DOUBLE_EQ(near.decimation, 4.0);
  EXPECT_TRUE(near.tag_searches.empty());
  c.max_decimation = 8.0;
  EXPECT_DOUBLE_EQ(planAt(0.5, true).decimation, 8.0);
}

TEST(PadTracker, WithoutThePadOnlyEveryThirdFrameIsSearched) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  TrackingConfig c = tracked();
  c.untracked_after_frames = 5;
  c.untracked_search_every = 3;
  PadTracker tracker(pad, cam, c, 2.0);
  const double dt = 1.0 / 30;
  std::string searched;
  int i = 0;
  for (; i < 14; ++i) {
    const SearchPlan p = tracker.plan(i * dt);
    searched += p.searched() ? 'S' : '-';
    if (p.searched()) {
      EXPECT_TRUE(p.full_frame);
      EXPECT_EQ(p.reason, SearchReason::kNoTrack);
    } else {
      EXPECT_FALSE(p.full_frame);
      EXPECT_FALSE(p.inRegion());
      EXPECT_EQ(p.reason, SearchReason::kNotSearched);
      EXPECT_EQ(p.region.width * p.region.height, 0);
    }
    tracker.update(p, {}, PadEstimate{}, i * dt);
  }
  // Before the pad was ever found: the first frame, then every third (the pad coming into view
  // is found within three frames).
  EXPECT_EQ(searched, "S--S--S--S--S-");
  EXPECT_EQ(tracker.framesWithoutPad(), 14);
  // The pad found on a searched frame: tracked from the next frame on.
  for (; !tracker.plan(i * dt).searched(); ++i)
    tracker.update(tracker.plan(i * dt), {}, {}, i * dt);
  const Frame f = frameAt(pad, cam, lookDownPose(2.5, 0, 0, 0, 0, 0), i * dt);
  tracker.update(tracker.plan(i * dt), f.detections, f.estimate, i * dt);
  EXPECT_EQ(tracker.framesWithoutPad(), 0);
  EXPECT_TRUE(tracker.plan((i + 1) * dt).inRegion());
  // A loss: every frame is searched again for untracked_after_frames frames, then every third.
  for (int k = 1; k <= 5; ++k) {
    const SearchPlan p = tracker.plan((i + k) * dt);
    EXPECT_TRUE(p.searched()) << k;
    tracker.update(p, {}, PadEstimate{}, (i + k) * dt);
  }
  EXPECT_FALSE(tracker.plan((i + 6) * dt).searched());
  // reset() (unrelated images follow) searches the next frame, then waits as before a first find.
  tracker.reset();
  EXPECT_TRUE(tracker.plan((i + 6) * dt).searched());
  tracker.update(tracker.plan((i + 6) * dt), {}, PadEstimate{}, (i + 6) * dt);
  EXPECT_FALSE(tracker.plan((i + 7) * dt).searched());
  // untracked_search_every 1: every frame.
  c.untracked_search_every = 1;
  PadTracker every(pad, cam, c, 2.0);
  for (int k = 0; k < 20; ++k) {
    const SearchPlan p = every.plan(k * dt);
    EXPECT_TRUE(p.searched()) << k;
    every.update(p, {}, PadEstimate{}, k * dt);
  }
}

TEST(PadTracker, OldPredictionPeriodicSearchAndLossFallBackToTheWholeFrame) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  TrackingConfig c = tracked();
  c.full_search_every = 5;
  c.max_prediction_age_s = 0.2;
  PadTracker tracker(pad, cam, c, 2.0);
  const Eigen::Isometry3d cMp = lookDownPose(2.5, 0, 0, 0, 0, 0);
  const double dt = 1.0 / 30;
  std::vector<bool> full;
  for (int i = 0; i < 11; ++i) {
    const SearchPlan p = tracker.plan(i * dt);
    full.push_back(p.full_frame);
    if (i > 0 && p.full_frame) EXPECT_EQ(p.reason, SearchReason::kPeriodic) << i;
    const Frame f = frameAt(pad, cam, cMp, i * dt);
    tracker.update(p, f.detections, f.estimate, i * dt);
  }
  // Whole frames at 0, 5, 10: at least every full_search_every frames.
  EXPECT_EQ(full, (std::vector<bool>{true, false, false, false, false, true, false, false, false,
                                     false, true}));
  EXPECT_EQ(tracker.plan(10 * dt + 0.25).reason, SearchReason::kPredictionOld);
  EXPECT_EQ(tracker.plan(9 * dt).reason, SearchReason::kPredictionOld);  // older than the track
  // A frame without the pad: the track is lost.
  const SearchPlan p = tracker.plan(11 * dt);
  tracker.update(p, {}, PadEstimate{}, 11 * dt);
  EXPECT_FALSE(tracker.tracking());
  EXPECT_EQ(tracker.plan(12 * dt).reason, SearchReason::kNoTrack);
}

TEST(PadTracker, AMissedTagMakesTheNextFrameWhole) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  PadTracker tracker(pad, cam, tracked(), 2.0);
  const Eigen::Isometry3d cMp = lookDownPose(2.0, 0, 0, 0, 0, 0);
  const double dt = 1.0 / 30;
  Frame f = frameAt(pad, cam, cMp, 0.0);
  tracker.update(tracker.plan(0.0), f.detections, f.estimate, 0.0);
  const SearchPlan p1 = tracker.plan(dt);
  ASSERT_FALSE(p1.full_frame);
  Frame g = frameAt(pad, cam, cMp, dt);
  g.detections.erase(g.detections.begin());  // one tag not found in the region
  tracker.update(p1, g.detections, g.estimate, dt);
  const SearchPlan p2 = tracker.plan(2 * dt);
  EXPECT_TRUE(p2.full_frame);
  EXPECT_EQ(p2.reason, SearchReason::kTagMissed);
  // The whole frame does not find it either (it is hidden): the region comes back, without it.
  tracker.update(p2, g.detections, g.estimate, 2 * dt);
  const SearchPlan p3 = tracker.plan(3 * dt);
  EXPECT_FALSE(p3.full_frame);
  EXPECT_EQ(p3.expected.size(), 4u);
}

TEST(PadTracker, PadOutOfViewSearchesTheWholeFrame) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  PadTracker tracker(pad, cam, tracked(), 2.0);
  Frame f = frameAt(pad, cam, lookDownPose(2.0, 0, 0, 0, 0, 0), 0.0);
  f.estimate.cMp = lookDownPose(2.0, 5.0, 0, 0, 0, 0);  // an estimate far outside the view
  tracker.update(tracker.plan(0.0), f.detections, f.estimate, 0.0);
  EXPECT_EQ(tracker.plan(1.0 / 30).reason, SearchReason::kOutOfView);
  EXPECT_TRUE(tracker.plan(1.0 / 30).full_frame);
}

TEST(PadTracker, ValidateNamesTheKey) {
  auto field = [](TrackingConfig c) {
    try {
      c.validate();
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string();
  };
  TrackingConfig c;
  EXPECT_EQ(field(c), "");
  c.full_search_every = 0;
  EXPECT_EQ(field(c), "full_search_every");
  c = {};
  c.max_prediction_age_s = 0;
  EXPECT_EQ(field(c), "max_prediction_age_s");
  c = {};
  c.roi_margin_px = -1;
  EXPECT_EQ(field(c), "roi_margin_px");
  c = {};
  c.roi_margin_fraction = 11;
  EXPECT_EQ(field(c), "roi_margin_fraction");
  c = {};
  c.min_decimated_tag_px = 2;
  EXPECT_EQ(field(c), "min_decimated_tag_px");
  c = {};
  c.untracked_search_every = 0;
  EXPECT_EQ(field(c), "untracked_search_every");
  c.untracked_search_every = 31;
  EXPECT_EQ(field(c), "untracked_search_every");
  c = {};
  c.untracked_after_frames = 0;
  EXPECT_EQ(field(c), "untracked_after_frames");
  c = {};
  c.max_decimation = 0.5;
  EXPECT_EQ(field(c), "max_decimation");
  EXPECT_THROW(PadTracker(shippedPad(), shippedCamera(), c, 2.0), InputError);
}
