#pragma once
// The JSON line of one image, as deckland_estimate prints it (docs/architecture.md): `image`,
// `tags` (ids seen), `pose` ({t: [x, y, z] m, q: [w, x, y, z]}: the pad in the camera optical
// frame, or null), `method`; deckland adds `reliable`, `reprojection_error_px`, `tags_used` and,
// for an image it could not use, `error`.
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "deckland/perception/pad_estimator.h"

namespace deckland_tools {

inline nlohmann::json poseJson(const Eigen::Isometry3d& cMp) {
  Eigen::Quaterniond q(cMp.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  const Eigen::Vector3d t = cMp.translation();
  return {{"t", {t.x(), t.y(), t.z()}}, {"q", {q.w(), q.x(), q.y(), q.z()}}};
}

inline nlohmann::json estimateJson(const std::string& image,
                                   const std::vector<deckland::TagDetection>& dets,
                                   const deckland::PadEstimate& est) {
  nlohmann::json j;
  j["image"] = image;
  std::vector<int> ids;
  for (const auto& d : dets) ids.push_back(d.id);
  j["tags"] = ids;
  j["pose"] = est.found ? poseJson(est.cMp) : nlohmann::json(nullptr);
  j["method"] = deckland::toString(est.method);
  j["reliable"] = est.found && est.reliable;
  j["reprojection_error_px"] =
      est.found ? nlohmann::json(est.reprojection_error_px) : nlohmann::json(nullptr);
  j["tags_used"] = est.tags_used;
  return j;
}

inline nlohmann::json errorJson(const std::string& image, deckland::PadMethod method,
                                const std::string& error) {
  return {{"image", image},    {"tags", nlohmann::json::array()},
          {"pose", nullptr},   {"method", deckland::toString(method)},
          {"reliable", false}, {"error", error}};
}

}  // namespace deckland_tools
