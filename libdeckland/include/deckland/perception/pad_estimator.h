#pragma once
/// \file
/// \brief The pad-centre estimate from the detected tags: the paper's area-weighted average or one
/// joint pose from every corner, behind one interface (PadMethod), with the planar ambiguity
/// handled.
///
/// Area-weighted (the paper's, PadMethod::kAreaWeighted): every tag's pose gives one pad pose by
/// eq. (1), `cMp_i = cMt_i * tMp_i` with `tMp_i = pMt_i^-1` fixed by the layout; positions are
/// averaged with the tags' image areas as weights, orientations by the weighted quaternion mean
/// (the eigenvector of largest eigenvalue of sum_i w_i q_i q_i^T, which needs no sign alignment;
/// the result is returned with w >= 0).
///
/// Joint (PadMethod::kJoint): one pose of the pad frame from the corners of all visible tags at
/// once (4 per tag), started from the best of the per-tag candidates (both ambiguity solutions of
/// every tag, composed by eq. (1), and the previous estimate) and refined by Gauss-Newton on the
/// reprojection error (the cost of ViSP's VIRTUAL_VS); covariance sigma^2 (J^T J)^-1 from the
/// residuals.
///
/// Planar ambiguity: a tag (or a pad) seen nearly head-on has two poses that fit its corners almost
/// equally well, one of them tilted the wrong way ("flipped"). An estimate is `reliable` only when
/// the chosen solution is established: for the joint method, its rival (the mirrored solution,
/// refined) fits clearly worse, or only the chosen one agrees with a recent previous estimate; for
/// the area-weighted method, the tags' common plane (the joint fit, itself settled) or a recent
/// previous estimate fixes which solution each ambiguous tag takes, and no used tag disagrees with
/// the mean by more than max_disagreement_rad. Besides, the RMS reprojection error must stay under
/// max_reprojection_error_px. A found but unreliable estimate still carries its best pose; guidance
/// must not act on it.

#include <Eigen/Geometry>

#include <optional>
#include <vector>

#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/pad_tracker.h"
#include "deckland/perception/tag_detector.h"
#include "deckland/types.h"

namespace deckland {

/// Settings of the pad-centre estimate.
struct PadEstimatorConfig {
  PadMethod method = PadMethod::kJoint;
  /// An estimate whose RMS reprojection error (over the used corners) exceeds this is not reliable.
  double max_reprojection_error_px = 2.0;
  /// Joint: the rival solution must fit worse than ambiguity_ratio x and ambiguity_margin_px + the
  /// chosen solution's RMS error for the choice to stand on the image alone.
  double ambiguity_ratio = 2.0;
  double ambiguity_margin_px = 0.3;
  /// Area-weighted: a tag whose pad orientation is further than this from the reference (the
  /// unambiguous tags' mean or the previous estimate) is dropped; after fusion, any used tag this
  /// far from the mean makes the estimate unreliable. rad (default 10 deg).
  double max_disagreement_rad = 0.1745;
  /// The previous estimate helps only when it is reliable, at most this old, s ...
  double prior_max_age_s = 0.5;
  /// ... and a solution agrees with it when within this rotation angle, rad (default 10 deg).
  double prior_max_angle_rad = 0.1745;

  /// Positive thresholds, ratio >= 1. Throws InputError naming the field.
  void validate() const;
};

/// \brief Turns a frame's tag detections into one PadEstimate (stateless; the caller passes the
/// previous estimate when it has one).
class PadEstimator {
 public:
  /// Validates the layout, the camera and the config (InputError).
  PadEstimator(PadLayout layout, CameraModel camera, PadEstimatorConfig config = {});

  /// \brief The pad in the camera frame from `detections` (of this layout, as TagDetector gives
  /// them) of an image captured at `stamp_s`.
  ///
  /// `previous`, when given, reliable and at most prior_max_age_s older, resolves the planar
  /// ambiguity. No detection: found = false.
  PadEstimate estimate(const std::vector<TagDetection>& detections, double stamp_s,
                       const PadEstimate* previous = nullptr) const;

  const PadEstimatorConfig& config() const { return config_; }
  const PadLayout& layout() const { return layout_; }

 private:
  PadEstimate areaWeighted(const std::vector<TagDetection>& detections,
                           const PadEstimate* prior) const;
  PadEstimate joint(const std::vector<TagDetection>& detections, const PadEstimate* prior) const;
  struct JointResult {
    bool ok = false;
    bool settled = false;  // the rival solution fits clearly worse, or the prior decided
    Eigen::Isometry3d cMp = Eigen::Isometry3d::Identity();
    Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
    double rms_px = 0.0;
  };
  JointResult jointSolve(const std::vector<TagDetection>& detections,
                         const PadEstimate* prior) const;

  PadLayout layout_;
  CameraModel camera_;
  PadEstimatorConfig config_;
};

/// \brief The paper's eq. (1) and its area-weighted average, on given per-tag poses.
///
/// `cMt[i]`, `tMp[i]` and `area_px2[i]` belong to the same tag. Returns cMp with
/// t = sum(w_i t_i) / sum(w_i) and R from the weighted quaternion mean of the R_i, where
/// cMp_i = cMt[i] * tMp[i]. Throws std::invalid_argument on empty or mismatched inputs or
/// non-positive total weight.
Eigen::Isometry3d areaWeightedPadPose(const std::vector<Eigen::Isometry3d>& cMt,
                                      const std::vector<Eigen::Isometry3d>& tMp,
                                      const std::vector<double>& area_px2);

/// \brief Weighted mean of unit quaternions: the eigenvector of largest eigenvalue of
/// sum_i w_i q_i q_i^T (q and -q count alike), returned with w >= 0.
/// Throws std::invalid_argument on empty or mismatched inputs or non-positive total weight.
Eigen::Quaterniond weightedQuaternionMean(const std::vector<Eigen::Quaterniond>& q,
                                          const std::vector<double>& weights);

/// \brief Detection and estimate of a stream of images, keeping the previous estimate for the
/// planar ambiguity: what a node or the simulator runs for each camera frame.
///
/// With tracking enabled (TrackingConfig, pad_tracker.h), a frame is searched in the region where
/// the pad is predicted and the whole frame when PadTracker says so; when the region gives no tag,
/// the whole frame is searched again at once. After a while without the pad only every
/// untracked_search_every-th frame is searched: the others give a not-found estimate.
class PadPerception {
 public:
  PadPerception(const PadLayout& layout, const CameraModel& camera, DetectorConfig detector = {},
                PadEstimatorConfig estimator = {}, TrackingConfig tracking = untracked());

  /// Detect and estimate; the estimate is remembered for the next frame. InputError on a bad image.
  PadEstimate process(const GrayImageView& image, double stamp_s);
  /// The detections of the last process() call.
  const std::vector<TagDetection>& lastDetections() const { return detections_; }
  /// How the last frame was searched (after the whole-frame search again, if it was needed).
  const SearchPlan& lastPlan() const { return plan_; }
  /// Detector runs of the last process() call: 0 when the frame was not searched
  /// (SearchReason::kNotSearched); otherwise 1, plus one for each of the region's small tags
  /// searched on their own (SearchPlan::tag_searches), plus one when the region gave no tag and
  /// the whole frame was searched again (SearchReason::kRegionGaveNone).
  int lastSearches() const { return searches_; }
  /// Forget the previous estimate and the track (e.g. for unrelated still images).
  void reset() {
    previous_.reset();
    tracker_.reset();
  }

  TagDetector& detector() { return detector_; }
  const PadEstimator& estimator() const { return estimator_; }
  const PadTracker& tracker() const { return tracker_; }

  /// A TrackingConfig with tracking off (every frame searched whole).
  static TrackingConfig untracked() {
    TrackingConfig t;
    t.enabled = false;
    return t;
  }

 private:
  TagDetector detector_;
  PadEstimator estimator_;
  PadTracker tracker_;
  std::vector<TagDetection> detections_;
  std::optional<PadEstimate> previous_;
  SearchPlan plan_;
  int searches_ = 0;
};

}  // namespace deckland
