#include "deckland/perception/pad_estimator.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "deckland/input_error.h"
#include "perception/planar_pose.h"

namespace deckland {

void PadEstimatorConfig::validate() const {
  auto bad = [](const std::string& field, const std::string& msg) {
    throw InputError("", 0, field, msg);
  };
  if (!(max_reprojection_error_px > 0.0)) bad("max_reprojection_error_px", "expected > 0 pixels");
  if (!(ambiguity_ratio >= 1.0 && ambiguity_ratio <= 100.0))
    bad("ambiguity_ratio", "expected 1 .. 100");
  if (!(ambiguity_margin_px >= 0.0)) bad("ambiguity_margin_px", "expected >= 0 pixels");
  if (!(max_disagreement_rad > 0.0 && max_disagreement_rad <= M_PI))
    bad("max_disagreement_rad", "expected 0 .. pi");
  if (!(prior_max_age_s >= 0.0)) bad("prior_max_age_s", "expected >= 0 s");
  if (!(prior_max_angle_rad > 0.0 && prior_max_angle_rad <= M_PI))
    bad("prior_max_angle_rad", "expected 0 .. pi");
}

Eigen::Quaterniond weightedQuaternionMean(const std::vector<Eigen::Quaterniond>& q,
                                          const std::vector<double>& weights) {
  if (q.empty() || q.size() != weights.size())
    throw std::invalid_argument("weightedQuaternionMean: empty or mismatched inputs");
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const Eigen::Vector4d v = q[i].normalized().coeffs();  // (x, y, z, w)
    M += weights[i] * v * v.transpose();
    total += weights[i];
  }
  if (!(total > 0.0)) throw std::invalid_argument("weightedQuaternionMean: total weight <= 0");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(M);
  Eigen::Vector4d v = eig.eigenvectors().col(3);  // eigenvalues ascending
  if (v(3) < 0) v = -v;
  Eigen::Quaterniond out(v(3), v(0), v(1), v(2));
  return out.normalized();
}

Eigen::Isometry3d areaWeightedPadPose(const std::vector<Eigen::Isometry3d>& cMt,
                                      const std::vector<Eigen::Isometry3d>& tMp,
                                      const std::vector<double>& area_px2) {
  if (cMt.empty() || cMt.size() != tMp.size() || cMt.size() != area_px2.size())
    throw std::invalid_argument("areaWeightedPadPose: empty or mismatched inputs");
  std::vector<Eigen::Quaterniond> q;
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (std::size_t i = 0; i < cMt.size(); ++i) {
    const Eigen::Isometry3d cMp_i = cMt[i] * tMp[i];  // eq. (1)
    t += area_px2[i] * cMp_i.translation();
    total += area_px2[i];
    q.emplace_back(cMp_i.linear());
  }
  if (!(total > 0.0)) throw std::invalid_argument("areaWeightedPadPose: total area <= 0");
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.translation() = t / total;
  out.linear() = weightedQuaternionMean(q, area_px2).toRotationMatrix();
  return out;
}

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// The corners of the used tags, in the pad frame, with their undistorted images.
std::vector<detail::Correspondence> padCorrespondences(
    const PadLayout& layout, const std::vector<const TagDetection*>& dets) {
  std::vector<detail::Correspondence> pts;
  for (const TagDetection* d : dets) {
    const TagSpec* spec = layout.find(d->id);
    if (!spec) continue;
    const auto corners = spec->cornersInPad();
    for (int c = 0; c < 4; ++c) pts.push_back({corners[c], d->corners_ideal_px[c]});
  }
  return pts;
}

std::vector<int> idsOf(const std::vector<const TagDetection*>& dets) {
  std::vector<int> ids;
  for (const TagDetection* d : dets) ids.push_back(d->id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace

PadEstimator::PadEstimator(PadLayout layout, CameraModel camera, PadEstimatorConfig config)
    : layout_(std::move(layout)), camera_(std::move(camera)), config_(config) {
  layout_.validate();
  camera_.validate();
  config_.validate();
}

PadEstimate PadEstimator::estimate(const std::vector<TagDetection>& detections, double stamp_s,
                                   const PadEstimate* previous) const {
  const PadEstimate* prior = nullptr;
  if (previous && previous->found && previous->reliable && stamp_s >= previous->stamp_s &&
      stamp_s - previous->stamp_s <= config_.prior_max_age_s) {
    prior = previous;
  }
  std::vector<TagDetection> usable;
  for (const TagDetection& d : detections) {
    if (layout_.find(d.id) && d.area_px2 > 0.0 && d.cMt.matrix().allFinite()) usable.push_back(d);
  }
  PadEstimate out;
  if (!usable.empty()) {
    out = config_.method == PadMethod::kAreaWeighted ? areaWeighted(usable, prior)
                                                     : joint(usable, prior);
  }
  out.method = config_.method;
  out.stamp_s = stamp_s;
  if (out.found && !(out.cMp.matrix().allFinite() && out.covariance.allFinite() &&
                     out.cMp.translation().z() > 0.0)) {
    out.found = false;
    out.reliable = false;
  }
  return out;
}

PadEstimate PadEstimator::areaWeighted(const std::vector<TagDetection>& dets,
                                       const PadEstimate* prior) const {
  const detail::Intrinsics k{camera_.fx, camera_.fy, camera_.cx, camera_.cy};
  struct Cand {
    const TagDetection* det;
    Eigen::Isometry3d tMp, a, b;
  };
  std::vector<Cand> cands;
  for (const TagDetection& d : dets) {
    const Eigen::Isometry3d tMp = layout_.find(d.id)->pMt().inverse();
    cands.push_back({&d, tMp, d.cMt * tMp, d.cMt_alt * tMp});  // eq. (1)
  }
  // The reference orientation that settles each ambiguous tag: the tags' common plane (the joint
  // fit of all corners) when it is itself settled, else a recent previous estimate. Without either
  // the estimate is not reliable (the unambiguous tags' mean, or the largest tag, stands in).
  bool anchored = true;
  Eigen::Matrix3d ref;
  const JointResult common = jointSolve(dets, prior);
  if (common.ok && common.settled && common.rms_px <= config_.max_reprojection_error_px) {
    ref = common.cMp.linear();
  } else if (prior) {
    ref = prior->cMp.linear();
  } else {
    anchored = false;
    std::vector<Eigen::Quaterniond> q;
    std::vector<double> w;
    for (const Cand& c : cands) {
      if (!c.det->ambiguous) {
        q.emplace_back(c.a.linear());
        w.push_back(c.det->area_px2);
      }
    }
    if (!q.empty()) {
      ref = weightedQuaternionMean(q, w).toRotationMatrix();
    } else {
      const auto largest = std::max_element(
          cands.begin(), cands.end(),
          [](const Cand& x, const Cand& y) { return x.det->area_px2 < y.det->area_px2; });
      ref = largest->a.linear();
    }
  }
  std::vector<const TagDetection*> used;
  std::vector<Eigen::Isometry3d> cMt, tMp;
  std::vector<double> area;
  std::vector<Eigen::Isometry3d> pad_poses;
  for (const Cand& c : cands) {
    const Eigen::Isometry3d* pick = &c.a;
    const Eigen::Isometry3d* pick_t = &c.det->cMt;
    if (c.det->ambiguous &&
        detail::rotationAngle(c.b.linear(), ref) < detail::rotationAngle(c.a.linear(), ref)) {
      pick = &c.b;
      pick_t = &c.det->cMt_alt;
    }
    if (detail::rotationAngle(pick->linear(), ref) > config_.max_disagreement_rad) continue;
    used.push_back(c.det);
    cMt.push_back(*pick_t);
    tMp.push_back(c.tMp);
    area.push_back(c.det->area_px2);
    pad_poses.push_back(*pick);
  }
  if (used.empty()) {  // nothing agrees with the reference: fall back on every tag's best fit
    anchored = false;
    for (const Cand& c : cands) {
      used.push_back(c.det);
      cMt.push_back(c.det->cMt);
      tMp.push_back(c.tMp);
      area.push_back(c.det->area_px2);
      pad_poses.push_back(c.a);
    }
  }
  PadEstimate out;
  out.found = true;
  out.cMp = areaWeightedPadPose(cMt, tMp, area);
  double total = 0.0, worst_angle = 0.0;
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t i = 0; i < used.size(); ++i) {
    // Covariance of a weighted mean of independent estimates: sum w_i^2 C_i / (sum w_i)^2, with
    // C_i carried from the tag's pose to the pad's: dt_p = dt_t - [R_t t_tp]x dtheta.
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Identity();
    A.block<3, 3>(0, 3) = -skew(cMt[i].linear() * tMp[i].translation());
    cov += area[i] * area[i] * (A * used[i]->covariance * A.transpose());
    total += area[i];
    worst_angle =
        std::max(worst_angle, detail::rotationAngle(pad_poses[i].linear(), out.cMp.linear()));
  }
  out.covariance = cov / (total * total);
  const auto pts = padCorrespondences(layout_, used);
  out.reprojection_error_px = detail::reprojectionRms(pts, k, out.cMp);
  out.tags_used = idsOf(used);
  out.reliable = anchored && worst_angle <= config_.max_disagreement_rad &&
                 out.reprojection_error_px <= config_.max_reprojection_error_px;
  return out;
}

PadEstimator::JointResult PadEstimator::jointSolve(const std::vector<TagDetection>& dets,
                                                   const PadEstimate* prior) const {
  const detail::Intrinsics k{camera_.fx, camera_.fy, camera_.cx, camera_.cy};
  std::vector<const TagDetection*> used;
  for (const TagDetection& d : dets) used.push_back(&d);
  const auto pts = padCorrespondences(layout_, used);
  // Starting points: both solutions of every tag through eq. (1), and the previous estimate.
  std::vector<Eigen::Isometry3d> starts;
  for (const TagDetection* d : used) {
    const Eigen::Isometry3d tMp = layout_.find(d->id)->pMt().inverse();
    starts.push_back(d->cMt * tMp);
    starts.push_back(d->cMt_alt * tMp);
  }
  if (prior) starts.push_back(prior->cMp);
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    // A start with a non-finite pose (e.g. a detection's cMt_alt) has a NaN cost: rank it last,
    // since std::sort on NaN keys is undefined behaviour.
    const double rms = detail::reprojectionRms(pts, k, starts[i]);
    ranked.emplace_back(std::isnan(rms) ? std::numeric_limits<double>::infinity() : rms, i);
  }
  std::sort(ranked.begin(), ranked.end());

  detail::PoseFit best = detail::refinePose(pts, k, starts[ranked.front().second]);
  JointResult res;
  if (!best.ok) return res;
  // Rival: the best start of a clearly different orientation and the mirrored (or tilted)
  // solution of the pad plane, refined.
  constexpr double kDistinctRad = 2.0 * M_PI / 180.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : pts) centre += p.object;
  centre /= static_cast<double>(pts.size());
  // Also the best start of a clearly different orientation (a tag's other solution).
  std::vector<Eigen::Isometry3d> extra;
  for (const auto& [err, i] : ranked) {
    if (detail::rotationAngle(starts[i].linear(), best.cMo.linear()) > 5.0 * kDistinctRad) {
      extra.push_back(starts[i]);
      break;
    }
  }
  std::optional<detail::PoseFit> rival;
  {
    detail::PoseFit f = detail::rivalPose(pts, k, best, centre, kDistinctRad, extra);
    if (f.ok) rival = f;
  }
  if (rival && rival->rms_px < best.rms_px) std::swap(*rival, best);
  bool settled = true;
  if (rival && !(rival->rms_px > config_.ambiguity_ratio * best.rms_px &&
                 rival->rms_px > best.rms_px + config_.ambiguity_margin_px)) {
    settled = false;
    if (prior) {
      const double a_best = detail::rotationAngle(best.cMo.linear(), prior->cMp.linear());
      const double a_rival = detail::rotationAngle(rival->cMo.linear(), prior->cMp.linear());
      if (a_best <= config_.prior_max_angle_rad && a_rival > config_.prior_max_angle_rad) {
        settled = true;
      } else if (a_rival <= config_.prior_max_angle_rad && a_best > config_.prior_max_angle_rad) {
        best = *rival;
        settled = true;
      }
    }
  }
  res.ok = true;
  res.settled = settled;
  res.cMp = best.cMo;
  res.covariance = best.covariance;
  res.rms_px = best.rms_px;
  return res;
}

PadEstimate PadEstimator::joint(const std::vector<TagDetection>& dets,
                                const PadEstimate* prior) const {
  PadEstimate out;
  const JointResult res = jointSolve(dets, prior);
  if (!res.ok) return out;
  std::vector<const TagDetection*> used;
  for (const TagDetection& d : dets) used.push_back(&d);
  out.found = true;
  out.cMp = res.cMp;
  out.covariance = res.covariance;
  out.reprojection_error_px = res.rms_px;
  out.tags_used = idsOf(used);
  out.reliable = res.settled && res.rms_px <= config_.max_reprojection_error_px;
  return out;
}

PadPerception::PadPerception(const PadLayout& layout, const CameraModel& camera,
                             DetectorConfig detector, PadEstimatorConfig estimator,
                             TrackingConfig tracking)
    : detector_(layout, camera, detector),
      estimator_(layout, camera, estimator),
      tracker_(layout, camera, tracking, detector.decimation) {}

PadEstimate PadPerception::process(const GrayImageView& image, double stamp_s) {
  plan_ = tracker_.plan(stamp_s);
  // Not searched (no pad for a while, TrackingConfig::untracked_search_every): the empty region
  // still checks the image and gives no detection.
  searches_ = plan_.searched() ? 1 : 0;
  detections_ = detector_.detectInRegion(image, plan_.region, plan_.decimation);
  for (const TagSearch& t : plan_.tag_searches) {
    // A small tag in its own box: its detection there stands over one the coarser region gave.
    for (TagDetection& d : detector_.detectInRegion(image, t.region, t.decimation)) {
      auto same = std::find_if(detections_.begin(), detections_.end(),
                               [&](const TagDetection& o) { return o.id == d.id; });
      if (same == detections_.end())
        detections_.push_back(std::move(d));
      else if (d.id == t.id)
        *same = std::move(d);
    }
    ++searches_;
  }
  std::sort(detections_.begin(), detections_.end(),
            [](const TagDetection& a, const TagDetection& b) { return a.id < b.id; });
  if (plan_.inRegion() && detections_.empty()) {
    // The region gave nothing: the pad moved more than predicted, or is gone. Search it all now.
    plan_ = SearchPlan{};
    plan_.reason = SearchReason::kRegionGaveNone;
    plan_.region = {0, 0, image.width, image.height};
    plan_.decimation = detector_.config().decimation;
    detections_ = detector_.detectInRegion(image, plan_.region, plan_.decimation);
    searches_ = 2;
  }
  PadEstimate est = estimator_.estimate(detections_, stamp_s, previous_ ? &*previous_ : nullptr);
  if (est.found && est.reliable) previous_ = est;
  tracker_.update(plan_, detections_, est, stamp_s);
  return est;
}

}  // namespace deckland
