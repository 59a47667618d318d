#include "deckland/perception/pad_layout.h"

#include <cmath>
#include <map>
#include <sstream>

#include "deckland/config/yaml_fields.h"
#include "deckland/input_error.h"
#include "deckland/perception/tag_family.h"

namespace deckland {

Eigen::Isometry3d TagSpec::pMt() const {
  Eigen::Isometry3d pMt = Eigen::Isometry3d::Identity();
  pMt.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pMt.translation() = position_m;
  return pMt;
}

std::array<Eigen::Vector3d, 4> TagSpec::cornersInPad() const {
  const double h = 0.5 * size_m;
  const Eigen::Isometry3d M = pMt();
  return {M * Eigen::Vector3d(-h, -h, 0), M * Eigen::Vector3d(h, -h, 0),
          M * Eigen::Vector3d(h, h, 0), M * Eigen::Vector3d(-h, h, 0)};
}

const TagSpec* PadLayout::find(int id) const {
  for (const auto& t : tags) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

namespace {

using Square = std::array<Eigen::Vector2d, 4>;

Square squareInPad(const TagSpec& t, double edge_m) {
  const double h = 0.5 * edge_m;
  const Eigen::Rotation2Dd R(t.yaw_rad);
  const Eigen::Vector2d c = t.position_m.head<2>();
  return {c + R * Eigen::Vector2d(-h, -h), c + R * Eigen::Vector2d(h, -h),
          c + R * Eigen::Vector2d(h, h), c + R * Eigen::Vector2d(-h, h)};
}

// Separating-axis test for two convex quadrilaterals; touching edges do not count as overlap.
bool overlaps(const Square& a, const Square& b) {
  constexpr double kTouch = 1e-9;
  for (const Square* s : {&a, &b}) {
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = (*s)[(i + 1) % 4] - (*s)[i];
      const Eigen::Vector2d axis(-e.y(), e.x());
      double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
      for (const auto& p : a) {
        amin = std::min(amin, axis.dot(p));
        amax = std::max(amax, axis.dot(p));
      }
      for (const auto& p : b) {
        bmin = std::min(bmin, axis.dot(p));
        bmax = std::max(bmax, axis.dot(p));
      }
      if (amax <= bmin + kTouch * axis.norm() || bmax <= amin + kTouch * axis.norm()) return false;
    }
  }
  return true;
}

std::string where(const PadLayout& pad, std::size_t i) {
  return "tags[" + std::to_string(i) + "] (id " + std::to_string(pad.tags[i].id) + ")";
}

// validate() for a layout built in code reports no line; the loader maps fields back to lines.
struct Problem {
  std::size_t tag;  // index into tags, or npos for the whole pad
  std::string field;
  std::string message;
};

std::vector<Problem> findProblems(const PadLayout& pad) {
  std::vector<Problem> out;
  const auto info = tagFamilyInfo(pad.family);
  if (!info) {
    std::string known;
    for (const auto& f : knownTagFamilies()) known += (known.empty() ? "" : ", ") + f;
    out.push_back({std::string::npos, "family",
                   "unknown AprilTag family '" + pad.family + "'; expected one of: " + known});
    return out;
  }
  if (pad.tags.empty()) out.push_back({std::string::npos, "tags", "expected at least one tag"});
  if (pad.size_m.x() < 0 || pad.size_m.y() < 0)
    out.push_back(
        {std::string::npos, "size", "expected a non-negative pad extent [x, y] in metres"});
  std::map<int, std::size_t> seen;
  for (std::size_t i = 0; i < pad.tags.size(); ++i) {
    const TagSpec& t = pad.tags[i];
    if (t.id < 0 || t.id >= info->code_count) {
      out.push_back({i, "id",
                     "expected an id of " + pad.family + " (0.." +
                         std::to_string(info->code_count - 1) + "), got " + std::to_string(t.id)});
    }
    auto [it, inserted] = seen.emplace(t.id, i);
    if (!inserted) {
      out.push_back({i, "id",
                     "duplicate id " + std::to_string(t.id) + " (also tags[" +
                         std::to_string(it->second) + "]); every tag needs its own id"});
    }
    if (!(t.size_m > 0.0) || !std::isfinite(t.size_m)) {
      out.push_back({i, "size", "expected a positive edge length in metres"});
    }
    if (!t.position_m.allFinite() || !std::isfinite(t.yaw_rad)) {
      out.push_back({i, "position", "expected finite numbers"});
    }
  }
  if (!out.empty()) return out;

  const double printed = info->printedOverBlack();
  for (std::size_t i = 0; i < pad.tags.size(); ++i) {
    const TagSpec& a = pad.tags[i];
    const Square a_print = squareInPad(a, a.size_m * printed);
    const Square a_black = squareInPad(a, a.size_m);
    for (std::size_t j = i + 1; j < pad.tags.size(); ++j) {
      const TagSpec& b = pad.tags[j];
      // Two tags may share their white quiet borders, but no tag's print may cover another's
      // black square: the detector would no longer see that square's edges.
      if (overlaps(a_print, squareInPad(b, b.size_m)) ||
          overlaps(squareInPad(b, b.size_m * printed), a_black)) {
        out.push_back({j, "position",
                       where(pad, j) + " overlaps " + where(pad, i) +
                           " (printed tags with their white border must not "
                           "cover another tag's black square)"});
      }
    }
    if (pad.size_m.x() > 0 && pad.size_m.y() > 0) {
      for (const auto& p : a_print) {
        if (std::abs(p.x()) > 0.5 * pad.size_m.x() + 1e-9 ||
            std::abs(p.y()) > 0.5 * pad.size_m.y() + 1e-9) {
          out.push_back({i, "position", where(pad, i) + " reaches beyond the pad's extent"});
          break;
        }
      }
    }
  }
  return out;
}

PadLayout readPad(const YAML::Node& root, const std::string& file,
                  std::vector<YAML::Node>* tag_nodes, YAML::Node* root_out) {
  using detail::FieldReader;
  if (!root.IsDefined() || root.IsNull()) throw InputError(file, 0, "", "the pad file is empty");
  FieldReader r(root, file, "");
  PadLayout pad;
  pad.source = file;
  pad.family = r.string("family", "tag36h11", "an AprilTag family name such as tag36h11");
  const auto size = r.numbers("size", 2, {0.0, 0.0}, "pad extent [x, y], metres");
  pad.size_m = Eigen::Vector2d(size[0], size[1]);
  const YAML::Node tags = r.required("tags", "a list of tags, each {id, size, position, yaw}");
  if (!tags.IsSequence()) r.fail("tags", "expected a list of tags, each {id, size, position, yaw}");
  for (std::size_t i = 0; i < tags.size(); ++i) {
    FieldReader t(tags[i], file, "tags[" + std::to_string(i) + "]");
    if (!tags[i].IsMap())
      t.failAt(tags[i], t.path(), "expected a mapping {id, size, position, yaw}");
    TagSpec spec;
    spec.id = t.integer("id", "the tag's id in its family");
    spec.size_m = t.number("size", "edge of the tag's outer black square, metres");
    const auto pos = t.numbers("position", 3, "tag centre [x, y, z] in the pad frame, metres");
    spec.position_m = Eigen::Vector3d(pos[0], pos[1], pos[2]);
    spec.yaw_rad = t.number("yaw", 0.0, "rotation about the pad's z axis, radians");
    t.finish();
    pad.tags.push_back(spec);
    tag_nodes->push_back(tags[i]);
  }
  r.finish();
  *root_out = root;
  return pad;
}

PadLayout checkedPad(const YAML::Node& root, const std::string& file) {
  std::vector<YAML::Node> tag_nodes;
  YAML::Node root_node;
  PadLayout pad = readPad(root, file, &tag_nodes, &root_node);
  const auto problems = findProblems(pad);
  if (!problems.empty()) {
    const Problem& p = problems.front();
    const YAML::Node& at = p.tag == std::string::npos ? root_node : tag_nodes[p.tag];
    YAML::Node field_node = at.IsMap() && at[p.field].IsDefined() ? at[p.field] : at;
    const std::string field =
        p.tag == std::string::npos ? p.field : "tags[" + std::to_string(p.tag) + "]." + p.field;
    throw InputError(file, detail::lineOf(field_node), field, p.message);
  }
  return pad;
}

}  // namespace

void PadLayout::validate() const {
  const auto problems = findProblems(*this);
  if (problems.empty()) return;
  const Problem& p = problems.front();
  const std::string field =
      p.tag == std::string::npos ? p.field : "tags[" + std::to_string(p.tag) + "]." + p.field;
  throw InputError(source, 0, field, p.message);
}

PadLayout loadPadLayout(const std::string& path) {
  return checkedPad(detail::loadYamlFile(path), path);
}

PadLayout parsePadLayout(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", "not valid YAML: " + e.msg);
  }
  return checkedPad(root, name);
}

}  // namespace deckland
