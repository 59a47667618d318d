#include "deckland/perception/pad_tracker.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "deckland/input_error.h"

namespace deckland {

void TrackingConfig::validate() const {
  auto bad = [](const std::string& field, const std::string& msg) {
    throw InputError("", 0, field, msg);
  };
  if (full_search_every < 1 || full_search_every > 1000)
    bad("full_search_every", "expected 1 .. 1000 frames");
  if (!(max_prediction_age_s > 0.0 && max_prediction_age_s <= 10.0))
    bad("max_prediction_age_s", "expected a duration in (0, 10] s");
  if (!(roi_margin_px >= 0.0 && roi_margin_px <= 10000.0))
    bad("roi_margin_px", "expected 0 .. 10000 pixels");
  if (!(roi_margin_fraction >= 0.0 && roi_margin_fraction <= 10.0))
    bad("roi_margin_fraction", "expected 0 .. 10");
  if (!(min_decimated_tag_px >= 4.0 && min_decimated_tag_px <= 1000.0))
    bad("min_decimated_tag_px", "expected 4 .. 1000 pixels");
  if (!(max_decimation >= 1.0 && max_decimation <= 8.0)) bad("max_decimation", "expected 1 .. 8");
  if (untracked_search_every < 1 || untracked_search_every > 30)
    bad("untracked_search_every", "expected 1 .. 30 frames");
  if (untracked_after_frames < 1 || untracked_after_frames > 1000)
    bad("untracked_after_frames", "expected 1 .. 1000 frames");
}

const char* toString(SearchReason r) {
  switch (r) {
    case SearchReason::kTracked:
      return "tracked";
    case SearchReason::kDisabled:
      return "disabled";
    case SearchReason::kNoTrack:
      return "no_track";
    case SearchReason::kPredictionOld:
      return "prediction_old";
    case SearchReason::kPeriodic:
      return "periodic";
    case SearchReason::kTagMissed:
      return "tag_missed";
    case SearchReason::kOutOfView:
      return "out_of_view";
    case SearchReason::kRegionGaveNone:
      return "region_gave_none";
    case SearchReason::kNotSearched:
      return "not_searched";
  }
  return "?";
}

PadTracker::PadTracker(PadLayout layout, CameraModel camera, TrackingConfig config,
                       double full_decimation)
    : layout_(std::move(layout)),
      camera_(std::move(camera)),
      config_(config),
      full_decimation_(full_decimation) {
  config_.validate();
}

void PadTracker::dropTrack() {
  track_ = false;
  missed_ = false;
  frames_since_full_ = 0;
  centres_px_.clear();
  velocity_px_s_.setZero();
}

void PadTracker::reset() {
  dropTrack();
  frames_without_pad_ = 0;
  frames_since_searched_ = 0;
  found_since_reset_ = false;
}

SearchPlan PadTracker::plan(double stamp_s) const {
  SearchPlan p;
  p.full_frame = true;
  p.region = {0, 0, camera_.width_px, camera_.height_px};
  p.decimation = full_decimation_;
  const double age_s = stamp_s - last_stamp_s_;
  if (!config_.enabled) {
    p.reason = SearchReason::kDisabled;
  } else if (!track_) {
    p.reason = SearchReason::kNoTrack;
    // No pad for a while, or not yet since the first frame: only every
    // untracked_search_every-th frame is searched.
    const bool waiting = frames_without_pad_ >= config_.untracked_after_frames ||
                         (!found_since_reset_ && frames_without_pad_ > 0);
    if (waiting && frames_since_searched_ + 1 < config_.untracked_search_every) {
      p.full_frame = false;
      p.reason = SearchReason::kNotSearched;
      p.region = {0, 0, 0, 0};
    }
  } else if (!(age_s >= 0.0 && age_s <= config_.max_prediction_age_s)) {
    p.reason = SearchReason::kPredictionOld;
  } else if (frames_since_full_ + 1 >= config_.full_search_every) {
    p.reason = SearchReason::kPeriodic;
  } else if (missed_) {
    p.reason = SearchReason::kTagMissed;
  } else {
    p.reason = SearchReason::kOutOfView;
  }
  if (p.reason != SearchReason::kOutOfView) return p;

  // Every tag's corners as predicted: projected with the last pose, moved by the image velocity.
  const Eigen::Vector2d shift = velocity_px_s_ * age_s;
  const double w = camera_.width_px, h = camera_.height_px;
  struct Predicted {
    int id;
    double x0, y0, x1, y1, edge_px;
  };
  std::vector<Predicted> seen;   // wholly or partly in the image
  std::vector<Predicted> found;  // of those: wholly in the image and found in the last frame
  for (const TagSpec& t : layout_.tags) {
    Eigen::Vector2d px[4];
    bool in_front = true;
    const auto corners = t.cornersInPad();
    for (int c = 0; c < 4 && in_front; ++c) {
      const Eigen::Vector3d pc = cMp_ * corners[c];
      in_front = pc.z() > 1e-3;
      if (in_front) px[c] = camera_.project(pc) + shift;
    }
    if (!in_front) continue;
    Predicted q{t.id, px[0].x(), px[0].y(), px[0].x(), px[0].y(), 1e300};
    for (int c = 0; c < 4; ++c) {
      q.x0 = std::min(q.x0, px[c].x());
      q.x1 = std::max(q.x1, px[c].x());
      q.y0 = std::min(q.y0, px[c].y());
      q.y1 = std::max(q.y1, px[c].y());
      q.edge_px = std::min(q.edge_px, (px[c] - px[(c + 1) % 4]).norm());
    }
    if (q.x1 < 0 || q.y1 < 0 || q.x0 > w - 1 || q.y0 > h - 1) continue;  // wholly outside
    seen.push_back(q);
    const bool whole = q.x0 >= 1 && q.y0 >= 1 && q.x1 <= w - 2 && q.y1 <= h - 2;
    // The decimation is set by the tags that were found: a tag too small to be found (the centre
    // tag from far) does not bring the whole region down to full resolution.
    if (whole && centres_px_.count(t.id)) found.push_back(q);
  }
  if (seen.empty()) return p;  // kOutOfView: search the whole frame

  const int max_d = static_cast<int>(std::floor(config_.max_decimation));
  auto decimationFor = [&](double edge_px) {
    return std::clamp(static_cast<int>(std::floor(edge_px / config_.min_decimated_tag_px)), 1,
                      max_d);
  };
  auto box = [&](double x0, double y0, double x1, double y1, int d) {
    const double margin =
        config_.roi_margin_px + config_.roi_margin_fraction * std::max(x1 - x0, y1 - y0);
    // The origin on a multiple of AprilTag's threshold tile (4 decimated pixels): inside the
    // region the decimated image and its tiles are those of the whole frame.
    const int align = 4 * d;
    int rx0 = std::max(0, static_cast<int>(std::floor(x0 - margin)));
    int ry0 = std::max(0, static_cast<int>(std::floor(y0 - margin)));
    rx0 -= rx0 % align;
    ry0 -= ry0 % align;
    const int rx1 = std::min(camera_.width_px, static_cast<int>(std::ceil(x1 + margin)) + 1);
    const int ry1 = std::min(camera_.height_px, static_cast<int>(std::ceil(y1 + margin)) + 1);
    return ImageRegion{rx0, ry0, rx1 - rx0, ry1 - ry0};
  };
  auto area = [](const ImageRegion& r) { return double(r.width) * double(r.height); };
  double x0 = w, y0 = h, x1 = -1, y1 = -1;
  for (const Predicted& q : seen) {
    x0 = std::min(x0, q.x0);
    y0 = std::min(y0, q.y0);
    x1 = std::max(x1, q.x1);
    y1 = std::max(y1, q.y1);
  }
  // The smallest found tags may be searched on their own, each in its box at the decimation its
  // size allows, so that the region is searched at the decimation of the larger ones: the split
  // with the fewest pixels to search (each search counted at kSearchOverheadPx2 more) is taken.
  std::sort(found.begin(), found.end(),
            [](const Predicted& a, const Predicted& b) { return a.edge_px < b.edge_px; });
  constexpr double kSearchOverheadPx2 = 64.0 * 64.0;
  const int whole_d = std::max(1, static_cast<int>(std::floor(full_decimation_)));
  std::size_t best_k = 0;
  double best_cost = 1e300;
  for (std::size_t k = 0; k < std::max<std::size_t>(found.size(), 1); ++k) {
    const int d = found.empty() ? whole_d : decimationFor(found[k].edge_px);
    const ImageRegion r = box(x0, y0, x1, y1, d);
    double cost = area(r) / (double(d) * d) + kSearchOverheadPx2;
    for (std::size_t i = 0; i < k; ++i) {
      const int di = decimationFor(found[i].edge_px);
      cost +=
          area(box(found[i].x0, found[i].y0, found[i].x1, found[i].y1, di)) / (double(di) * di) +
          kSearchOverheadPx2;
    }
    if (cost < best_cost) {
      best_cost = cost;
      best_k = k;
    }
  }
  const int d = found.empty() ? whole_d : decimationFor(found[best_k].edge_px);
  p.full_frame = false;
  p.reason = SearchReason::kTracked;
  p.region = box(x0, y0, x1, y1, d);
  p.decimation = d;
  for (std::size_t i = 0; i < best_k; ++i) {
    const int di = decimationFor(found[i].edge_px);
    p.tag_searches.push_back(
        {found[i].id, box(found[i].x0, found[i].y0, found[i].x1, found[i].y1, di), double(di)});
  }
  for (const Predicted& q : found) p.expected.push_back(q.id);
  std::sort(p.expected.begin(), p.expected.end());
  return p;
}

void PadTracker::update(const SearchPlan& plan, const std::vector<TagDetection>& detections,
                        const PadEstimate& estimate, double stamp_s) {
  frames_since_full_ = plan.full_frame ? 0 : frames_since_full_ + 1;
  frames_since_searched_ = plan.searched() ? 0 : frames_since_searched_ + 1;
  missed_ = false;
  if (!plan.full_frame) {
    for (int id : plan.expected) {
      const bool seen = std::any_of(detections.begin(), detections.end(),
                                    [id](const TagDetection& d) { return d.id == id; });
      missed_ = missed_ || !seen;
    }
  }
  if (!estimate.found || detections.empty()) {
    dropTrack();
    frames_without_pad_ = std::min(frames_without_pad_ + 1, 1000000);
    return;
  }
  frames_without_pad_ = 0;
  found_since_reset_ = true;
  std::map<int, Eigen::Vector2d> centres;
  for (const TagDetection& d : detections) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& k : d.corners_px) c += 0.25 * k;
    centres[d.id] = c;
  }
  // The image velocity from the tags seen in both frames, when the frames are close in time.
  const double dt = stamp_s - last_stamp_s_;
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  int common = 0;
  if (track_ && dt > 0.0 && dt <= config_.max_prediction_age_s) {
    for (const auto& [id, c] : centres) {
      const auto it = centres_px_.find(id);
      if (it == centres_px_.end()) continue;
      v += (c - it->second) / dt;
      ++common;
    }
  }
  velocity_px_s_ = common > 0 ? Eigen::Vector2d(v / common) : Eigen::Vector2d::Zero();
  centres_px_ = std::move(centres);
  cMp_ = estimate.cMp;
  last_stamp_s_ = stamp_s;
  track_ = true;
}

}  // namespace deckland
