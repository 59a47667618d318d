#pragma once
/// \file
/// \brief Missions: the text format of docs/architecture.md, its strict parser, and the sequencer
/// that flies the tasks through the same setpoint interface as the landing state machine.
///
/// Format: one task a line, `#` starts a comment, blank lines ignored; heights and positions in
/// the world (map) frame, metres; speeds m/s.
///
///     takeoff Z          take off to height Z (only as the first task)
///     climb Z            climb to Z (above the previous task's height)
///     cruise X Y Z V     fly a straight line to (X, Y, Z) at V m/s
///     descend Z          descend to Z (below the previous task's height)
///     land [X Y]         the landing procedure near the approximate pad position (X, Y), or
///                        from where the quad is; the last task
///
/// A malformed file is refused before anything flies, with `file:line: expected ...`.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "deckland/guidance/params.h"
#include "deckland/guidance/state_machine.h"

namespace deckland {

enum class TaskType { kTakeoff, kClimb, kCruise, kDescend, kLand };
/// The task's keyword: takeoff, climb, cruise, descend, land.
const char* toString(TaskType type);

/// One task of a mission.
struct MissionTask {
  TaskType type = TaskType::kTakeoff;
  double z_m = 0.0;  ///< takeoff/climb/descend/cruise: target height, world, m
  Eigen::Vector2d xy_w = Eigen::Vector2d::Zero();  ///< cruise target; land approximate pad, m
  bool has_xy = false;                             ///< land: whether X Y were given
  double speed_mps = 0.0;                          ///< cruise speed, m/s
  int line = 0;                                    ///< 1-based line in the file
};

struct Mission {
  std::string source;  ///< file name (for messages)
  std::vector<MissionTask> tasks;
};

/// Parse mission text; `name` stands for the file name in messages. Throws InputError.
Mission parseMission(const std::string& text, const std::string& name = "<mission>");
/// Read and parse a mission file. Throws InputError (also when it cannot be opened).
Mission loadMission(const std::string& path);

/// What the sequencer asks of the autopilot at one step.
struct MissionOutput {
  Setpoint setpoint;
  std::size_t task_index = 0;  ///< index of the running task (tasks.size() when finished)
  std::string phase;           ///< the task's keyword, or the landing state's name during land
  bool landing = false;        ///< the land task runs: `guidance` holds the state machine's output
  GuidanceOutput guidance;
  bool finished = false;  ///< every task done (landed, or the last non-land task completed)
};

/// Runs a mission's tasks in order, each with its completion condition; `land` hands over to the
/// LandingStateMachine. Call step() at the control rate.
///
/// - takeoff/climb/descend Z: the height setpoint moves to Z at mission.vertical_speed_mps above
///   the task's starting xy; done when |z - Z| <= altitude_tolerance_m and |v| <= settle_speed_mps.
/// - cruise X Y Z V: the setpoint moves along the segment at V (velocity feed-forward V); done when
///   within position_tolerance_m of the target and slower than settle_speed_mps.
/// - land [X Y]: start(); the state machine runs until the motor cut (finished) or for good after
///   giving up.
/// After the last task the last setpoint is held.
class MissionSequencer {
 public:
  /// Throws InputError when the config does not validate or the mission is empty.
  MissionSequencer(Mission mission, const LandingConfig& config);

  MissionOutput step(const GuidanceInput& input);

  /// The approximate pad position is a live input (vessel GPS): it replaces the land task's X Y
  /// and, once landing runs, moves the state machine's initialization target and search centre.
  void setApproximatePad(const Eigen::Vector2d& xy_w);

  /// The autopilot follows the setpoints again after it stopped (LandingStateMachine::
  /// resumeAfterInterruption): the landing resumes from a safe state; the other tasks carry on.
  void resumeAfterInterruption(const std::string& reason);

  const Mission& mission() const { return mission_; }
  const LandingStateMachine& landing() const { return landing_; }
  std::size_t taskIndex() const { return task_; }
  bool finished() const { return task_ >= mission_.tasks.size() || landing_.landed(); }

 private:
  void beginTask(const GuidanceInput& in);

  Mission mission_;
  LandingConfig config_;
  LandingStateMachine landing_;
  std::size_t task_ = 0;
  bool task_started_ = false;
  double last_stamp_s_ = 0.0;
  bool have_stamp_ = false;
  std::optional<Eigen::Vector2d> approx_pad_xy_w_;
  Eigen::Vector3d sp_w_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d start_w_ = Eigen::Vector3d::Zero();
  double yaw_rad_ = 0.0;
  bool have_setpoint_ = false;
};

}  // namespace deckland
