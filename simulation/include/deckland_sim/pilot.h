#pragma once
/// \file
/// \brief What flies the simulated quad: the interface between the simulator and a landing system.
///
/// A Pilot sees only what the robot's software would see: camera frames (with their capture
/// stamps, after frame drops, occlusions and latency), rangefinder readings, the autopilot's state
/// estimate and the vessel's announced pad position, plus the fixed facts it was configured with
/// (PilotContext). No ground truth. It answers with a deckland::Setpoint at the control rate and
/// names its current state (the outcome's `states` map counts seconds in each).
///
/// The library's landing system (perception -> range filter -> state machine -> guidance) is
/// plugged in as one Pilot implementation; until then ScriptedPilot stands in.

#include <Eigen/Geometry>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "deckland/perception/camera_model.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/types.h"
#include "deckland_sim/renderer.h"
#include "deckland_sim/scenario.h"
#include "deckland_sim/sensors.h"

namespace deckland::sim {

/// One camera frame as the driver delivers it.
struct CameraFrame {
  double stamp_s = 0;  ///< capture time (the delivery may be later: faults.latency_s)
  GrayImage image;
};

/// Everything that reached the on-board computer since the previous control step.
struct SensorFrame {
  double t_s = 0;                    ///< now (simulation clock)
  VehicleState state;                ///< the latest autopilot state estimate
  std::vector<CameraFrame> images;   ///< frames delivered since the last step, oldest first
  std::vector<RangeReading> ranges;  ///< readings delivered since the last step, oldest first
  std::vector<ImuSample> imu;        ///< accelerometer samples since the last step, oldest first
  std::vector<ThrustSample> thrust;  ///< the autopilot's thrust reports since the last step
  std::optional<AnnouncedPad> announced_pad;  ///< the latest vessel GPS fix, if any yet
};

/// Fixed facts a pilot may be configured with (the robot's config files and mounting).
struct PilotContext {
  const Scenario* scenario = nullptr;  ///< for its file paths (pad, camera, mission) and rates
  PadLayout pad;
  CameraModel camera;
  Eigen::Isometry3d bMc = Eigen::Isometry3d::Identity();    ///< camera_optical in base_link
  Eigen::Vector3d rangefinder_b = Eigen::Vector3d::Zero();  ///< rangefinder in base_link, m
  double gear_depth_m = 0.12;  ///< base_link to the bottom of the landing gear, m
};

/// What a simulated autopilot interface (MAVROS's, flight_modes.h) saw and did: it goes to
/// outcome.json's `autopilot_events` and `autopilot`.
struct AutopilotEvent {
  double t_s = 0;
  std::string text;  ///< a mode change, a service call and its answer
};
struct AutopilotReport {
  std::string interface = "mavros";
  std::vector<AutopilotEvent> events;
  /// How the motors stopped: "" (they did not), "disarm_command" (cmd/command or cmd/arming),
  /// "land_detector" (AUTO.LAND on the deck).
  std::string motors_stopped_by;
  std::optional<double> disarm_true_height_m;  ///< the gear above the deck then (ground truth), m
  long offboard_setpoints = 0;                 ///< setpoint_raw messages received
  long offboard_setpoints_ignored = 0;         ///< of those, outside OFFBOARD (not followed)
  long offboard_setpoints_followed_outside_offboard = 0;  ///< always 0: the model's guarantee
  /// The largest distance of an ignored setpoint's position from the vehicle's estimate (from a
  /// short grace after leaving OFFBOARD on), m: how well the sender held the vehicle where it was
  /// while not in control.
  double max_ignored_setpoint_offset_m = 0;
  double time_outside_offboard_s = 0;  ///< after the first OFFBOARD, armed, s
};

class Pilot {
 public:
  virtual ~Pilot() = default;
  /// One control step. Never fed ground truth.
  virtual Setpoint step(const SensorFrame& in) = 0;
  /// The current state, lower case (`initialization`, `holding`, `descending`, ...).
  virtual std::string stateName() const = 0;
  /// How many times the landing was aborted so far.
  virtual int aborts() const = 0;
  /// The pilot's logged state switches so far, one line each ("t s: from -> to: reason"); they go
  /// to outcome.json's `transitions`. Empty for a pilot that logs none.
  virtual std::vector<std::string> transitions() const { return {}; }
  /// The simulated autopilot interface's report, for a pilot behind one (none by default).
  virtual std::optional<AutopilotReport> autopilotReport() const { return std::nullopt; }
};

using PilotFactory = std::function<std::unique_ptr<Pilot>(const PilotContext&)>;

/// \brief A placeholder pilot of the simulation layer, NOT the library's landing system.
///
/// Flies the mission's geometry (takeoff, climb, cruise, descend, land) on the state estimate,
/// goes over the announced pad position (vessel GPS, low-pass filtered), descends at a constant
/// rate and cuts the motors when the median of the last rangefinder readings says the gear is at
/// the deck. It does not look at the images. It exists so that the simulator, its outputs and
/// campaigns run end to end before the library's pilot is integrated; its landing figures say
/// nothing about deckland's.
class ScriptedPilot : public Pilot {
 public:
  /// Reads the mission of ctx.scenario (throws InputError on a malformed mission).
  explicit ScriptedPilot(const PilotContext& ctx);
  Setpoint step(const SensorFrame& in) override;
  std::string stateName() const override { return state_; }
  int aborts() const override { return 0; }

  struct Task {
    std::string kind;  ///< takeoff, climb, cruise, descend, land
    std::vector<double> args;
  };
  const std::vector<Task>& tasks() const { return tasks_; }

 private:
  PilotContext ctx_;
  std::vector<Task> tasks_;
  std::size_t task_ = 0;
  bool task_started_ = false;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d cruise_from_ = Eigen::Vector3d::Zero();
  double task_t0_ = 0;
  std::string state_ = "initialization";
  std::optional<Eigen::Vector2d> pad_filtered_;
  Eigen::Vector2d pad_velocity_ = Eigen::Vector2d::Zero();
  double last_pad_stamp_ = -1;
  std::vector<double> ranges_;  ///< the last good readings
  bool cut_ = false;
};

/// Read a mission file's tasks (the format of docs/architecture.md), for ScriptedPilot.
std::vector<ScriptedPilot::Task> readMissionTasks(const std::string& path);

}  // namespace deckland::sim
