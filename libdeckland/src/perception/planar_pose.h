#pragma once
// Pose of a set of 3D points from their images, for the distortion-free camera of a CameraModel:
// a planar homography (DLT) for a first guess and Gauss-Newton (Levenberg-Marquardt damped) on the
// pixel reprojection error, the cost function of ViSP's vpPose::VIRTUAL_VS. Private to libdeckland.

#include <Eigen/Geometry>

#include <vector>

namespace deckland {
namespace detail {

struct Correspondence {
  Eigen::Vector3d object;    // point in the object frame (tag or pad), m
  Eigen::Vector2d ideal_px;  // its image in the distortion-free camera, pixels
};

struct Intrinsics {
  double fx, fy, cx, cy;
};

struct PoseFit {
  Eigen::Isometry3d cMo = Eigen::Isometry3d::Identity();
  double rms_px = 0.0;  // RMS over the points of the reprojection error (norm of the 2D error)
  bool ok = false;      // converged to a pose with every point in front of the camera
  /// Covariance of [t (m); theta-u (rad)] of cMo in the camera frame: sigma^2 (J^T J)^-1 with
  /// sigma^2 = SSE / (2N - 6), N the point count (floored at a 0.05 px noise when SSE is tiny).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

/// First pose of points on the object's z = 0 plane from a homography (needs >= 4 points, not all
/// on a line). ok = false when the points are degenerate.
PoseFit homographyPose(const std::vector<Correspondence>& pts, const Intrinsics& k);

/// Refine cMo by damped Gauss-Newton (at most `iterations` steps); fills rms, ok and covariance.
/// `with_covariance` = false skips the covariance (left as identity) for trial starts.
PoseFit refinePose(const std::vector<Correspondence>& pts, const Intrinsics& k,
                   const Eigen::Isometry3d& cMo_init, int iterations = 30,
                   bool with_covariance = true);

/// RMS reprojection error of cMo, pixels (infinity when a point is behind the camera).
double reprojectionRms(const std::vector<Correspondence>& pts, const Intrinsics& k,
                       const Eigen::Isometry3d& cMo);

/// The start of the other local minimum of a planar pose: the object's normal mirrored about the
/// line of sight to `centre_o` (a point of the object plane, in the object frame), the rotation
/// taking the normal there applied about that point.
Eigen::Isometry3d mirroredPose(const Eigen::Isometry3d& cMo, const Eigen::Vector3d& centre_o);

/// The best other local minimum of the planar pose problem near `best`: refined from
/// `extra_starts` and the mirrored pose and, when none of these leaves `best`'s basin, from `best`
/// with its normal tilted by +-15 deg about the two axes across the line of sight to `centre_o`.
/// A solution counts as other when its rotation differs from `best`'s by more than `distinct_rad`.
/// ok = false: none.
PoseFit rivalPose(const std::vector<Correspondence>& pts, const Intrinsics& k, const PoseFit& best,
                  const Eigen::Vector3d& centre_o, double distinct_rad,
                  const std::vector<Eigen::Isometry3d>& extra_starts = {});

/// Angle of the rotation between two orientations, rad.
double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

}  // namespace detail
}  // namespace deckland
