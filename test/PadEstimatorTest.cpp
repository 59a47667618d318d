// Pad-centre estimate: the paper's formula, the quaternion mean, both methods on rendered views,
// the planar ambiguity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "PerceptionTestUtil.h"
#include "deckland/input_error.h"
#include "deckland/perception/pad_estimator.h"
#include "deckland/perception/tag_detector.h"

using namespace deckland;
using namespace deckland_test;

namespace {

Eigen::Isometry3d pose(double x, double y, double z, double angle = 0.0,
                       const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  m.translation() = Eigen::Vector3d(x, y, z);
  return m;
}

// A detection made by hand from a known tag pose (what TagDetector would report, noiseless).
TagDetection handDetection(const PadLayout& pad, const CameraModel& cam, int id,
                           const Eigen::Isometry3d& cMt, double area, bool ambiguous = false,
                           const Eigen::Isometry3d& cMt_alt = Eigen::Isometry3d::Identity()) {
  TagDetection d;
  d.id = id;
  d.size_m = pad.find(id)->size_m;
  d.cMt = cMt;
  d.cMt_alt = ambiguous ? cMt_alt : cMt;
  d.ambiguous = ambiguous;
  d.area_px2 = area;
  d.covariance = 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
  const double s = d.size_m;
  const Eigen::Vector3d obj[4] = {
      {-s / 2, -s / 2, 0}, {s / 2, -s / 2, 0}, {s / 2, s / 2, 0}, {-s / 2, s / 2, 0}};
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d p = cMt * obj[c];
    d.corners_ideal_px[c] =
        Eigen::Vector2d(cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy);
    d.corners_px[c] = cam.project(p);
  }
  return d;
}

PadEstimator estimatorFor(PadMethod m) {
  PadEstimatorConfig cfg;
  cfg.method = m;
  return PadEstimator(shippedPad(), shippedCamera(), cfg);
}

}  // namespace

TEST(QuaternionMean, EqualWeightsOfOppositeTurnsGiveTheMiddle) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond m = weightedQuaternionMean({a, b}, {1.0, 1.0});
  EXPECT_NEAR(m.angularDistance(Eigen::Quaterniond::Identity()), 0.0, 1e-12);
  EXPECT_GE(m.w(), 0.0);
}

TEST(QuaternionMean, SignOfAnInputDoesNotMatter) {
  const Eigen::Quaterniond a(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(0.5, Eigen::Vector3d(-1, 0, 2).normalized()));
  const Eigen::Quaterniond minus_b(-b.w(), -b.x(), -b.y(), -b.z());
  const Eigen::Quaterniond m1 = weightedQuaternionMean({a, b}, {2.0, 1.0});
  const Eigen::Quaterniond m2 = weightedQuaternionMean({a, minus_b}, {2.0, 1.0});
  EXPECT_NEAR(m1.angularDistance(m2), 0.0, 1e-12);
  // An element-wise mean of a and -b would be nowhere near either.
  EXPECT_LT(m1.angularDistance(a), a.angularDistance(b));
}

TEST(QuaternionMean, HandComputedWeightedCase) {
  // q1 = identity (weight 1), q2 = 90 deg about z (weight 3). In the (w, z) plane
  // M = [[1 + 3/2, 3/2], [3/2, 3/2]]; its largest eigenvalue is 2 + sqrt(2.5) with eigenvector
  // (1, (lambda - 2.5) / 1.5): the mean turns by 2 atan((lambda - 2.5) / 1.5) about z.
  const double lambda = 2.0 + std::sqrt(2.5);
  const double expected = 2.0 * std::atan((lambda - 2.5) / 1.5);
  const Eigen::Quaterniond m = weightedQuaternionMean(
      {Eigen::Quaterniond::Identity(),
       Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))},
      {1.0, 3.0});
  const Eigen::AngleAxisd aa(m);
  EXPECT_NEAR(aa.angle(), expected, 1e-12);
  EXPECT_NEAR(std::abs(aa.axis().z()), 1.0, 1e-12);
  EXPECT_THROW(weightedQuaternionMean({}, {}), std::invalid_argument);
  EXPECT_THROW(weightedQuaternionMean({m}, {0.0}), std::invalid_argument);
}

TEST(AreaWeighted, EqualsThePapersFormulaOnHandComputedCases) {
  // Two tags, 0.4 m apart on the pad's x axis; eq. (1) cMp_i = cMt_i * tMp_i with tMp_i = pMt_i^-1.
  const Eigen::Isometry3d tMpA = pose(-0.2, 0, 0);  // tag A at pad (0.2, 0, 0)
  const Eigen::Isometry3d tMpB = pose(0.2, 0, 0);   // tag B at pad (-0.2, 0, 0)
  // Translations only: cMp_A = (0.25 - 0.2, 0, 2) = (0.05, 0, 2); cMp_B = (-0.15 + 0.2,
  // 0.01, 2.02).
  const Eigen::Isometry3d a =
      areaWeightedPadPose({pose(0.25, 0, 2), pose(-0.15, 0.01, 2.02)}, {tMpA, tMpB}, {3.0, 1.0});
  EXPECT_NEAR((a.translation() - Eigen::Vector3d(0.05, 0.0025, 2.005)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(a.linear()).angle(), 0.0, 1e-12);
  // Rotated tag B (0.2 rad about z): cMp_B = cMt_B * tMp_B has its origin at
  // t_B + Rz(0.2) (0.2, 0, 0) = (-0.15 + 0.2 cos 0.2, 0.2 sin 0.2, 2), weights 1 and 1;
  // orientation: the middle, 0.1 rad about z.
  const Eigen::Isometry3d b =
      areaWeightedPadPose({pose(0.25, 0, 2), pose(-0.15, 0, 2, 0.2)}, {tMpA, tMpB}, {1.0, 1.0});
  const Eigen::Vector3d expected(0.5 * (0.05 + (-0.15 + 0.2 * std::cos(0.2))),
                                 0.5 * (0.2 * std::sin(0.2)), 2.0);
  EXPECT_NEAR((b.translation() - expected).norm(), 0.0, 1e-12);
  const Eigen::AngleAxisd ab(b.linear());
  EXPECT_NEAR(ab.angle(), 0.1, 1e-12);
  EXPECT_NEAR(ab.axis().z(), 1.0, 1e-12);
  EXPECT_THROW(areaWeightedPadPose({}, {}, {}), std::invalid_argument);
  EXPECT_THROW(areaWeightedPadPose({pose(0, 0, 1)}, {tMpA}, {0.0}), std::invalid_argument);
}

TEST(AreaWeighted, EstimatorAppliesTheFormulaToDetections) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  const Eigen::Isometry3d cMp = lookDownPose(1.5, 0.02, -0.01, rad(8), rad(40), rad(20));
  std::vector<TagDetection> dets;
  std::vector<Eigen::Isometry3d> cMt, tMp;
  std::vector<double> area;
  const double areas[] = {900, 1200, 800, 1000, 300};
  for (int id = 0; id < 5; ++id) {
    // Each tag slightly off (as a real detector would be), the offsets different per tag.
    const Eigen::Isometry3d noisy =
        cMp * pad.find(id)->pMt() *
        pose(0.002 * id, -0.001 * id, 0.0, 0.004 * (id - 2), Eigen::Vector3d(1, 1, 0));
    dets.push_back(handDetection(pad, cam, id, noisy, areas[id]));
    cMt.push_back(noisy);
    tMp.push_back(pad.find(id)->pMt().inverse());
    area.push_back(areas[id]);
  }
  const PadEstimate est = estimatorFor(PadMethod::kAreaWeighted).estimate(dets, 1.0);
  ASSERT_TRUE(est.found);
  EXPECT_TRUE(est.reliable);
  EXPECT_EQ(est.method, PadMethod::kAreaWeighted);
  EXPECT_EQ(est.tags_used, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(est.cMp.isApprox(areaWeightedPadPose(cMt, tMp, area), 1e-12));
  EXPECT_DOUBLE_EQ(est.stamp_s, 1.0);
}

// ---- both methods on rendered views ----------------------------------------------------------

struct ViewCase {
  View view;
  std::vector<int> expect_tags;  // empty: do not check which tags
};
void PrintTo(const ViewCase& c, std::ostream* os) { *os << c.view.name; }

class RenderedViews : public ::testing::TestWithParam<ViewCase> {};

TEST_P(RenderedViews, BothMethodsFindThePad) {
  const ViewCase& vc = GetParam();
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  const Eigen::Isometry3d truth = poseOf(vc.view);
  TagDetector detector(pad, cam);
  const auto dets = detector.detect(render(pad, cam, vc.view).view());
  ASSERT_FALSE(dets.empty());
  const double range = truth.translation().norm();
  // The targets of docs/perception.md (p95 over a sweep) hold for each of these views.
  const double pos_tol = range <= 2.0 ? 0.01 : 0.025;
  for (PadMethod m : {PadMethod::kJoint, PadMethod::kAreaWeighted}) {
    SCOPED_TRACE(toString(m));
    const PadEstimate est = estimatorFor(m).estimate(dets, 0.0);
    ASSERT_TRUE(est.found);
    if (!vc.expect_tags.empty()) {
      EXPECT_EQ(est.tags_used, vc.expect_tags);
    }
    const double pos_err = positionError(est.cMp, truth), ang_err = deg(angleError(est.cMp, truth));
    if (est.reliable) {
      EXPECT_LT(ang_err, 10.0) << "a flipped pose reported reliable";
    }
    if (m == PadMethod::kJoint) {
      EXPECT_TRUE(est.reliable);
      EXPECT_LT(pos_err, pos_tol);
      EXPECT_LT(ang_err, 1.0);
      EXPECT_LT(est.reprojection_error_px, 1.0);
      // The covariance is a covariance: symmetric, positive, of sensible size.
      EXPECT_TRUE(est.covariance.isApprox(est.covariance.transpose()));
      EXPECT_GT(est.covariance.diagonal().minCoeff(), 0.0);
      EXPECT_LT(std::sqrt(est.covariance(2, 2)), 0.05);
    } else {
      // The paper's average of per-tag poses: its position is held to the same targets, its
      // orientation only loosely (per-tag poses of small tags tilt; see docs/perception.md).
      EXPECT_LT(pos_err, 2.0 * pos_tol);
      EXPECT_LT(ang_err, 5.0);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Views, RenderedViews,
    ::testing::Values(
        ViewCase{{"nadir_1m", 1.0, 0.0, 0.0, 0, 0, 0, 1.0, 0.0}, {0, 1, 2, 3, 4}},
        ViewCase{{"centre_tag_only_0m3", 0.3, 0.0, 0.0, 0, 0, 0, 1.0, 0.0}, {4}},
        ViewCase{{"low_0m5_turned", 0.5, 0.02, 0.01, 5, 60, 35, 2.0, 0.5}, {}},
        ViewCase{{"oblique_2m_30deg", 2.0, 0.1, 0.2, 30, 10, -20, 2.0, 0.5}, {}},
        ViewCase{{"high_3m", 3.0, 0.3, -0.2, 10, 200, 80, 2.0, 0.5}, {0, 1, 2, 3, 4}},
        ViewCase{{"max_4m_oblique", 4.0, -1.4, 1.2, 25, 135, 0, 2.0, 0.5}, {}},
        ViewCase{{"max_4m_nadir_noisy", 4.0, 0.0, 0.0, 0, 0, 10, 4.0, 0.7}, {0, 1, 2, 3}},
        ViewCase{{"border_cut_1m", 1.0, 0.0, 0.45, 0, 0, 0, 2.0, 0.5}, {}},
        ViewCase{{"border_cut_2m_tilted", 2.0, 0.75, -0.5, 15, 300, 0, 2.0, 0.5}, {}}),
    [](const ::testing::TestParamInfo<ViewCase>& info) { return info.param.view.name; });

TEST(RenderedViews, BorderCutViewsLoseTheTagsOutsideTheImage) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  // The camera 1 m above pad point (0, 0.45): tags 0 and 1 (y = +0.21) in view, tags 2, 3 (y =
  // -0.21) cut by the image border.
  const View v{"cut", 1.0, 0.0, 0.45, 0, 0, 0, 2.0, 0.5};
  const auto dets = TagDetector(pad, cam).detect(render(pad, cam, v).view());
  std::vector<int> ids;
  for (const auto& d : dets) ids.push_back(d.id);
  EXPECT_EQ(std::count(ids.begin(), ids.end(), 2) + std::count(ids.begin(), ids.end(), 3), 0);
  EXPECT_GE(ids.size(), 2u);
}

// ---- planar ambiguity ------------------------------------------------------------------------

namespace {

// The tag pose mirrored about the line of sight: the flipped solution of a head-on tag.
Eigen::Isometry3d flipped(const Eigen::Isometry3d& cMt) {
  const Eigen::Vector3d sight = cMt.translation().normalized();
  const Eigen::Vector3d n = cMt.linear().col(2);
  const Eigen::Vector3d m = 2.0 * n.dot(sight) * sight - n;
  Eigen::Isometry3d out = cMt;
  out.linear() = Eigen::Quaterniond::FromTwoVectors(n, m).toRotationMatrix() * cMt.linear();
  return out;
}

}  // namespace

TEST(Ambiguity, ALoneAmbiguousTagIsNeverReliableWithoutHelp) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  const Eigen::Isometry3d cMp = aimedPose(2.5, 0.0, 0.0, rad(20), 0.0, 0.0);
  const Eigen::Isometry3d truth_t = cMp * pad.find(4)->pMt();
  const Eigen::Isometry3d flip_t = flipped(truth_t);
  ASSERT_GT(deg(angleError(flip_t, truth_t)), 10.0);
  // The detector's best is the flipped pose; the truth is its rival.
  const TagDetection d = handDetection(pad, cam, 4, flip_t, 200.0, true, truth_t);
  for (PadMethod m : {PadMethod::kAreaWeighted, PadMethod::kJoint}) {
    SCOPED_TRACE(toString(m));
    const PadEstimator est = estimatorFor(m);
    const PadEstimate alone = est.estimate({d}, 10.0);
    ASSERT_TRUE(alone.found);
    EXPECT_FALSE(alone.reliable);
    // A recent reliable previous estimate settles it, towards the truth.
    PadEstimate prev;
    prev.found = prev.reliable = true;
    prev.stamp_s = 9.9;
    prev.cMp = cMp * pose(0.01, 0.0, 0.0, rad(2), Eigen::Vector3d::UnitX());
    const PadEstimate helped = est.estimate({d}, 10.0, &prev);
    EXPECT_TRUE(helped.reliable);
    EXPECT_LT(deg(angleError(helped.cMp, cMp)), 2.0);
    // A stale one does not.
    prev.stamp_s = 5.0;
    EXPECT_FALSE(est.estimate({d}, 10.0, &prev).reliable);
  }
}

TEST(Ambiguity, AnUnambiguousTagSettlesTheAmbiguousOnes) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  const Eigen::Isometry3d cMp = lookDownPose(1.5, 0.1, 0.0, rad(8), 0.0, 0.0);
  const Eigen::Isometry3d t4 = cMp * pad.find(4)->pMt();
  std::vector<TagDetection> dets{handDetection(pad, cam, 0, cMp * pad.find(0)->pMt(), 3000.0),
                                 handDetection(pad, cam, 4, flipped(t4), 700.0, true, t4)};
  for (PadMethod m : {PadMethod::kAreaWeighted, PadMethod::kJoint}) {
    SCOPED_TRACE(toString(m));
    const PadEstimate est = estimatorFor(m).estimate(dets, 0.0);
    ASSERT_TRUE(est.found);
    EXPECT_TRUE(est.reliable);
    EXPECT_LT(deg(angleError(est.cMp, cMp)), 0.5);
    EXPECT_EQ(est.tags_used, (std::vector<int>{0, 4}));
  }
}

// Rendered views of a pad with only a small tag, nearly head-on, from far: the detector must see
// the ambiguity, and whatever either method says, a flipped pose is never reported reliable.
TEST(Ambiguity, SmallHeadOnTagsNeverGiveAReliableFlip) {
  const PadLayout pad = parsePadLayout(
      "family: tag36h11\nsize: [0.3, 0.3]\ntags:\n  - {id: 4, size: 0.10, position: [0, 0, 0]}\n");
  const CameraModel cam = shippedCamera();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  TagDetector detector(pad, cam);
  int detected = 0, ambiguous = 0, reliable = 0;
  for (int i = 0; i < 24; ++i) {
    const View v{"v",          1.2 + 1.3 * u(rng), 0.3 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5),
                 6.0 * u(rng), 360.0 * u(rng),     360.0 * u(rng),       3.0,
                 0.6};
    const Eigen::Isometry3d truth = poseOf(v);
    const auto dets = detector.detect(render(pad, cam, v, 100 + i).view());
    if (dets.empty()) continue;
    ++detected;
    ambiguous += dets[0].ambiguous ? 1 : 0;
    for (PadMethod m : {PadMethod::kAreaWeighted, PadMethod::kJoint}) {
      PadEstimatorConfig cfg;
      cfg.method = m;
      const PadEstimate est = PadEstimator(pad, cam, cfg).estimate(dets, 0.0);
      if (est.found && est.reliable) {
        ++reliable;
        EXPECT_LT(deg(angleError(est.cMp, truth)), 10.0) << toString(m) << " view " << i;
      }
    }
  }
  EXPECT_GE(detected, 20);
  EXPECT_GE(ambiguous, 3);  // the sweep does exercise the ambiguity
}

TEST(PadEstimator, NoDetectionsIsNotFound) {
  const PadEstimate est = estimatorFor(PadMethod::kJoint).estimate({}, 3.0);
  EXPECT_FALSE(est.found);
  EXPECT_FALSE(est.reliable);
  EXPECT_TRUE(est.tags_used.empty());
  EXPECT_DOUBLE_EQ(est.stamp_s, 3.0);
}

TEST(PadEstimator, RefusesBadConfig) {
  PadEstimatorConfig c;
  c.max_reprojection_error_px = 0;
  EXPECT_THROW(PadEstimator(shippedPad(), shippedCamera(), c), InputError);
  c = {};
  c.max_disagreement_rad = -1;
  EXPECT_THROW(c.validate(), InputError);
}

TEST(PadPerception, KeepsThePreviousEstimateAcrossFrames) {
  const PadLayout pad = shippedPad();
  const CameraModel cam = shippedCamera();
  PadPerception perception(pad, cam);
  const View v{"v", 1.5, 0.0, 0.0, 5, 0, 0, 1.0, 0.0};
  const GrayImage im = render(pad, cam, v);
  const PadEstimate a = perception.process(im.view(), 1.0);
  ASSERT_TRUE(a.found && a.reliable);
  EXPECT_EQ(perception.lastDetections().size(), 5u);
  const PadEstimate b = perception.process(GrayImage(640, 480, 60).view(), 1.03);
  EXPECT_FALSE(b.found);
  EXPECT_THROW(perception.process(GrayImage(10, 10).view(), 1.06), InputError);
}
