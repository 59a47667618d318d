#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "deckland/input_error.h"
#include "deckland_sim/pilot.h"

namespace deckland::sim {

std::vector<ScriptedPilot::Task> readMissionTasks(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, 0, "", "cannot open the mission file");
  std::vector<ScriptedPilot::Task> tasks;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    std::istringstream ss(line);
    ScriptedPilot::Task t;
    if (!(ss >> t.kind)) continue;
    double v;
    while (ss >> v) t.args.push_back(v);
    if (!ss.eof()) throw InputError(path, n, t.kind, "expected numbers after the task");
    const std::size_t want = t.kind == "cruise" ? 4 : t.kind == "land" ? 0 : 1;
    const bool ok = (t.kind == "takeoff" || t.kind == "climb" || t.kind == "descend" ||
                     t.kind == "cruise" || t.kind == "land") &&
                    (t.args.size() == want || (t.kind == "land" && t.args.size() == 2));
    if (!ok)
      throw InputError(path, n, t.kind,
                       "expected takeoff H | climb H | cruise X Y Z V | descend H | land [X Y]");
    tasks.push_back(t);
  }
  if (tasks.empty()) throw InputError(path, 0, "", "the mission has no task");
  return tasks;
}

ScriptedPilot::ScriptedPilot(const PilotContext& ctx) : ctx_(ctx) {
  tasks_ = readMissionTasks(ctx.scenario->mission);
}

Setpoint ScriptedPilot::step(const SensorFrame& in) {
  const VehicleState& x = in.state;
  Setpoint sp;
  sp.stamp_s = in.t_s;
  sp.position_w = target_;
  // The announced pad: low-pass filtered position and velocity of the vessel's GPS fixes.
  if (in.announced_pad && in.announced_pad->stamp_s > last_pad_stamp_) {
    const Eigen::Vector2d p = in.announced_pad->position_w;
    if (!pad_filtered_) {
      pad_filtered_ = p;
    } else {
      const double dt = in.announced_pad->stamp_s - last_pad_stamp_;
      const Eigen::Vector2d pred = *pad_filtered_ + pad_velocity_ * dt;
      const Eigen::Vector2d innov = p - pred;
      pad_filtered_ = pred + 0.1 * innov;
      pad_velocity_ += 0.02 * innov / std::max(dt, 1e-3);
    }
    last_pad_stamp_ = in.announced_pad->stamp_s;
  }
  for (const RangeReading& r : in.ranges)
    if (r.range_m > r.min_m && r.range_m < r.max_m) ranges_.push_back(r.range_m);
  if (ranges_.size() > 5) ranges_.erase(ranges_.begin(), ranges_.end() - 5);

  if (task_ >= tasks_.size() || cut_) {
    sp.position_w = target_;
    sp.motor_cut = cut_;
    return sp;
  }
  const Task& t = tasks_[task_];
  if (!task_started_) {
    task_started_ = true;
    task_t0_ = in.t_s;
    if (task_ == 0) target_ = x.position_w;
    cruise_from_ = target_;
  }
  bool done = false;
  if (t.kind == "takeoff" || t.kind == "climb" || t.kind == "descend") {
    state_ = "initialization";
    target_.z() = t.args[0];
    done = std::abs(x.position_w.z() - t.args[0]) < 0.15;
  } else if (t.kind == "cruise") {
    state_ = "initialization";
    const Eigen::Vector3d end(t.args[0], t.args[1], t.args[2]);
    const double len = (end - cruise_from_).norm();
    const double s = std::min(len, t.args[3] * (in.t_s - task_t0_));
    target_ = len > 0 ? Eigen::Vector3d(cruise_from_ + (end - cruise_from_) * (s / len)) : end;
    if (s < len) {
      sp.has_velocity_ff = true;
      sp.velocity_ff_w = (end - cruise_from_) / len * t.args[3];
    }
    done = s >= len && (x.position_w - end).norm() < 0.3;
  } else {  // land
    Eigen::Vector2d pad = t.args.size() == 2 ? Eigen::Vector2d(t.args[0], t.args[1])
                                             : Eigen::Vector2d(cruise_from_.head<2>());
    Eigen::Vector2d pad_v = Eigen::Vector2d::Zero();
    if (pad_filtered_) {
      const double age = in.t_s - last_pad_stamp_;
      pad = *pad_filtered_ + pad_velocity_ * age;
      pad_v = pad_velocity_;
    }
    target_.head<2>() = pad;
    sp.has_velocity_ff = true;
    sp.velocity_ff_w = Eigen::Vector3d(pad_v.x(), pad_v.y(), 0);
    const double off = (x.position_w.head<2>() - pad).norm();
    std::vector<double> r = ranges_;
    std::sort(r.begin(), r.end());
    const double range = r.empty() ? -1 : r[r.size() / 2];
    const double gear_range = ctx_.gear_depth_m + ctx_.rangefinder_b.z();  // at touchdown
    if (state_ == "initialization") state_ = "holding";
    if (state_ == "holding" && off < 0.3) state_ = "descending";
    if (state_ == "descending") {
      const double vz = (range >= 0 && range < 0.6) ? -0.25 : -0.5;
      target_.z() = x.position_w.z() + vz * 0.5;
      sp.velocity_ff_w.z() = vz;
      if (range >= 0 && range < 0.3) state_ = "landing";
    }
    if (state_ == "landing") {
      target_.z() = x.position_w.z() - 0.15;
      sp.velocity_ff_w.z() = -0.3;
      if (range >= 0 && range < gear_range + 0.05 && r.size() >= 3) cut_ = true;
    }
    sp.position_w = target_;
    sp.motor_cut = cut_;
    return sp;
  }
  sp.position_w = target_;
  if (done) {
    ++task_;
    task_started_ = false;
  }
  return sp;
}

}  // namespace deckland::sim
