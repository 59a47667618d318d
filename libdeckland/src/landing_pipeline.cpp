#include "deckland/landing_pipeline.h"

#include <cmath>

#include "deckland/config/yaml_fields.h"
#include "deckland/estimation/pad_in_world.h"
#include "deckland/input_error.h"

namespace deckland {

Eigen::Isometry3d downwardCameraMount(const Eigen::Vector3d& position_b) {
  Eigen::Matrix3d bRc;
  bRc.col(0) = Eigen::Vector3d(0, -1, 0);  // image right: body right (-y)
  bRc.col(1) = Eigen::Vector3d(-1, 0, 0);  // image down: body backwards (-x)
  bRc.col(2) = Eigen::Vector3d(0, 0, -1);  // optical axis: body down (-z)
  Eigen::Isometry3d bMc = Eigen::Isometry3d::Identity();
  bMc.linear() = bRc;
  bMc.translation() = position_b;
  return bMc;
}

// --- perception.yaml -----------------------------------------------------------------------------

void PerceptionConfig::validate() const {
  detector.validate();
  estimator.validate();
  tracking.validate();
}

namespace {

PerceptionConfig readPerception(const YAML::Node& root, const std::string& file) {
  detail::FieldReader r(root, file, "");
  PerceptionConfig c;
  {
    detail::FieldReader d = r.map("detector");
    DetectorConfig& x = c.detector;
    x.decimation = d.number("decimation", x.decimation, "AprilTag quad_decimate, [1, 8]");
    x.threads = d.integer("threads", x.threads, "AprilTag worker threads, [1, 64]");
    x.quad_sigma = d.number("quad_sigma", x.quad_sigma, "Gaussian blur before quad detection, px");
    x.refine_edges = d.boolean("refine_edges", x.refine_edges, "AprilTag refine_edges");
    x.decode_sharpening =
        d.number("decode_sharpening", x.decode_sharpening, "AprilTag decode_sharpening");
    x.min_decision_margin = d.number("min_decision_margin", x.min_decision_margin,
                                     "smallest decision margin kept, grey levels");
    x.ambiguity_ratio =
        d.number("ambiguity_ratio", x.ambiguity_ratio,
                 "error ratio of the rival pose that settles a tag's ambiguity, >= 1");
    x.ambiguity_margin_px = d.number("ambiguity_margin_px", x.ambiguity_margin_px,
                                     "error margin of the rival pose, px");
    d.finish();
  }
  {
    detail::FieldReader e = r.map("estimator");
    PadEstimatorConfig& x = c.estimator;
    const std::string method = e.string("method", toString(x.method), "joint or area_weighted");
    if (method == "joint") {
      x.method = PadMethod::kJoint;
    } else if (method == "area_weighted") {
      x.method = PadMethod::kAreaWeighted;
    } else {
      e.fail("method", "expected joint or area_weighted, got '" + method + "'");
    }
    x.max_reprojection_error_px =
        e.number("max_reprojection_error_px", x.max_reprojection_error_px,
                 "largest RMS reprojection error of a reliable estimate, px");
    x.ambiguity_ratio = e.number("ambiguity_ratio", x.ambiguity_ratio, "rival error ratio, >= 1");
    x.ambiguity_margin_px =
        e.number("ambiguity_margin_px", x.ambiguity_margin_px, "rival margin, px");
    x.max_disagreement_rad = e.number("max_disagreement_rad", x.max_disagreement_rad,
                                      "largest disagreement of a tag with the mean, rad");
    x.prior_max_age_s = e.number("prior_max_age_s", x.prior_max_age_s,
                                 "oldest previous estimate used against the ambiguity, s");
    x.prior_max_angle_rad = e.number("prior_max_angle_rad", x.prior_max_angle_rad,
                                     "agreement with the previous estimate, rad");
    e.finish();
  }
  {
    detail::FieldReader t = r.map("tracking");
    TrackingConfig& x = c.tracking;
    x.enabled =
        t.boolean("enabled", x.enabled, "search the predicted region, not every frame whole");
    x.full_search_every =
        t.integer("full_search_every", x.full_search_every,
                  "a whole-frame search at least every this many frames, [1, 1000]");
    x.max_prediction_age_s = t.number("max_prediction_age_s", x.max_prediction_age_s,
                                      "oldest last estimate that predicts the region, s");
    x.roi_margin_px =
        t.number("roi_margin_px", x.roi_margin_px, "margin around the predicted tags, px");
    x.roi_margin_fraction = t.number("roi_margin_fraction", x.roi_margin_fraction,
                                     "margin as a fraction of the predicted box's larger side");
    x.min_decimated_tag_px = t.number("min_decimated_tag_px", x.min_decimated_tag_px,
                                      "smallest tag edge after decimation in a region, px");
    x.max_decimation =
        t.number("max_decimation", x.max_decimation, "largest decimation of a region, [1, 8]");
    x.untracked_search_every =
        t.integer("untracked_search_every", x.untracked_search_every,
                  "without the pad for a while, the whole frame every this many frames, [1, 30]");
    x.untracked_after_frames =
        t.integer("untracked_after_frames", x.untracked_after_frames,
                  "frames without the pad, each searched whole, before that, [1, 1000]");
    t.finish();
  }
  r.finish();
  try {
    c.validate();
  } catch (const InputError& err) {
    throw InputError(file, 0, err.field(), err.message());
  }
  return c;
}

}  // namespace

PerceptionConfig loadPerceptionConfig(const std::string& path) {
  return readPerception(detail::loadYamlFile(path), path);
}

PerceptionConfig parsePerceptionConfig(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
  return readPerception(root, name);
}

// --- the pipeline --------------------------------------------------------------------------------

void LandingPipelineConfig::validate() const {
  perception.validate();
  landing.validate();
  if (!isRigidTransform(bMc)) {
    throw InputError("", 0, "bMc", "expected a rigid transform (rotation with determinant 1)");
  }
  if (!(state_history_s > 0.0 && state_history_s <= 60.0)) {
    throw InputError("", 0, "state_history_s", "expected a duration in (0, 60] s");
  }
  if (!(vehicle_timeout_s > 0.0 && vehicle_timeout_s <= 10.0)) {
    throw InputError("", 0, "vehicle_timeout_s", "expected a duration in (0, 10] s");
  }
}

namespace {
const LandingPipelineConfig& validated(const LandingPipelineConfig& c) {
  c.validate();
  return c;
}
}  // namespace

namespace {
GuidanceChainConfig chainConfig(const LandingPipelineConfig& c) {
  GuidanceChainConfig g;
  g.landing = c.landing;
  g.state_history_s = c.state_history_s;
  g.vehicle_timeout_s = c.vehicle_timeout_s;
  return g;
}
}  // namespace

LandingPipeline::LandingPipeline(PadLayout layout, CameraModel camera, Mission mission,
                                 LandingPipelineConfig config)
    : config_(validated(config)),
      perception_(layout, camera, config_.perception.detector, config_.perception.estimator,
                  config_.perception.tracking),
      range_(config_.landing, config_.state_history_s),
      chain_(std::move(mission), chainConfig(config_)) {}

bool LandingPipeline::addVehicleState(const VehicleState& state) {
  // Both stages keep their own track of the same estimates, as the two ROS nodes do.
  range_.addVehicleState(state);
  return chain_.addVehicleState(state) == StateReject::kNone;
}

const PadEstimate& LandingPipeline::addImage(const GrayImageView& image, double capture_stamp_s) {
  last_ = perception_.process(image, capture_stamp_s);
  chain_.addPadEstimate(last_, config_.bMc);  // what pad_detector publishes, landing places
  return last_;
}

RangeReject LandingPipeline::addRange(double capture_stamp_s, double range_m) {
  const RangeReject reject = range_.addRange(capture_stamp_s, range_m);
  // What range_filter publishes at each reading, landing takes.
  chain_.addRelativeHeight(range_.estimateAt(capture_stamp_s));
  return reject;
}

bool LandingPipeline::addImu(double capture_stamp_s, const Eigen::Vector3d& specific_force_b) {
  return chain_.addImu(capture_stamp_s, specific_force_b);
}

bool LandingPipeline::addThrust(double stamp_s, double thrust_ratio) {
  return chain_.addThrust(stamp_s, thrust_ratio);
}

void LandingPipeline::setApproximatePad(const Eigen::Vector2d& xy_w) {
  chain_.setApproximatePad(xy_w);
}

std::optional<MissionOutput> LandingPipeline::step(double now_s) { return chain_.step(now_s); }

}  // namespace deckland
