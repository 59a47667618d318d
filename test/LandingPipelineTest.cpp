// The on-board chain in one object: perception config file, state history at capture times,
// the last valid observation, and no setpoint without a fresh vehicle state.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "deckland/input_error.h"
#include "deckland/landing_pipeline.h"
#include "deckland/perception/synthetic_view.h"

using deckland::LandingPipeline;
using deckland::LandingPipelineConfig;

namespace {

const std::string kConfig = DECKLAND_SOURCE_DIR "/config/";

deckland::VehicleState hover(double t, const Eigen::Vector3d& p) {
  deckland::VehicleState s;
  s.stamp_s = t;
  s.position_w = p;
  return s;
}

LandingPipeline makePipeline() {
  return LandingPipeline(deckland::loadPadLayout(kConfig + "pad.yaml"),
                         deckland::loadCameraModel(kConfig + "camera.yaml"),
                         deckland::parseMission("land 0 0\n"), LandingPipelineConfig{});
}

}  // namespace

TEST(PerceptionConfig, ShippedFileHoldsTheDefaults) {
  const deckland::PerceptionConfig file =
      deckland::loadPerceptionConfig(kConfig + "perception.yaml");
  const deckland::PerceptionConfig defaults;
  EXPECT_EQ(file.detector.decimation, defaults.detector.decimation);
  EXPECT_EQ(file.detector.threads, defaults.detector.threads);
  EXPECT_EQ(file.detector.min_decision_margin, defaults.detector.min_decision_margin);
  EXPECT_EQ(file.detector.decode_sharpening, defaults.detector.decode_sharpening);
  EXPECT_EQ(file.detector.ambiguity_ratio, defaults.detector.ambiguity_ratio);
  EXPECT_EQ(file.estimator.method, defaults.estimator.method);
  EXPECT_EQ(file.estimator.max_reprojection_error_px, defaults.estimator.max_reprojection_error_px);
  EXPECT_EQ(file.estimator.max_disagreement_rad, defaults.estimator.max_disagreement_rad);
  EXPECT_EQ(file.estimator.prior_max_age_s, defaults.estimator.prior_max_age_s);
}

TEST(PerceptionConfig, RefusesBadFiles) {
  auto refusal = [](const std::string& text) -> std::string {
    try {
      deckland::parsePerceptionConfig(text, "p.yaml");
    } catch (const deckland::InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_NE(refusal("estimator:\n  method: average\n").find("p.yaml:2: estimator.method"),
            std::string::npos);
  EXPECT_NE(refusal("detector:\n  decimate: 2\n").find("detector.decimate: unknown key"),
            std::string::npos);
  EXPECT_NE(refusal("detector:\n  threads: many\n").find("detector.threads"), std::string::npos);
  EXPECT_NE(refusal("detector:\n  decimation: 0\n").find("decimation"), std::string::npos);
  EXPECT_EQ(
      deckland::parsePerceptionConfig("estimator: {method: area_weighted}\n").estimator.method,
      deckland::PadMethod::kAreaWeighted);
}

TEST(LandingPipeline, DownwardCameraLooksDownWithTheImageTopForward) {
  const Eigen::Isometry3d bMc = deckland::downwardCameraMount(Eigen::Vector3d(0, 0, -0.06));
  EXPECT_NEAR((bMc.linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(0, 0, -1)).norm(), 0,
              1e-12);
  // image "up" (-y of the optical frame) is the body's forward (+x)
  EXPECT_NEAR((bMc.linear() * -Eigen::Vector3d::UnitY() - Eigen::Vector3d(1, 0, 0)).norm(), 0,
              1e-12);
  EXPECT_NEAR(bMc.linear().determinant(), 1.0, 1e-12);
}

TEST(LandingPipeline, StateAtInterpolatesTheHistory) {
  LandingPipeline p = makePipeline();
  EXPECT_FALSE(p.stateAt(1.0).has_value());
  ASSERT_TRUE(p.addVehicleState(hover(1.0, {0, 0, 1})));
  ASSERT_TRUE(p.addVehicleState(hover(2.0, {2, 0, 3})));
  EXPECT_FALSE(p.addVehicleState(hover(1.5, {9, 9, 9})));  // older than the last: ignored
  deckland::VehicleState nan = hover(3.0, {0, 0, 0});
  nan.position_w.x() = std::nan("");
  EXPECT_FALSE(p.addVehicleState(nan));
  EXPECT_NEAR((p.stateAt(1.25)->position_w - Eigen::Vector3d(0.5, 0, 1.5)).norm(), 0, 1e-12);
  EXPECT_NEAR((p.stateAt(0.0)->position_w - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-12);
}

TEST(LandingPipeline, NoSetpointWithoutAFreshVehicleState) {
  LandingPipeline p = makePipeline();
  EXPECT_FALSE(p.step(0.0).has_value());  // no state at all
  p.addVehicleState(hover(0.0, {0, 0, 0.12}));
  EXPECT_TRUE(p.step(0.1).has_value());
  EXPECT_FALSE(p.step(0.1 + LandingPipelineConfig{}.vehicle_timeout_s + 0.1).has_value());  // stale
}

TEST(LandingPipeline, AnOdometryWithoutItsTwistIsTold) {
  // The vehicle flies at 1.5 m/s and its estimates carry no velocity (exactly zero): once that has
  // moved over 0.25 m the pipeline tells it, and the positions it keeps are the estimates' own
  // (not smoothed with a zero velocity, which would lag them by up to speed x tau).
  LandingPipeline p = makePipeline();
  for (int k = 0; k <= 50; ++k) {
    const double t = 0.02 * k;
    ASSERT_TRUE(p.addVehicleState(hover(t, {1.5 * t, 0.0, 3.0})));
  }
  EXPECT_TRUE(p.vehicleVelocityMissing());
  EXPECT_NEAR(p.stateAt(1.0)->position_w.x(), 1.5, 1e-9);
  // Its twist arrives: no longer told.
  deckland::VehicleState s = hover(1.02, {1.53, 0.0, 3.0});
  s.velocity_w = Eigen::Vector3d(1.5, 0.0, 0.0);
  ASSERT_TRUE(p.addVehicleState(s));
  EXPECT_FALSE(p.vehicleVelocityMissing());
}

TEST(LandingPipeline, PutsThePadIntoTheWorldAtTheCaptureTimeAndKeepsTheLastValidObservation) {
  LandingPipeline p = makePipeline();
  const auto pad = deckland::loadPadLayout(kConfig + "pad.yaml");
  const auto cam = deckland::loadCameraModel(kConfig + "camera.yaml");
  const Eigen::Isometry3d wMp(Eigen::Translation3d(0.3, -0.2, 0.5));
  // The vehicle moves; the image was captured at t = 1.0 when it was at x = 0.
  p.addVehicleState(hover(0.5, {-0.5, 0, 3.0}));
  p.addVehicleState(hover(1.5, {0.5, 0, 3.0}));
  Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
  wMb.translation() = Eigen::Vector3d(0, 0, 3.0);
  const Eigen::Isometry3d cMp = (wMb * p.config().bMc).inverse() * wMp;
  const deckland::GrayImage img = deckland::renderPadView(pad, cam, cMp);
  ASSERT_TRUE(p.addImage(img.view(), 1.0).reliable);
  EXPECT_LT((p.lastObservation().position_w - wMp.translation()).norm(), 0.02);
  EXPECT_DOUBLE_EQ(p.lastObservation().stamp_s, 1.0);
  // A frame without the pad does not erase it: guidance judges the observation by its age.
  const deckland::GrayImage sea =
      deckland::renderPadView(pad, cam, deckland::lookDownPose(3.0, 30, 0, 0, 0, 0));
  EXPECT_FALSE(p.addImage(sea.view(), 1.2).found);
  EXPECT_FALSE(p.lastFrameEstimate().found);
  EXPECT_TRUE(p.lastObservation().valid);
  EXPECT_DOUBLE_EQ(p.lastObservation().stamp_s, 1.0);
}

TEST(LandingPipeline, RefusesABadMounting) {
  LandingPipelineConfig c;
  c.bMc.linear() *= 2.0;
  EXPECT_THROW(LandingPipeline(deckland::loadPadLayout(kConfig + "pad.yaml"),
                               deckland::loadCameraModel(kConfig + "camera.yaml"),
                               deckland::parseMission("land\n"), c),
               deckland::InputError);
}
