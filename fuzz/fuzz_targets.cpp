#include "fuzz_targets.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "deckland/perception/camera_model.h"
#include "deckland/guidance/mission.h"
#include "deckland/guidance/params.h"
#include "deckland/input_error.h"
#include "deckland/landing_pipeline.h"
#include "deckland/perception/pad_estimator.h"
#include "deckland/perception/pad_layout.h"
#ifdef DECKLAND_FUZZ_WITH_SCENARIO
#include "deckland_sim/scenario.h"
#endif

#ifndef DECKLAND_SOURCE_DIR
#error "DECKLAND_SOURCE_DIR must name the source tree (its config/ holds the fixed inputs)"
#endif

namespace deckland::fuzz {
namespace {

[[noreturn]] void bug(const char* target, const std::string& what) {
  std::fprintf(stderr, "deckland fuzz target %s: %s\n", target, what.c_str());
  std::fflush(stderr);
  std::abort();
}

#define DECKLAND_FUZZ_CHECK(target, cond)                 \
  do {                                                    \
    if (!(cond)) bug(target, "invariant broken: " #cond); \
  } while (0)

// A refusal must be an InputError that names the input and says something.
void checkRefusal(const char* target, const InputError& e, const std::string& name) {
  const std::string what = e.what();
  if (e.file() != name || what.rfind(name, 0) != 0 || e.message().empty()) {
    bug(target, "refusal without the file name or a message: '" + what + "'");
  }
}

// Runs `parse`; an InputError naming `name` is the expected refusal, any other exception a bug.
template <typename Parse>
void guarded(const char* target, const std::string& name, Parse&& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    checkRefusal(target, e, name);
  } catch (const std::exception& e) {
    bug(target, std::string("escaped exception (not an InputError): ") + e.what());
  } catch (...) {
    bug(target, "escaped exception of unknown type");
  }
}

std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Little decoder of fuzz bytes: reads past the end give zeros.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t u16() { return static_cast<std::uint16_t>(u8() | (u8() << 8)); }
  std::int32_t i32() {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(u8()) << (8 * i);
    std::int32_t out;
    std::memcpy(&out, &v, sizeof out);
    return out;
  }
  /// Any double, NaN, Inf and subnormals included.
  double raw() {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
    double out;
    std::memcpy(&out, &v, sizeof out);
    return out;
  }
  /// A value in [lo, hi].
  double in(double lo, double hi) { return lo + (hi - lo) * (u16() / 65535.0); }
  bool flag() { return (u8() & 1) != 0; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

bool finite(const Eigen::Isometry3d& M) { return M.matrix().allFinite(); }

}  // namespace

void padLayout(const std::uint8_t* data, std::size_t size) {
  const char* target = "pad_layout";
  const std::string name = "<fuzz pad>";
  guarded(target, name, [&] {
    const PadLayout pad = parsePadLayout(text(data, size), name);
    pad.validate();  // what the loader accepted validates
    DECKLAND_FUZZ_CHECK(target, !pad.tags.empty());
    for (const TagSpec& t : pad.tags) {
      DECKLAND_FUZZ_CHECK(target, t.size_m > 0.0 && std::isfinite(t.size_m));
      DECKLAND_FUZZ_CHECK(target, pad.find(t.id) == &t);  // ids unique
      for (const auto& c : t.cornersInPad()) DECKLAND_FUZZ_CHECK(target, c.allFinite());
    }
  });
}

void cameraModel(const std::uint8_t* data, std::size_t size) {
  const char* target = "camera_model";
  const std::string name = "<fuzz camera>";
  guarded(target, name, [&] {
    const CameraModel cam = parseCameraModel(text(data, size), name);
    cam.validate();
    DECKLAND_FUZZ_CHECK(target, cam.width_px > 0 && cam.height_px > 0);
    // The principal point is inside the image and a point on the optical axis projects onto it.
    const Eigen::Vector2d c = cam.project(Eigen::Vector3d(0, 0, 1));
    DECKLAND_FUZZ_CHECK(target, std::abs(c.x() - cam.cx) < 1e-6 && std::abs(c.y() - cam.cy) < 1e-6);
    // Undistorting any pixel of the image terminates (its value may be poor for wild lenses).
    for (const Eigen::Vector2d& px : {Eigen::Vector2d(0, 0), Eigen::Vector2d(cam.width_px - 1.0, 0),
                                      Eigen::Vector2d(cam.width_px - 1.0, cam.height_px - 1.0)}) {
      (void)cam.undistortToIdealPixel(px);
    }
  });
}

void scenario(const std::uint8_t* data, std::size_t size) {
#ifdef DECKLAND_FUZZ_WITH_SCENARIO
  const char* target = "scenario";
  const std::string name = "<fuzz scenario>";
  const std::string config = std::string(DECKLAND_SOURCE_DIR) + "/config";
  guarded(target, name, [&] {
    const sim::Scenario s =
        sim::parseScenario(text(data, size), config + "/scenarios", name, config);
    s.validate();
    DECKLAND_FUZZ_CHECK(target, s.time_limit_s > 0 && s.camera_sim.rate_hz > 0);
    DECKLAND_FUZZ_CHECK(target, !s.pad.empty() && !s.camera.empty() && !s.mission.empty());
  });
#else
  (void)data;
  (void)size;
#endif
}

void mission(const std::uint8_t* data, std::size_t size) {
  const char* target = "mission";
  const std::string name = "<fuzz mission>";
  guarded(target, name, [&] {
    const Mission m = parseMission(text(data, size), name);
    DECKLAND_FUZZ_CHECK(target, !m.tasks.empty());
    for (std::size_t i = 0; i < m.tasks.size(); ++i) {
      const MissionTask& t = m.tasks[i];
      DECKLAND_FUZZ_CHECK(target, t.line > 0 && std::isfinite(t.z_m) && t.xy_w.allFinite());
      DECKLAND_FUZZ_CHECK(target, t.type != TaskType::kLand || i + 1 == m.tasks.size());
      DECKLAND_FUZZ_CHECK(target, t.type != TaskType::kTakeoff || i == 0);
    }
    // Fly a few steps of it: no pad seen, no range, so every setpoint is finite and no motor cut.
    MissionSequencer seq(m, LandingConfig{});
    GuidanceInput in;
    for (int k = 0; k < 40; ++k) {
      in.stamp_s = 0.1 * k;
      in.vehicle.stamp_s = in.stamp_s;
      const MissionOutput out = seq.step(in);
      DECKLAND_FUZZ_CHECK(target, out.setpoint.position_w.allFinite());
      DECKLAND_FUZZ_CHECK(target, std::isfinite(out.setpoint.yaw_rad));
      DECKLAND_FUZZ_CHECK(target, !out.setpoint.motor_cut && !out.guidance.setpoint.motor_cut);
      // The quad follows its setpoint at once (it only has to move the sequencer along).
      in.vehicle.position_w = out.setpoint.position_w;
    }
  });
}

void landingConfig(const std::uint8_t* data, std::size_t size) {
  const char* target = "landing_config";
  const std::string name = "<fuzz landing>";
  guarded(target, name, [&] {
    const LandingConfig c = parseLandingConfig(text(data, size), name);
    c.validate();
  });
}

void perceptionConfig(const std::uint8_t* data, std::size_t size) {
  const char* target = "perception_config";
  const std::string name = "<fuzz perception>";
  guarded(target, name, [&] {
    const PerceptionConfig c = parsePerceptionConfig(text(data, size), name);
    c.validate();
  });
}

void padEstimator(const std::uint8_t* data, std::size_t size) {
  const char* target = "pad_estimator";
  static const PadLayout layout =
      loadPadLayout(std::string(DECKLAND_SOURCE_DIR) + "/config/pad.yaml");
  static const CameraModel camera =
      loadCameraModel(std::string(DECKLAND_SOURCE_DIR) + "/config/camera.yaml");
  Bytes b(data, size);
  const std::uint8_t head = b.u8();
  const bool raw = (head & 4) != 0;  // every number an arbitrary double
  PadEstimatorConfig config;
  config.method = (head & 1) ? PadMethod::kAreaWeighted : PadMethod::kJoint;
  static const PadEstimator joint(layout, camera, [] {
    PadEstimatorConfig c;
    c.method = PadMethod::kJoint;
    return c;
  }());
  static const PadEstimator area(layout, camera, [] {
    PadEstimatorConfig c;
    c.method = PadMethod::kAreaWeighted;
    return c;
  }());
  const PadEstimator& estimator = (head & 1) ? area : joint;

  // The true pad pose: in front of the camera, facing it, tilted and turned.
  Eigen::Isometry3d cMp = Eigen::Isometry3d::Identity();
  cMp.translation() = Eigen::Vector3d(b.in(-2, 2), b.in(-2, 2), b.in(0.05, 12));
  cMp.linear() = (Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(b.in(-M_PI, M_PI), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(b.in(-1.3, 1.3), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(b.in(-1.3, 1.3), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
  auto perturbed = [&](const Eigen::Isometry3d& M, double angle_rad, double shift_m) {
    Eigen::Isometry3d out = M;
    const Eigen::Vector3d axis(b.in(-1, 1), b.in(-1, 1), b.in(-1, 1));
    if (axis.norm() > 1e-6) {
      out.linear() =
          M.linear() *
          Eigen::AngleAxisd(b.in(-angle_rad, angle_rad), axis.normalized()).toRotationMatrix();
    }
    out.translation() +=
        Eigen::Vector3d(b.in(-shift_m, shift_m), b.in(-shift_m, shift_m), b.in(-shift_m, shift_m));
    return out;
  };
  auto rawPose = [&] {
    Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
    if (b.flag()) {  // a rotation from an arbitrary quaternion, or an arbitrary matrix
      Eigen::Quaterniond q(b.raw(), b.raw(), b.raw(), b.raw());
      M.linear() = q.normalized().toRotationMatrix();
    } else {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) M.linear()(r, c) = b.raw();
    }
    M.translation() = Eigen::Vector3d(b.raw(), b.raw(), b.raw());
    return M;
  };

  const double stamp_s = raw ? b.raw() : b.in(0, 1e4);
  std::vector<TagDetection> dets(b.u8() % 10);
  for (TagDetection& d : dets) {
    const std::uint8_t sel = b.u8();
    d.id = (sel & 0x80) ? b.i32() : layout.tags[sel % layout.tags.size()].id;
    const TagSpec* spec = layout.find(d.id);
    d.size_m = spec ? spec->size_m : b.in(0, 1);
    if (raw || !spec || (sel & 0x40)) {
      for (auto& c : d.corners_px) c = Eigen::Vector2d(b.raw(), b.raw());
      for (auto& c : d.corners_ideal_px) c = Eigen::Vector2d(b.raw(), b.raw());
      d.cMt = rawPose();
      d.cMt_alt = rawPose();
      d.area_px2 = b.raw();
      d.size_m = b.raw();
    } else {
      // Corners of the true view, shifted by up to 0.5, 5, 50 or 500 px, possibly rotated in order.
      const double noise_px = 0.5 * std::pow(10.0, b.u8() % 4);
      const auto corners = spec->cornersInPad();
      const int roll = b.u8() % 4;
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d p_c = cMp * corners[(c + roll) % 4];
        const Eigen::Vector2d px = camera.project(p_c) + Eigen::Vector2d(b.in(-noise_px, noise_px),
                                                                         b.in(-noise_px, noise_px));
        d.corners_px[c] = px;
        d.corners_ideal_px[c] = camera.undistortToIdealPixel(px);
      }
      const auto& q = d.corners_ideal_px;
      double twice_area = 0.0;
      for (int c = 0; c < 4; ++c)
        twice_area += q[c].x() * q[(c + 1) % 4].y() - q[(c + 1) % 4].x() * q[c].y();
      d.area_px2 = b.flag() ? std::abs(0.5 * twice_area) : b.in(-10, 1e5);
      const Eigen::Isometry3d cMt = cMp * spec->pMt();
      d.cMt = perturbed(cMt, b.in(0, 1.0), b.in(0, 1.0));
      d.cMt_alt = b.flag() ? perturbed(cMt, b.in(0, M_PI), b.in(0, 2.0)) : rawPose();
    }
    d.decision_margin = b.in(0, 255);
    d.reprojection_error_px = raw ? b.raw() : b.in(0, 20);
    d.alt_reprojection_error_px = raw ? b.raw() : b.in(0, 20);
    d.ambiguous = b.flag();
    d.covariance = Eigen::Matrix<double, 6, 6>::Identity() * (raw ? b.raw() : b.in(1e-8, 1.0));
  }
  PadEstimate previous;
  const bool with_previous = (head & 2) != 0;
  if (with_previous) {
    previous.found = true;
    previous.reliable = true;
    previous.method = config.method;
    previous.stamp_s = raw ? b.raw() : stamp_s - b.in(0, 1);
    previous.cMp = raw ? rawPose() : perturbed(cMp, b.in(0, M_PI), b.in(0, 0.5));
    previous.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
    previous.tags_used = {layout.tags.front().id};
  }

  PadEstimate out;
  try {
    out = estimator.estimate(dets, stamp_s, with_previous ? &previous : nullptr);
  } catch (const std::exception& e) {
    bug(target, std::string("estimate() threw: ") + e.what());
  }
  // What guidance may act on is finite, in front of the camera and fits its corners.
  DECKLAND_FUZZ_CHECK(target, out.found || !out.reliable);
  DECKLAND_FUZZ_CHECK(target, out.method == config.method);
  DECKLAND_FUZZ_CHECK(target, std::memcmp(&out.stamp_s, &stamp_s, sizeof stamp_s) == 0);
  if (out.found) {
    DECKLAND_FUZZ_CHECK(target, finite(out.cMp) && out.covariance.allFinite());
    DECKLAND_FUZZ_CHECK(target, out.cMp.translation().z() > 0.0);
    DECKLAND_FUZZ_CHECK(target, !out.tags_used.empty());
    DECKLAND_FUZZ_CHECK(target, std::is_sorted(out.tags_used.begin(), out.tags_used.end()));
    for (int id : out.tags_used) DECKLAND_FUZZ_CHECK(target, layout.find(id) != nullptr);
  }
  if (out.reliable) {
    DECKLAND_FUZZ_CHECK(target,
                        out.reprojection_error_px <= estimator.config().max_reprojection_error_px);
    const Eigen::Matrix3d R = out.cMp.linear();
    DECKLAND_FUZZ_CHECK(target, (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6);
  }
}

const std::vector<Target>& targets() {
  static const std::vector<Target> all = {
      {"pad_layout", &padLayout},
      {"camera_model", &cameraModel},
#ifdef DECKLAND_FUZZ_WITH_SCENARIO
      {"scenario", &scenario},
#endif
      {"mission", &mission},
      {"landing_config", &landingConfig},
      {"perception_config", &perceptionConfig},
      {"pad_estimator", &padEstimator},
  };
  return all;
}

}  // namespace deckland::fuzz
