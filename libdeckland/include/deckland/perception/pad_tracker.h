#pragma once
/// \file
/// \brief Where to look for the pad in the next frame: the image region around the tags
/// predicted from the last estimate, and when to search the whole frame instead.
///
/// Once the pad is found, the next frame is searched only in the region where its tags are
/// predicted: every tag's corners projected with the last estimate `cMp`, shifted by the tags'
/// image velocity over the last two frames (a constant-velocity prediction in the image: the
/// perception interface gets images and stamps, not the vehicle's motion), bounded and widened by
/// `roi_margin_px` + `roi_margin_fraction` of the box's larger side. The region is searched at the
/// quad decimation the tags' apparent size allows: the largest integer d <= max_decimation with the
/// smallest predicted edge of the tags found in the last frame / d >= min_decimated_tag_px (full
/// resolution for small, far tags; the detector's decimation when no found tag is wholly in view).
/// A pad with tags of different sizes (a small centre tag for the last metre) would have the whole
/// region searched at the small tag's decimation: instead the smallest found tags may each be
/// searched on their own (SearchPlan::tag_searches), in their predicted box widened as the region
/// is, at the decimation their own size allows, and the region at the decimation of the others.
/// Of the splits (none, the smallest tag on its own, the two smallest, ...) the plan takes the one
/// with the fewest decimated pixels to search, each search counted 64 x 64 px more for its fixed
/// cost.
///
/// The whole frame is searched (at the detector's own decimation) when there is no track, when the
/// last estimate is older than max_prediction_age_s, at least every full_search_every frames (so a
/// wrong track cannot persist), after a frame that missed a tag detected in the frame before it
/// and predicted wholly in the image, and when no tag is predicted in the image. PadPerception also
/// searches the whole frame at once when the region gave no tag at all, so a lost track costs no
/// frame when the full search finds the pad.
///
/// Without a track: after the pad was lost, every frame is searched whole until
/// untracked_after_frames frames in a row found no pad (a short loss is searched for on every
/// frame); from then on only every untracked_search_every-th frame is, and the frames between are
/// not searched (kNotSearched). Before the pad is first found (since construction or reset()) the
/// wait is not kept: the first frame is searched, then every untracked_search_every-th. The climb
/// and the cruise towards the pad, and the vehicle standing on the deck, cost a third of a
/// whole-frame search a frame with 3, and the pad coming into view is found within 3 frames.
///
/// Pure logic: no image is read here (TagDetector::detectInRegion() does the search).

#include <Eigen/Geometry>

#include <map>
#include <vector>

#include "deckland/image.h"
#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/tag_detector.h"
#include "deckland/types.h"

namespace deckland {

/// Settings of the tracking (`tracking:` of config/perception.yaml).
struct TrackingConfig {
  bool enabled = true;  ///< false: every frame is searched whole
  /// At least every this many frames the whole frame is searched, frames, [1, 1000].
  int full_search_every = 15;
  /// A last estimate older than this predicts nothing: the whole frame is searched, s, (0, 10].
  double max_prediction_age_s = 0.2;
  /// The region is the predicted tags' bounding box widened on each side by roi_margin_px +
  /// roi_margin_fraction x its larger side, px [0, 10000] and [0, 10].
  double roi_margin_px = 16.0;
  double roi_margin_fraction = 0.15;
  /// A region is searched at the largest integer decimation d <= max_decimation for which the
  /// smallest predicted edge of the tags found in the last frame is at least
  /// min_decimated_tag_px x d, px [4, 1000] and [1, 8]. 16: coarser decimations of the 0.20 m
  /// tags from 2-4 m made the poses less accurate than the whole-frame search's (docs/perf.md).
  double min_decimated_tag_px = 16.0;
  double max_decimation = 8.0;
  /// Once the whole frame has found no pad in untracked_after_frames frames in a row since the
  /// pad was lost (at once before it is first found), it is
  /// searched only every untracked_search_every frames and the frames between are not searched
  /// (the pad coming into view is found within that many frames), frames [1, 30] and [1, 1000].
  int untracked_search_every = 3;
  int untracked_after_frames = 30;

  /// Throws InputError naming the field.
  void validate() const;
};

/// Why a frame is searched where it is.
enum class SearchReason {
  kTracked,         ///< the predicted region
  kDisabled,        ///< tracking off
  kNoTrack,         ///< no previous estimate
  kPredictionOld,   ///< the last estimate is older than max_prediction_age_s (or newer than now)
  kPeriodic,        ///< full_search_every frames since the last full search
  kTagMissed,       ///< the last frame missed a tag it should have seen
  kOutOfView,       ///< no tag is predicted in the image
  kRegionGaveNone,  ///< the region was searched and gave no tag (PadPerception searches again)
  kNotSearched,     ///< no pad for a while: this frame is not searched (untracked_search_every)
};
const char* toString(SearchReason r);

/// A small tag searched on its own, in its predicted box at the decimation its size allows.
struct TagSearch {
  int id = 0;
  ImageRegion region;
  double decimation = 1.0;
};

/// Where and how to search one frame.
struct SearchPlan {
  bool full_frame = true;  ///< the whole frame is searched (false: the region, or not searched)
  SearchReason reason = SearchReason::kNoTrack;
  ImageRegion region;         ///< the whole image when full_frame
  double decimation = 2.0;    ///< AprilTag quad_decimate for this frame
  std::vector<int> expected;  ///< ids that must be found in the region, or the track is doubtful
  /// With the region: its smallest tags searched on their own at a finer decimation than the
  /// region's (empty for a whole-frame search).
  std::vector<TagSearch> tag_searches;
  /// False when the frame is not searched at all (kNotSearched: no detection, no pad).
  bool searched() const { return reason != SearchReason::kNotSearched; }
  /// True when the frame is searched in the predicted region.
  bool inRegion() const { return !full_frame && searched(); }
};

/// \brief Predicts the pad's image region from the last estimate and decides when to search the
/// whole frame (see the file comment). One per camera stream; not thread-safe.
class PadTracker {
 public:
  /// `full_decimation`: the detector's decimation, used for whole-frame searches.
  PadTracker(PadLayout layout, CameraModel camera, TrackingConfig config, double full_decimation);

  /// Where to search the frame captured at `stamp_s`.
  SearchPlan plan(double stamp_s) const;
  /// What the search of that frame (made as `plan` says) gave.
  void update(const SearchPlan& plan, const std::vector<TagDetection>& detections,
              const PadEstimate& estimate, double stamp_s);
  /// Forget the track and the frames without a pad: the next frame is searched whole.
  void reset();

  bool tracking() const { return track_; }
  /// Frames in a row, searched or not, since the pad was last found (or since reset()).
  int framesWithoutPad() const { return frames_without_pad_; }
  /// The predicted image velocity of the tags, px/s (zero without two consecutive estimates).
  const Eigen::Vector2d& imageVelocityPxPerS() const { return velocity_px_s_; }
  const TrackingConfig& config() const { return config_; }

 private:
  PadLayout layout_;
  CameraModel camera_;
  TrackingConfig config_;
  double full_decimation_;
  bool track_ = false;
  bool missed_ = false;
  int frames_since_full_ = 0;
  int frames_without_pad_ = 0;      ///< frames since the pad was last found
  int frames_since_searched_ = 0;   ///< frames not searched since the last whole-frame search
  bool found_since_reset_ = false;  ///< the pad was found since construction or reset()
  double last_stamp_s_ = 0.0;
  Eigen::Isometry3d cMp_ = Eigen::Isometry3d::Identity();
  std::map<int, Eigen::Vector2d> centres_px_;  ///< of the tags detected in the last frame
  Eigen::Vector2d velocity_px_s_ = Eigen::Vector2d::Zero();

  void dropTrack();
};

}  // namespace deckland
