// Malformed inputs that the per-component tests do not cover (docs/robustness.md): repeated and
// non-scalar YAML keys, empty files, syntax errors, non-finite and oversized numbers, and the
// estimator fed detections no detector would give. Each refusal names the file, the line and the
// field.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "deckland/perception/camera_model.h"
#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland/input_error.h"
#include "deckland/landing_pipeline.h"
#include "deckland/perception/pad_estimator.h"
#include "deckland/perception/pad_layout.h"
#ifdef DECKLAND_TEST_SCENARIO
#include "deckland_sim/scenario.h"
#endif

using deckland::InputError;

namespace {

const std::string kSource = DECKLAND_SOURCE_DIR;

// The what() of the refusal, or "accepted".
std::string refusal(const std::function<void()>& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

std::string pad(const std::string& text) {
  return refusal([&] { deckland::parsePadLayout(text, "pad.yaml"); });
}
std::string camera(const std::string& text) {
  return refusal([&] { deckland::parseCameraModel(text, "cam.yaml"); });
}
std::string landing(const std::string& text) {
  return refusal([&] { deckland::parseLandingConfig(text, "landing.yaml"); });
}
std::string perception(const std::string& text) {
  return refusal([&] { deckland::parsePerceptionConfig(text, "perception.yaml"); });
}
#ifdef DECKLAND_TEST_SCENARIO
std::string scenario(const std::string& text) {
  const std::string config = kSource + "/config";
  return refusal([&] { deckland::sim::parseScenario(text, config, "s.yaml", config); });
}
#endif

const char* kTag = "tags:\n  - {id: 0, size: 0.2, position: [0, 0, 0]}\n";
const char* kCamera =
    "image_width: 640\nimage_height: 480\n"
    "camera_matrix: {rows: 3, cols: 3, data: [500, 0, 320, 0, 500, 240, 0, 0, 1]}\n";

}  // namespace

// yaml-cpp keeps both entries of a repeated key and node[key] reads the first: the second value
// was silently lost (found by this suite; FieldReader now refuses it).
TEST(BadInput, RepeatedKeyIsRefusedWithBothLines) {
  EXPECT_EQ(pad(std::string("family: tag36h11\nfamily: tag25h9\n") + kTag),
            "pad.yaml:2: family: duplicate key (first given on line 1); give each key once");
  EXPECT_EQ(pad("tags:\n  - {id: 0, size: 0.2, size: 0.3, position: [0, 0, 0]}\n")
                .rfind("pad.yaml:2: tags[0].size: duplicate key", 0),
            0u);
  EXPECT_EQ(camera(std::string(kCamera) + "image_width: 320\n")
                .rfind("cam.yaml:4: image_width: duplicate key (first given on line 1)", 0),
            0u);
  EXPECT_EQ(landing("landing:\n  cut_height_m: 0.1\n  cut_height_m: 0.2\n")
                .rfind("landing.yaml:3: landing.cut_height_m: duplicate key", 0),
            0u);
  EXPECT_EQ(perception("detector: {decimation: 2}\ndetector: {decimation: 1}\n")
                .rfind("perception.yaml:2: detector: duplicate key", 0),
            0u);
#ifdef DECKLAND_TEST_SCENARIO
  EXPECT_EQ(scenario("sea:\n  heave_peak_to_peak_m: 0.5\n  heave_peak_to_peak_m: 1.5\n")
                .rfind("s.yaml:3: sea.heave_peak_to_peak_m: duplicate key", 0),
            0u);
#endif
}

TEST(BadInput, NonScalarKeyIsRefused) {
  EXPECT_EQ(pad(std::string("? [a, b]\n: 1\n") + kTag).rfind("pad.yaml:1: expected a plain key", 0),
            0u);
  EXPECT_NE(
      landing("landing:\n  {a: 1}: 2\n").find("landing.yaml:2: landing: expected a plain key"),
      std::string::npos);
}

TEST(BadInput, EmptyAndNotAMappingFiles) {
  EXPECT_EQ(camera(""), "cam.yaml: the camera file is empty");
  EXPECT_EQ(camera("# only a comment\n"), "cam.yaml: the camera file is empty");
  EXPECT_NE(camera("- 640\n- 480\n").find("cam.yaml:1: expected a mapping"), std::string::npos);
  EXPECT_NE(pad("just text\n").find("pad.yaml:1: expected a mapping"), std::string::npos);
  // The configs whose keys all default: empty is the defaults, a list is refused.
  EXPECT_EQ(landing(""), "accepted");
  EXPECT_EQ(perception(""), "accepted");
  EXPECT_NE(landing("[1, 2]\n").find("landing.yaml:1: expected a mapping"), std::string::npos);
  EXPECT_NE(perception("42\n").find("perception.yaml:1: expected a mapping"), std::string::npos);
}

TEST(BadInput, SyntaxErrorsNameTheLine) {
  EXPECT_EQ(
      camera("image_width: 640\ncamera_matrix: {rows: 3\n").rfind("cam.yaml:3: not valid YAML", 0),
      0u);
  EXPECT_EQ(landing("landing:\n  cut_height_m: [0.1\n").rfind("landing.yaml:3: not valid YAML", 0),
            0u);
  EXPECT_EQ(perception("detector:\n\t- x\n").rfind("perception.yaml:2: not valid YAML", 0), 0u);
  EXPECT_EQ(pad("tags: {id: 0\n").rfind("pad.yaml:2: not valid YAML", 0), 0u);
}

TEST(BadInput, NonFiniteAndOversizedNumbersAreRefused) {
  EXPECT_NE(pad("tags:\n  - {id: 0, size: 0.2, position: [.inf, 0, 0]}\n")
                .find("pad.yaml:2: tags[0].position[0]: expected a finite number"),
            std::string::npos);
  EXPECT_NE(pad("tags:\n  - {id: 99999999999, size: 0.2, position: [0, 0, 0]}\n")
                .find("tags[0].id: integer out of range"),
            std::string::npos);
  EXPECT_NE(pad("tags:\n  - {id: 0, size: 1e400, position: [0, 0, 0]}\n").find("tags[0].size"),
            std::string::npos);
  EXPECT_NE(
      camera("image_width: 640\nimage_height: 480\n"
             "camera_matrix: {rows: 3, cols: 3, data: [.nan, 0, 320, 0, 500, 240, 0, 0, 1]}\n")
          .find("camera_matrix.data[0]: expected a finite number"),
      std::string::npos);
  EXPECT_NE(landing("vertical:\n  max_descent_mps: -.inf\n").find("vertical.max_descent_mps"),
            std::string::npos);
  EXPECT_NE(refusal([] {
              deckland::parseMission("takeoff 1e400\n", "m.mission");
            }).find("m.mission:1: expected a height in metres"),
            std::string::npos);
  EXPECT_NE(refusal([] {
              deckland::parseMission("cruise 1 2 inf 1\n", "m.mission");
            }).find("m.mission:1: expected a number in metres for Z"),
            std::string::npos);
#ifdef DECKLAND_TEST_SCENARIO
  EXPECT_NE(scenario("seed: -4\n").find("s.yaml:1: seed: expected a non-negative integer"),
            std::string::npos);
  EXPECT_NE(scenario("seed: 1.5\n").find("s.yaml:1: seed"), std::string::npos);
  EXPECT_NE(scenario("time_limit_s: .nan\n").find("time_limit_s: expected a finite number"),
            std::string::npos);
  EXPECT_NE(scenario("quad: {start: [0, 0]}\n").find("quad.start: expected 3 numbers"),
            std::string::npos);
  EXPECT_NE(scenario("faults: {occlusions_s: [[1, x]]}\n").find("faults.occlusions_s[0]"),
            std::string::npos);
  EXPECT_NE(scenario("render: maybe\n").find("s.yaml:1: render: expected true or false"),
            std::string::npos);
#endif
}

TEST(BadInput, MissingFilesAreNamed) {
  for (const auto& [what, load] : std::vector<std::pair<std::string, std::function<void()>>>{
           {"camera", [] { deckland::loadCameraModel("/nonexistent/cam.yaml"); }},
           {"landing", [] { deckland::loadLandingConfig("/nonexistent/cam.yaml"); }},
           {"perception", [] { deckland::loadPerceptionConfig("/nonexistent/cam.yaml"); }},
       }) {
    EXPECT_EQ(refusal(load).rfind("/nonexistent/cam.yaml", 0), 0u) << what;
  }
  // A directory is not a file either (it threw std::ios_base::failure, or read as empty: fixed).
  const std::string dir = kSource + "/config";
  const std::string is_dir = dir + ": is a directory, not a file";
  EXPECT_EQ(refusal([&] { deckland::loadPadLayout(dir); }), is_dir);
  EXPECT_EQ(refusal([&] { deckland::loadCameraModel(dir); }), is_dir);
  EXPECT_EQ(refusal([&] { deckland::loadLandingConfig(dir); }), is_dir);
  EXPECT_EQ(refusal([&] { deckland::loadMission(dir); }), is_dir);
#ifdef DECKLAND_TEST_SCENARIO
  EXPECT_EQ(refusal([&] { deckland::sim::loadScenario(dir, dir); }), is_dir);
#endif
}

// Detections no detector gives (a fuzzed corner set): nothing non-finite, behind the camera or
// unreliable-but-flagged-reliable reaches guidance.
TEST(BadInput, EstimatorNeverReturnsANonFiniteOrUnflaggedPose) {
  const auto layout = deckland::loadPadLayout(kSource + "/config/pad.yaml");
  const auto cam = deckland::loadCameraModel(kSource + "/config/camera.yaml");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const deckland::PadMethod method :
       {deckland::PadMethod::kJoint, deckland::PadMethod::kAreaWeighted}) {
    deckland::PadEstimatorConfig config;
    config.method = method;
    const deckland::PadEstimator estimator(layout, cam, config);
    deckland::TagDetection d;
    d.id = 0;
    d.size_m = 0.2;
    d.area_px2 = 400;
    d.cMt.translation() = Eigen::Vector3d(0, 0, 2);
    for (int c = 0; c < 4; ++c) {
      d.corners_px[c] = d.corners_ideal_px[c] =
          Eigen::Vector2d(300 + 20 * (c % 2), 200 + 20 * (c / 2));
    }
    // NaN corners, an infinite alternative pose, an infinite area, an id the layout lacks.
    auto nan_corners = d;
    nan_corners.corners_ideal_px[2] = Eigen::Vector2d(nan, 1);
    auto inf_alt = d;
    inf_alt.cMt_alt.translation() = Eigen::Vector3d(inf, 0, 1);
    auto inf_area = d;
    inf_area.area_px2 = inf;
    auto stranger = d;
    stranger.id = 77;
    std::vector<deckland::TagDetection> many(9, inf_alt);
    for (std::size_t i = 0; i < many.size(); ++i)
      many[i].id = layout.tags[i % layout.tags.size()].id;
    for (const auto& dets : std::vector<std::vector<deckland::TagDetection>>{
             {nan_corners}, {inf_alt}, {inf_area}, {stranger}, many, {d, nan_corners, inf_alt}}) {
      const deckland::PadEstimate e = estimator.estimate(dets, 1.0);
      EXPECT_TRUE(e.found || !e.reliable);
      if (e.found) {
        EXPECT_TRUE(e.cMp.matrix().allFinite());
        EXPECT_TRUE(e.covariance.allFinite());
        EXPECT_GT(e.cMp.translation().z(), 0.0);
      }
      if (e.reliable) {
        EXPECT_LE(e.reprojection_error_px, config.max_reprojection_error_px);
      }
    }
    EXPECT_FALSE(estimator.estimate({stranger}, 1.0).found);
  }
}

TEST(BadInput, TrackingKeysOfThePerceptionConfig) {
  EXPECT_EQ(perception("tracking:\n  enabled: false\n  full_search_every: 30\n"), "accepted");
  EXPECT_EQ(deckland::parsePerceptionConfig("tracking:\n  enabled: false\n").tracking.enabled,
            false);
  EXPECT_EQ(deckland::parsePerceptionConfig("tracking:\n  full_search_every: 7\n")
                .tracking.full_search_every,
            7);
  const std::string big = perception("tracking:\n  max_decimation: 9\n");
  EXPECT_NE(big.find("perception.yaml"), std::string::npos) << big;
  EXPECT_NE(big.find("max_decimation"), std::string::npos) << big;
  const std::string never = perception("tracking:\n  full_search_every: 0\n");
  EXPECT_NE(never.find("full_search_every"), std::string::npos) << never;
  EXPECT_EQ(deckland::parsePerceptionConfig(
                "tracking:\n  untracked_search_every: 2\n  untracked_after_frames: 9\n")
                .tracking.untracked_search_every,
            2);
  EXPECT_EQ(deckland::parsePerceptionConfig("tracking:\n  untracked_after_frames: 9\n")
                .tracking.untracked_after_frames,
            9);
  const std::string rare = perception("tracking:\n  untracked_search_every: 31\n");
  EXPECT_NE(rare.find("perception.yaml"), std::string::npos) << rare;
  EXPECT_NE(rare.find("untracked_search_every"), std::string::npos) << rare;
  const std::string unknown = perception("tracking:\n  roi_margin: 3\n");
  EXPECT_NE(unknown.find("roi_margin"), std::string::npos) << unknown;
  EXPECT_NE(unknown, "accepted");
}
