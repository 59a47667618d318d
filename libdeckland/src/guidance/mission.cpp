#include "deckland/guidance/mission.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "deckland/input_error.h"

namespace deckland {

const char* toString(TaskType type) {
  switch (type) {
    case TaskType::kTakeoff:
      return "takeoff";
    case TaskType::kClimb:
      return "climb";
    case TaskType::kCruise:
      return "cruise";
    case TaskType::kDescend:
      return "descend";
    case TaskType::kLand:
      return "land";
  }
  return "unknown";
}

namespace {

constexpr double kMaxHeightM = 1000.0;
constexpr double kMaxCruiseSpeedMps = 20.0;
constexpr double kMaxCoordinateM = 1e6;

[[noreturn]] void refuse(const std::string& file, int line, const std::string& expected) {
  throw InputError(file, line, "", "expected " + expected);
}

double number(const std::string& file, int line, const std::string& token,
              const std::string& what) {
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v)) {
    refuse(file, line, what + ", got '" + token + "'");
  }
  return v;
}

}  // namespace

Mission parseMission(const std::string& text, const std::string& name) {
  Mission m;
  m.source = name;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  std::optional<double> height;  // height after the previous task, when known
  int land_line = 0;
  while (std::getline(in, raw)) {
    ++line;
    const auto hash = raw.find('#');
    if (hash != std::string::npos) raw.erase(hash);
    std::istringstream words(raw);
    std::vector<std::string> w;
    for (std::string t; words >> t;) w.push_back(t);
    if (w.empty()) continue;
    if (land_line) {
      refuse(name, line,
             "no task after 'land' (line " + std::to_string(land_line) +
                 " ends the mission), got '" + w[0] + "'");
    }
    const std::string& kw = w[0];
    const std::size_t nargs = w.size() - 1;
    MissionTask t;
    t.line = line;
    auto height_arg = [&](const std::string& usage) {
      if (nargs != 1) {
        refuse(name, line,
               "'" + usage + "' (one height in metres), got " + std::to_string(nargs) + " values");
      }
      const double z = number(name, line, w[1], "a height in metres for Z of '" + usage + "'");
      if (!(z > 0.0 && z <= kMaxHeightM)) {
        refuse(name, line, "a height in (0, 1000] m for Z of '" + usage + "', got " + w[1]);
      }
      return z;
    };
    if (kw == "takeoff") {
      t.type = TaskType::kTakeoff;
      if (!m.tasks.empty()) {
        refuse(name, line, "'takeoff' only as the first task (the quad is already flying)");
      }
      t.z_m = height_arg("takeoff Z");
      height = t.z_m;
    } else if (kw == "climb") {
      t.type = TaskType::kClimb;
      t.z_m = height_arg("climb Z");
      if (height && t.z_m <= *height) {
        std::ostringstream s;
        s << "a height above the previous task's " << *height << " m for 'climb Z' (use descend)";
        refuse(name, line, s.str());
      }
      height = t.z_m;
    } else if (kw == "descend") {
      t.type = TaskType::kDescend;
      t.z_m = height_arg("descend Z");
      if (height && t.z_m >= *height) {
        std::ostringstream s;
        s << "a height below the previous task's " << *height << " m for 'descend Z' (use climb)";
        refuse(name, line, s.str());
      }
      height = t.z_m;
    } else if (kw == "cruise") {
      t.type = TaskType::kCruise;
      if (nargs != 4) {
        refuse(name, line,
               "'cruise X Y Z V' (target in metres, speed in m/s), got " + std::to_string(nargs) +
                   " values");
      }
      const double x = number(name, line, w[1], "a number in metres for X of 'cruise X Y Z V'");
      const double y = number(name, line, w[2], "a number in metres for Y of 'cruise X Y Z V'");
      const double z = number(name, line, w[3], "a number in metres for Z of 'cruise X Y Z V'");
      const double v = number(name, line, w[4], "a speed in m/s for V of 'cruise X Y Z V'");
      if (std::abs(x) > kMaxCoordinateM || std::abs(y) > kMaxCoordinateM) {
        refuse(name, line, "X and Y within 1e6 m for 'cruise X Y Z V'");
      }
      if (!(z > 0.0 && z <= kMaxHeightM)) {
        refuse(name, line, "a height in (0, 1000] m for Z of 'cruise X Y Z V', got " + w[3]);
      }
      if (!(v > 0.0 && v <= kMaxCruiseSpeedMps)) {
        refuse(name, line, "a speed in (0, 20] m/s for V of 'cruise X Y Z V', got " + w[4]);
      }
      t.xy_w = Eigen::Vector2d(x, y);
      t.z_m = z;
      t.speed_mps = v;
      height = z;
    } else if (kw == "land") {
      t.type = TaskType::kLand;
      if (nargs != 0 && nargs != 2) {
        refuse(name, line,
               "'land' or 'land X Y' (approximate pad position in metres), got " +
                   std::to_string(nargs) + " values");
      }
      if (nargs == 2) {
        const double x = number(name, line, w[1], "a number in metres for X of 'land X Y'");
        const double y = number(name, line, w[2], "a number in metres for Y of 'land X Y'");
        if (std::abs(x) > kMaxCoordinateM || std::abs(y) > kMaxCoordinateM) {
          refuse(name, line, "X and Y within 1e6 m for 'land X Y'");
        }
        t.xy_w = Eigen::Vector2d(x, y);
        t.has_xy = true;
      }
      land_line = line;
    } else {
      refuse(name, line, "a task (takeoff, climb, cruise, descend, land), got '" + kw + "'");
    }
    m.tasks.push_back(t);
  }
  if (m.tasks.empty()) throw InputError(name, 0, "", "expected at least one task");
  return m;
}

Mission loadMission(const std::string& path) {
  // A directory opens as a stream and reads as empty: say what it is.
  // The error_code overload: a path the OS refuses is "cannot open", not a filesystem_error.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, 0, "", "is a directory, not a file");
  }
  std::ifstream f(path);
  if (!f) throw InputError(path, 0, "", "cannot open the mission file");
  std::stringstream ss;
  ss << f.rdbuf();
  return parseMission(ss.str(), path);
}

// --- sequencer -----------------------------------------------------------------------------------

MissionSequencer::MissionSequencer(Mission mission, const LandingConfig& config)
    : mission_(std::move(mission)), config_(config), landing_(config) {
  config_.validate();
  if (mission_.tasks.empty())
    throw InputError(mission_.source, 0, "", "expected at least one task");
}

void MissionSequencer::setApproximatePad(const Eigen::Vector2d& xy_w) {
  if (!xy_w.allFinite()) return;
  approx_pad_xy_w_ = xy_w;
  if (landing_.started()) landing_.setApproximatePad(xy_w);
}

void MissionSequencer::resumeAfterInterruption(const std::string& reason) {
  if (landing_.started()) landing_.resumeAfterInterruption(reason);
}

void MissionSequencer::beginTask(const GuidanceInput& in) {
  if (!have_setpoint_) {
    sp_w_ = in.vehicle.position_w;
    const Eigen::Matrix3d R = in.vehicle.q_wb.normalized().toRotationMatrix();
    yaw_rad_ = std::atan2(R(1, 0), R(0, 0));
    have_setpoint_ = true;
  }
  start_w_ = sp_w_;
  const MissionTask& t = mission_.tasks[task_];
  if (t.type == TaskType::kLand) {
    std::optional<Eigen::Vector2d> approx = approx_pad_xy_w_;
    if (!approx && t.has_xy) approx = t.xy_w;
    landing_.start(in.stamp_s, in.vehicle, approx);
  }
  task_started_ = true;
}

MissionOutput MissionSequencer::step(const GuidanceInput& in) {
  MissionOutput out;
  const bool ok = std::isfinite(in.stamp_s) && in.vehicle.position_w.allFinite() &&
                  in.vehicle.velocity_w.allFinite() && in.vehicle.q_wb.coeffs().allFinite() &&
                  in.vehicle.q_wb.norm() > 0.5;
  const double dt = (have_stamp_ && ok) ? std::max(0.0, in.stamp_s - last_stamp_s_) : 0.0;
  if (ok) {
    last_stamp_s_ = in.stamp_s;
    have_stamp_ = true;
  }
  if (task_ < mission_.tasks.size() && ok && !task_started_) beginTask(in);
  out.task_index = task_;

  if (task_ < mission_.tasks.size() && task_started_) {
    const MissionTask& t = mission_.tasks[task_];
    out.phase = toString(t.type);
    const MissionParams& mp = config_.mission;
    const Eigen::Vector3d& p = in.vehicle.position_w;
    const double speed = in.vehicle.velocity_w.norm();
    Eigen::Vector3d ff = Eigen::Vector3d::Zero();
    bool done = false;
    switch (t.type) {
      case TaskType::kTakeoff:
      case TaskType::kClimb:
      case TaskType::kDescend: {
        if (!ok) break;
        const double max_step = mp.vertical_speed_mps * dt;
        const double step = std::clamp(t.z_m - sp_w_.z(), -max_step, max_step);
        sp_w_ = Eigen::Vector3d(start_w_.x(), start_w_.y(), sp_w_.z() + step);
        ff.z() = dt > 0 ? step / dt : 0.0;
        done = std::abs(p.z() - t.z_m) <= mp.altitude_tolerance_m && speed <= mp.settle_speed_mps;
        break;
      }
      case TaskType::kCruise: {
        if (!ok) break;
        const Eigen::Vector3d target(t.xy_w.x(), t.xy_w.y(), t.z_m);
        const Eigen::Vector3d d = target - sp_w_;
        const double max_step = t.speed_mps * dt;
        if (d.norm() > max_step && d.norm() > 0.0) {
          sp_w_ += d * (max_step / d.norm());
          ff = d.normalized() * t.speed_mps;
        } else {
          sp_w_ = target;
        }
        done = (p - target).norm() <= mp.position_tolerance_m && speed <= mp.settle_speed_mps;
        break;
      }
      case TaskType::kLand: {
        out.landing = true;
        out.guidance = landing_.step(in);
        out.phase = toString(out.guidance.state);
        out.setpoint = out.guidance.setpoint;
        sp_w_ = out.setpoint.position_w;
        out.finished = out.guidance.landed;
        return out;
      }
    }
    out.setpoint.has_velocity_ff = true;
    out.setpoint.velocity_ff_w = ff;
    if (done) {
      ++task_;
      task_started_ = false;
    }
  } else if (task_ >= mission_.tasks.size()) {
    out.phase = "done";
    out.finished = true;
  }
  out.setpoint.stamp_s = in.stamp_s;
  out.setpoint.position_w = sp_w_;
  out.setpoint.yaw_rad = yaw_rad_;
  return out;
}

}  // namespace deckland
