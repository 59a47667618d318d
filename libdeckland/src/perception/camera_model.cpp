#include "deckland/perception/camera_model.h"

#include <Eigen/LU>

#include <cmath>

#include "deckland/config/yaml_fields.h"
#include "deckland/input_error.h"

namespace deckland {

Eigen::Vector2d CameraModel::distortNormalized(const Eigen::Vector2d& xn) const {
  const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3],
               k3 = distortion[4];
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
          y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y};
}

Eigen::Vector2d CameraModel::undistortNormalized(const Eigen::Vector2d& xd) const {
  if (!hasDistortion()) return xd;
  // Newton iterations on f(x) = distort(x) - xd, with a numerical Jacobian; starts at xd.
  Eigen::Vector2d x = xd;
  for (int it = 0; it < 20; ++it) {
    const Eigen::Vector2d f = distortNormalized(x) - xd;
    if (f.norm() < 1e-12) break;
    constexpr double h = 1e-7;
    Eigen::Matrix2d J;
    J.col(0) = (distortNormalized(x + Eigen::Vector2d(h, 0)) - distortNormalized(x)) / h;
    J.col(1) = (distortNormalized(x + Eigen::Vector2d(0, h)) - distortNormalized(x)) / h;
    x -= J.inverse() * f;
  }
  return x;
}

Eigen::Vector2d CameraModel::project(const Eigen::Vector3d& p_c) const {
  const Eigen::Vector2d xd =
      distortNormalized(Eigen::Vector2d(p_c.x() / p_c.z(), p_c.y() / p_c.z()));
  return {fx * xd.x() + cx, fy * xd.y() + cy};
}

Eigen::Vector2d CameraModel::undistortPixel(const Eigen::Vector2d& px) const {
  return undistortNormalized(Eigen::Vector2d((px.x() - cx) / fx, (px.y() - cy) / fy));
}

Eigen::Vector2d CameraModel::undistortToIdealPixel(const Eigen::Vector2d& px) const {
  const Eigen::Vector2d xn = undistortPixel(px);
  return {fx * xn.x() + cx, fy * xn.y() + cy};
}

bool CameraModel::hasDistortion() const {
  for (double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

void CameraModel::validate() const {
  auto bad = [&](const std::string& field, const std::string& msg) {
    throw InputError("", 0, field, msg);
  };
  if (width_px <= 0 || height_px <= 0)
    bad("image_width", "expected a positive image size in pixels");
  if (!(fx > 0) || !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy))
    bad("camera_matrix", "expected positive focal lengths fx, fy");
  if (!(cx >= 0 && cx < width_px && cy >= 0 && cy < height_px))
    bad("camera_matrix", "expected the principal point inside the image");
  for (double d : distortion) {
    if (!std::isfinite(d)) bad("distortion_coefficients", "expected finite numbers");
  }
}

namespace {

// A ROS matrix entry: {rows, cols, data}.
std::vector<double> readMatrix(detail::FieldReader& parent, const std::string& key, int rows,
                               int cols, bool required) {
  if (!required && !parent.has(key)) {
    parent.optional(key);
    return {};
  }
  parent.required(key, "a matrix {rows, cols, data}");
  detail::FieldReader m = parent.map(key);
  const int r = m.integer("rows", "the number of rows");
  const int c = m.integer("cols", "the number of columns");
  if (r != rows || (cols > 0 && c != cols)) {
    m.fail("rows", "expected a " + std::to_string(rows) + "x" +
                       (cols > 0 ? std::to_string(cols) : std::string("n")) + " matrix, got " +
                       std::to_string(r) + "x" + std::to_string(c));
  }
  auto data = m.numbers("data", static_cast<std::size_t>(r * c), "the row-major entries");
  m.finish();
  return data;
}

CameraModel readCamera(const YAML::Node& root, const std::string& file) {
  if (!root.IsDefined() || root.IsNull()) throw InputError(file, 0, "", "the camera file is empty");
  detail::FieldReader r(root, file, "");
  CameraModel cam;
  cam.width_px = r.integer("image_width", "the image width in pixels");
  cam.height_px = r.integer("image_height", "the image height in pixels");
  cam.name = r.string("camera_name", "camera", "the camera's name");
  const auto K = readMatrix(r, "camera_matrix", 3, 3, true);
  const std::string model = r.string("distortion_model", "plumb_bob", "plumb_bob");
  if (model != "plumb_bob") {
    r.fail("distortion_model", "unsupported distortion model '" + model + "'; expected plumb_bob");
  }
  const auto D = readMatrix(r, "distortion_coefficients", 1, 0, false);
  if (!D.empty() && D.size() != 5) {
    r.fail("distortion_coefficients",
           "plumb_bob needs 5 coefficients k1 k2 p1 p2 k3, got " + std::to_string(D.size()));
  }
  readMatrix(r, "rectification_matrix", 3, 3, false);  // monocular: identity, not needed
  readMatrix(r, "projection_matrix", 3, 4, false);     // monocular: K | 0, not needed
  r.finish();

  cam.fx = K[0];
  cam.cx = K[2];
  cam.fy = K[4];
  cam.cy = K[5];
  if (K[1] != 0.0 || K[3] != 0.0 || K[6] != 0.0 || K[7] != 0.0 || K[8] != 1.0) {
    r.fail("camera_matrix", "expected [fx 0 cx; 0 fy cy; 0 0 1] (no skew)");
  }
  for (std::size_t i = 0; i < D.size(); ++i) cam.distortion[i] = D[i];
  try {
    cam.validate();
  } catch (const InputError& e) {
    r.fail(e.field(), e.message());
  }
  return cam;
}

}  // namespace

CameraModel loadCameraModel(const std::string& path) {
  return readCamera(detail::loadYamlFile(path), path);
}

CameraModel parseCameraModel(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
  return readCamera(root, name);
}

}  // namespace deckland
