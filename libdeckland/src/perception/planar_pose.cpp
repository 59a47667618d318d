#include "perception/planar_pose.h"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace deckland {
namespace detail {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

double reprojectionRms(const std::vector<Correspondence>& pts, const Intrinsics& k,
                       const Eigen::Isometry3d& cMo) {
  if (pts.empty()) return std::numeric_limits<double>::infinity();
  double sse = 0.0;
  for (const auto& c : pts) {
    const Eigen::Vector3d p = cMo * c.object;
    if (!(p.z() > 1e-9)) return std::numeric_limits<double>::infinity();
    const double du = k.fx * p.x() / p.z() + k.cx - c.ideal_px.x();
    const double dv = k.fy * p.y() / p.z() + k.cy - c.ideal_px.y();
    sse += du * du + dv * dv;
  }
  return std::sqrt(sse / pts.size());
}

PoseFit homographyPose(const std::vector<Correspondence>& pts, const Intrinsics& k) {
  PoseFit fit;
  const int n = static_cast<int>(pts.size());
  if (n < 4) return fit;
  // Normalise the object points (centre, scale) for a well-conditioned DLT.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& c : pts) mean += c.object.head<2>();
  mean /= n;
  double scale = 0.0;
  for (const auto& c : pts) scale += (c.object.head<2>() - mean).norm();
  scale /= n;
  if (!(scale > 0.0)) return fit;
  Eigen::Matrix3d H;
  if (n == 4) {
    // Exactly determined: H(2,2) = 1 (the object's centre is in front of the camera).
    Eigen::Matrix<double, 8, 8> A;
    Eigen::Matrix<double, 8, 1> b;
    for (int i = 0; i < 4; ++i) {
      const double X = (pts[i].object.x() - mean.x()) / scale;
      const double Y = (pts[i].object.y() - mean.y()) / scale;
      const double x = (pts[i].ideal_px.x() - k.cx) / k.fx;
      const double y = (pts[i].ideal_px.y() - k.cy) / k.fy;
      A.row(2 * i) << X, Y, 1, 0, 0, 0, -x * X, -x * Y;
      A.row(2 * i + 1) << 0, 0, 0, X, Y, 1, -y * X, -y * Y;
      b(2 * i) = x;
      b(2 * i + 1) = y;
    }
    const Eigen::Matrix<double, 8, 1> h = A.partialPivLu().solve(b);
    if (!h.allFinite()) return fit;
    H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  } else {
    Eigen::MatrixXd A(2 * n, 9);
    for (int i = 0; i < n; ++i) {
      const double X = (pts[i].object.x() - mean.x()) / scale;
      const double Y = (pts[i].object.y() - mean.y()) / scale;
      const double x = (pts[i].ideal_px.x() - k.cx) / k.fx;
      const double y = (pts[i].ideal_px.y() - k.cy) / k.fy;
      A.row(2 * i) << X, Y, 1, 0, 0, 0, -x * X, -x * Y, -x;
      A.row(2 * i + 1) << 0, 0, 0, X, Y, 1, -y * X, -y * Y, -y;
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
    const Eigen::Matrix<double, 9, 1> h = svd.matrixV().col(8);
    H << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  }
  // H ~ [r1 r2 t] of the normalised object frame.
  const double n1 = H.col(0).norm(), n2 = H.col(1).norm();
  if (!(n1 > 0 && n2 > 0)) return fit;
  double lambda = 2.0 / (n1 + n2);
  if (H(2, 2) * lambda < 0) lambda = -lambda;  // the object in front of the camera
  Eigen::Matrix3d R;
  R.col(0) = H.col(0) * lambda;
  R.col(1) = H.col(1) * lambda;
  R.col(2) = R.col(0).cross(R.col(1));
  Eigen::JacobiSVD<Eigen::Matrix3d> rsvd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R = rsvd.matrixU() * rsvd.matrixV().transpose();
  if (R.determinant() < 0) return fit;
  const Eigen::Vector3d t_norm = H.col(2) * lambda;
  // Undo the normalisation: X_norm = (X - mean) / scale  =>  p = R X / scale + t - R mean / scale.
  fit.cMo.linear() = R;
  fit.cMo.translation() = t_norm * scale - R * Eigen::Vector3d(mean.x(), mean.y(), 0.0);
  // The homography's t is in units of the normalised frame: scale it back.
  fit.rms_px = reprojectionRms(pts, k, fit.cMo);
  fit.ok = std::isfinite(fit.rms_px);
  return fit;
}

PoseFit refinePose(const std::vector<Correspondence>& pts, const Intrinsics& k,
                   const Eigen::Isometry3d& cMo_init, int iterations, bool with_covariance) {
  PoseFit fit;
  fit.cMo = cMo_init;
  const int n = static_cast<int>(pts.size());
  if (n < 3) return fit;
  Eigen::Matrix3d R = cMo_init.linear();
  Eigen::Vector3d t = cMo_init.translation();
  double lambda = 1e-3;
  auto sseOf = [&](const Eigen::Matrix3d& Rr, const Eigen::Vector3d& tt) {
    double sse = 0.0;
    for (const auto& c : pts) {
      const Eigen::Vector3d p = Rr * c.object + tt;
      if (!(p.z() > 1e-9)) return std::numeric_limits<double>::infinity();
      const double du = k.fx * p.x() / p.z() + k.cx - c.ideal_px.x();
      const double dv = k.fy * p.y() / p.z() + k.cy - c.ideal_px.y();
      sse += du * du + dv * dv;
    }
    return sse;
  };
  double sse = sseOf(R, t);
  if (!std::isfinite(sse)) return fit;
  Eigen::Matrix<double, 6, 6> JtJ;
  for (int it = 0; it < iterations; ++it) {
    JtJ.setZero();
    Eigen::Matrix<double, 6, 1> Jtr = Eigen::Matrix<double, 6, 1>::Zero();
    for (const auto& c : pts) {
      const Eigen::Vector3d p = R * c.object + t;
      const double iz = 1.0 / p.z();
      const double du = k.fx * p.x() * iz + k.cx - c.ideal_px.x();
      const double dv = k.fy * p.y() * iz + k.cy - c.ideal_px.y();
      Eigen::Matrix<double, 2, 3> dproj;
      dproj << k.fx * iz, 0, -k.fx * p.x() * iz * iz, 0, k.fy * iz, -k.fy * p.y() * iz * iz;
      // Left perturbation p' = p + v + w x p.
      Eigen::Matrix<double, 3, 6> dp;
      dp.leftCols<3>().setIdentity();
      dp.rightCols<3>() = -skew(p);
      const Eigen::Matrix<double, 2, 6> J = dproj * dp;
      JtJ.noalias() += J.transpose() * J;
      Jtr.noalias() += J.transpose() * Eigen::Vector2d(du, dv);
    }
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::Matrix<double, 6, 6> Aug = JtJ;
      Aug.diagonal() *= (1.0 + lambda);
      const Eigen::Matrix<double, 6, 1> delta = -Aug.ldlt().solve(Jtr);
      if (!delta.allFinite()) break;
      const Eigen::Vector3d w = delta.tail<3>();
      const double angle = w.norm();
      const Eigen::Matrix3d dR = angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                           : Eigen::Matrix3d::Identity();
      const Eigen::Matrix3d R2 = dR * R;
      const Eigen::Vector3d t2 = dR * t + delta.head<3>();
      const double sse2 = sseOf(R2, t2);
      if (sse2 <= sse) {
        const double gain = sse - sse2;
        R = R2;
        t = t2;
        sse = sse2;
        lambda = std::max(lambda * 0.3, 1e-9);
        improved = true;
        if (delta.norm() < 1e-9 || gain < 1e-9 * sse + 1e-14) it = iterations;  // converged
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  // Re-orthonormalise against rounding drift.
  Eigen::Quaterniond q(R);
  q.normalize();
  fit.cMo.linear() = q.toRotationMatrix();
  fit.cMo.translation() = t;
  fit.rms_px = std::sqrt(sse / n);
  fit.ok = std::isfinite(sse);
  if (!with_covariance) return fit;
  // Covariance of the left perturbation (v, w), then of (t, w): dt = v + w x t = v - [t]x w.
  JtJ.setZero();
  for (const auto& c : pts) {
    const Eigen::Vector3d p = fit.cMo * c.object;
    const double iz = 1.0 / p.z();
    Eigen::Matrix<double, 2, 3> dproj;
    dproj << k.fx * iz, 0, -k.fx * p.x() * iz * iz, 0, k.fy * iz, -k.fy * p.y() * iz * iz;
    Eigen::Matrix<double, 3, 6> dp;
    dp.leftCols<3>().setIdentity();
    dp.rightCols<3>() = -skew(p);
    const Eigen::Matrix<double, 2, 6> J = dproj * dp;
    JtJ.noalias() += J.transpose() * J;
  }
  const int dof = std::max(1, 2 * n - 6);
  const double sigma2 = std::max(sse / dof, 0.05 * 0.05);
  Eigen::Matrix<double, 6, 6> cov_vw =
      sigma2 * JtJ.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Identity();
  A.block<3, 3>(0, 3) = -skew(t);
  fit.covariance = A * cov_vw * A.transpose();
  if (!fit.covariance.allFinite()) fit.ok = false;
  return fit;
}

Eigen::Isometry3d mirroredPose(const Eigen::Isometry3d& cMo, const Eigen::Vector3d& centre_o) {
  const Eigen::Vector3d c = cMo * centre_o;
  const Eigen::Vector3d sight = c.normalized();
  const Eigen::Vector3d normal = cMo.linear().col(2);
  const Eigen::Vector3d mirrored = 2.0 * normal.dot(sight) * sight - normal;
  const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(normal, mirrored);
  Eigen::Isometry3d out = cMo;
  out.linear() = turn.toRotationMatrix() * cMo.linear();
  // Keep the centre point where it was.
  out.translation() = c - out.linear() * centre_o;
  return out;
}

PoseFit rivalPose(const std::vector<Correspondence>& pts, const Intrinsics& k, const PoseFit& best,
                  const Eigen::Vector3d& centre_o, double distinct_rad,
                  const std::vector<Eigen::Isometry3d>& extra_starts) {
  // A few steps tell which basin a start falls in; only the winner is refined to the end.
  constexpr int kScanIterations = 6;
  PoseFit rival;
  auto consider = [&](const Eigen::Isometry3d& start) {
    const PoseFit f = refinePose(pts, k, start, kScanIterations, false);
    if (!f.ok || rotationAngle(f.cMo.linear(), best.cMo.linear()) <= distinct_rad) return false;
    if (!rival.ok || f.rms_px < rival.rms_px) rival = f;
    return true;
  };
  auto finish = [&]() {
    if (!rival.ok) return rival;
    PoseFit f = refinePose(pts, k, rival.cMo);
    if (!f.ok || rotationAngle(f.cMo.linear(), best.cMo.linear()) <= distinct_rad) return PoseFit{};
    return f;
  };
  for (const Eigen::Isometry3d& s : extra_starts) consider(s);
  if (consider(mirroredPose(best.cMo, centre_o))) return finish();
  // Turn the object about its centre point, about the two axes across the line of sight.
  const Eigen::Vector3d c = best.cMo * centre_o;
  const Eigen::Vector3d sight = c.normalized();
  Eigen::Vector3d a1 = sight.cross(Eigen::Vector3d::UnitX());
  if (a1.norm() < 1e-6) a1 = sight.cross(Eigen::Vector3d::UnitY());
  a1.normalize();
  const Eigen::Vector3d a2 = sight.cross(a1);
  for (const Eigen::Vector3d& axis : {a1, a2}) {
    for (double deg : {15.0, -15.0}) {
      Eigen::Isometry3d start = best.cMo;
      start.linear() =
          Eigen::AngleAxisd(deg * M_PI / 180.0, axis).toRotationMatrix() * best.cMo.linear();
      start.translation() = c - start.linear() * centre_o;
      consider(start);
    }
  }
  return finish();
}

double rotationAngle(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

}  // namespace detail
}  // namespace deckland
