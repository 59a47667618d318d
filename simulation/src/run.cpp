#include "deckland_sim/run.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "deckland/perception/camera_model.h"
#include "deckland/landing_pipeline.h"
#include "deckland/perception/pad_layout.h"
#include "deckland/perception/tag_detector.h"
#include "deckland_sim/distortion_map.h"
#include "deckland_sim/navigation.h"
#include "deckland_sim/renderer.h"
#include "deckland_sim/sea.h"
#include "deckland_sim/sensors.h"
#include "deckland_sim/world.h"

namespace deckland::sim {
namespace fs = std::filesystem;

const std::vector<std::string>& outcomeStateNames() {
  static const std::vector<std::string> names{"initialization", "inspection", "holding",
                                              "descending",     "ascending",  "compensation",
                                              "landing"};
  return names;
}

PilotFactory scriptedPilotFactory() {
  return [](const PilotContext& ctx) { return std::make_unique<ScriptedPilot>(ctx); };
}

void writeFileAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

namespace {

// The files of a run but its outcome: trajectory, camera frames, plots.
void removeRunFiles(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool frame = name.rfind("frame_", 0) == 0 && e.path().extension() == ".png";
    if (frame || name == "trajectory.csv" || name == "height.png" || name == "track.png" ||
        name == "states.png" || name == "plots.log")
      fs::remove(e.path());
  }
}

// Event clock on integer physics steps: a sensor of rate r fires at steps round(k * rate_step).
class Ticker {
 public:
  Ticker(double rate_hz, double dt) : period_(1.0 / rate_hz), dt_(dt) {}
  bool due(long step) {
    if (step * dt_ + 0.5 * dt_ >= next_) {
      next_ += period_;
      return true;
    }
    return false;
  }

 private:
  double period_, dt_, next_ = 0;
};

nlohmann::json optNum(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

double yawOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace

std::string outcomeJson(const Outcome& o) {
  nlohmann::ordered_json j;
  j["landed"] = o.landed;
  j["unsafe"] = o.unsafe;
  j["touchdown_error_m"] = optNum(o.touchdown_error_m);
  j["touchdown_rel_vz_mps"] = optNum(o.touchdown_rel_vz_mps);
  j["touchdown_deck_tilt_deg"] = optNum(o.touchdown_deck_tilt_deg);
  j["time_to_land_s"] = optNum(o.time_to_land_s);
  j["aborts"] = o.aborts;
  nlohmann::ordered_json st;
  for (const std::string& n : outcomeStateNames()) st[n] = o.states.count(n) ? o.states.at(n) : 0.0;
  for (const auto& kv : o.states)
    if (!st.contains(kv.first)) st[kv.first] = kv.second;
  j["states"] = st;
  j["sim_time_s"] = o.sim_time_s;
  j["wall_time_s"] = o.wall_time_s;
  j["real_time_factor"] = o.wall_time_s > 0 ? o.sim_time_s / o.wall_time_s : 0.0;
  j["seed"] = o.seed;
  j["scenario"] = o.scenario;
  j["end_reason"] = o.end_reason;
  j["final_state"] = o.final_state;
  j["final_height_above_deck_m"] = o.final_height_above_deck_m;
  j["final_distance_from_pad_m"] = o.final_distance_from_pad_m;
  j["problems"] = o.problems;
  j["transitions"] = o.transitions;
  j["touchdown_time_s"] = optNum(o.touchdown_time_s);
  j["landing_start_s"] = o.landing_start_s;
  j["cut_true_height_m"] = optNum(o.cut_true_height_m);
  nlohmann::ordered_json c;
  c["touched_deck"] = o.touched_deck;
  c["error_m"] = o.touched_deck ? nlohmann::json(o.contact_error_m) : nlohmann::json(nullptr);
  c["rel_vz_mps"] = o.touched_deck ? nlohmann::json(o.contact_rel_vz_mps) : nlohmann::json(nullptr);
  c["deck_tilt_deg"] =
      o.touched_deck ? nlohmann::json(o.contact_deck_tilt_deg) : nlohmann::json(nullptr);
  j["first_contact"] = c;
  j["frames_rendered"] = o.frames_rendered;
  j["frames_delivered"] = o.frames_delivered;
  j["ranges_delivered"] = o.ranges_delivered;
  j["pad_half_size_m"] = {o.pad_half_size_m.x(), o.pad_half_size_m.y()};
  if (o.autopilot) {
    const AutopilotReport& a = *o.autopilot;
    nlohmann::ordered_json events = nlohmann::json::array();
    for (const AutopilotEvent& e : a.events) events.push_back({{"t_s", e.t_s}, {"text", e.text}});
    j["autopilot_events"] = events;
    nlohmann::ordered_json r;
    r["interface"] = a.interface;
    r["motors_stopped_by"] =
        a.motors_stopped_by.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.motors_stopped_by);
    r["motor_cut_by_disarm_command"] = a.motors_stopped_by == "disarm_command";
    r["disarm_true_height_m"] = optNum(a.disarm_true_height_m);
    r["offboard_setpoints"] = a.offboard_setpoints;
    r["offboard_setpoints_ignored"] = a.offboard_setpoints_ignored;
    r["offboard_setpoints_followed_outside_offboard"] =
        a.offboard_setpoints_followed_outside_offboard;
    r["max_ignored_setpoint_offset_m"] = a.max_ignored_setpoint_offset_m;
    r["time_outside_offboard_s"] = a.time_outside_offboard_s;
    j["autopilot"] = r;
  }
  return j.dump(2) + "\n";
}

void prepareSharedTables(const Scenario& sc) {
  try {
    if (sc.render) distortionMap(loadCameraModel(sc.camera));
    TagDetector::prepareFamily(loadPadLayout(sc.pad).family);
  } catch (const std::exception&) {
    // Each run fails with the error.
  }
}

Outcome runLanding(const Scenario& sc, const PilotFactory& make_pilot, const RunOptions& opt) {
  const auto wall0 = std::chrono::steady_clock::now();
  Outcome out;
  out.seed = sc.seed;
  out.scenario = sc.source;
  const PadLayout pad = loadPadLayout(sc.pad);
  const CameraModel camera = loadCameraModel(sc.camera);
  Eigen::Vector2d pad_half = pad.size_m / 2;
  if (pad_half.minCoeff() <= 0) {
    pad_half.setZero();
    for (const TagSpec& t : pad.tags)
      for (const Eigen::Vector3d& c : t.cornersInPad())
        pad_half = pad_half.cwiseMax(c.head<2>().cwiseAbs());
  }
  out.pad_half_size_m = pad_half;
  // Each model draws from its own stream of the seed (the World's turbulence: kTurbulenceStream).
  SeaMotion sea(sc.sea, sc.vessel, sc.time_limit_s + 10, streamSeed(sc.seed, 1));
  World world(sc, sea, pad_half);
  Rangefinder rangefinder(sc.rangefinder, streamSeed(sc.seed, 2));
  NavigationModel navigation(sc.state_estimate, streamSeed(sc.seed, 3));
  VesselGps gps(sc.vessel, streamSeed(sc.seed, 4));
  std::mt19937_64 fault_rng(streamSeed(sc.seed, 5));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Accelerometer accelerometer(sc.imu, streamSeed(sc.seed, 7));
  double glitch_from_s = -1;  // faults.range_glitch_*: when the glitch started
  bool glitch_armed = false;
  double echo_from_s = -1;  // faults.false_echo_*: when the false echo starts
  bool echo_armed = false;

  // Camera mounting (deckland::downwardCameraMount): optical z along the body's -z, image top
  // towards the body's +x.
  PilotContext ctx;
  ctx.scenario = &sc;
  ctx.pad = pad;
  ctx.camera = camera;
  ctx.bMc = downwardCameraMount(sc.camera_sim.position_b);
  ctx.rangefinder_b = sc.rangefinder.position_b;
  ctx.gear_depth_m = QuadGeometry::kGearDepth_m;
  std::unique_ptr<Pilot> pilot = make_pilot(ctx);

  std::unique_ptr<Renderer> renderer;
  if (sc.render) {
    RenderOptions ro;
    ro.deck_size_m = sc.vessel.deck_size_m;
    ro.noise_std = sc.camera_sim.noise_std;
    ro.blur_sigma_px = sc.camera_sim.blur_sigma_px;
    ro.seed = streamSeed(sc.seed, 6);
    renderer = std::make_unique<Renderer>(camera, pad, ro);
  }

  const bool writing = !opt.out_dir.empty();
  if (writing) fs::create_directories(opt.out_dir);
  std::ofstream csv;
  const bool trajectory = opt.write_trajectory && opt.keep != Keep::outcome;
  if (writing && trajectory) {
    csv.open(opt.out_dir + "/trajectory.csv.tmp");
    csv << "t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,roll_deg,pitch_deg,yaw_deg,gear_z_m,"
           "deck_x_m,deck_y_m,deck_z_m,deck_roll_deg,deck_pitch_deg,sp_x_m,sp_y_m,sp_z_m,"
           "est_x_m,est_y_m,est_z_m,range_m,pad_gps_x_m,pad_gps_y_m,state,motors_cut\n";
    csv << std::setprecision(6) << std::fixed;
  }
  int frames_to_save = opt.save_frames >= 0 ? opt.save_frames : sc.camera_sim.save_frames;
  if (opt.keep == Keep::outcome) frames_to_save = 0;
  const std::vector<double> save_heights{4.0, 2.5, 1.5, 1.0, 0.6, 0.35, 0.2, 0.1};
  std::size_t next_save = 0;

  const double dt = world.dt();
  Ticker control(sc.control_rate_hz, dt), cam_tick(sc.camera_sim.rate_hz, dt),
      range_tick(sc.rangefinder.rate_hz, dt), state_tick(sc.state_estimate.rate_hz, dt),
      gps_tick(sc.vessel.gps_rate_hz, dt), imu_tick(sc.imu.rate_hz, dt),
      thrust_tick(sc.imu.thrust_rate_hz, dt);
  std::vector<ImuSample> imu_pending;
  std::vector<ThrustSample> thrust_pending;
  std::deque<std::pair<double, CameraFrame>> cam_queue;     // (delivery time, frame)
  std::deque<std::pair<double, RangeReading>> range_queue;  // (delivery time, reading)
  SensorFrame in;
  Setpoint sp;
  sp.position_w = world.truth().quad.position_w;
  sp.yaw_rad = sc.quad.start_yaw_deg * M_PI / 180;
  double last_range = -1;
  std::optional<AnnouncedPad> last_gps;
  double cut_time = -1;
  std::string state = "initialization";
  auto cast = [&world](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return world.rayHit(a, b);
  };
  const long steps = static_cast<long>(std::ceil(sc.time_limit_s / dt));
  std::string end = "time_limit";
  long i = 0;
  for (; i < steps; ++i) {
    const double t = i * dt;
    const WorldTruth truth = world.truth();
    Eigen::Isometry3d wMb = Eigen::Isometry3d::Identity();
    wMb.linear() = truth.quad.q_wb.toRotationMatrix();
    wMb.translation() = truth.quad.position_w;
    // The autopilot's navigation estimate, every physics step (the autopilot controls on it); the
    // pilot receives it at its rate.
    const bool state_due = state_tick.due(i);
    navigation.step(t, truth.quad, state_due);
    if (state_due) in.state = navigation.vehicleState();
    if (gps_tick.due(i)) last_gps = gps.measure(t, truth.deck);
    if (imu_tick.due(i)) imu_pending.push_back(accelerometer.measure(t, truth.quad));
    if (thrust_tick.due(i)) thrust_pending.push_back({t, world.autopilot().thrustRatio()});
    std::optional<RangeReading> pinged;
    if (range_tick.due(i)) pinged = rangefinder.ping(t, wMb, cast);  // none within its cycle
    if (pinged) {
      RangeReading r = *pinged;
      for (const auto& w : sc.faults.range_dropouts_s)
        if (t >= w[0] && t < w[1]) r.range_m = rangefinder.noEchoValue();
      if (sc.faults.range_glitch_below_m > 0) {
        if (glitch_from_s < 0) {
          // Armed once the quad has flown higher than twice the trigger (not at take-off).
          const double true_range = rangefinder.trueRange(wMb, cast);
          if (true_range > 2.0 * sc.faults.range_glitch_below_m) glitch_armed = true;
          if (glitch_armed && true_range >= 0 && true_range < sc.faults.range_glitch_below_m)
            glitch_from_s = t;
        }
        if (glitch_from_s >= 0 && t < glitch_from_s + sc.faults.range_glitch_s) {
          // The echo of an object above the deck: the reading falls short by an offset that
          // grows over range_glitch_ramp_s (the object comes under the beam), slowly enough for
          // the range filter to follow it.
          const double ramp =
              sc.faults.range_glitch_ramp_s > 0
                  ? std::min(1.0, (t - glitch_from_s) / sc.faults.range_glitch_ramp_s)
                  : 1.0;
          if (r.range_m > sc.rangefinder.min_m && r.range_m < sc.rangefinder.max_m)
            r.range_m = std::max(sc.rangefinder.min_m, r.range_m - ramp * sc.faults.range_glitch_m);
        }
      }
      const FaultsConfig& f = sc.faults;
      if (f.false_echo_m > 0) {
        const double true_range = rangefinder.trueRange(wMb, cast);
        if (echo_from_s < 0) {
          bool fire = false;
          if (!f.false_echo_state.empty()) {
            fire = state == f.false_echo_state;  // the pilot's state at its last step
          } else if (f.false_echo_at_s >= 0) {
            fire = t >= f.false_echo_at_s;
          } else {  // armed once the quad has flown higher than twice the trigger, as the glitch
            if (true_range > 2.0 * f.false_echo_below_m) echo_armed = true;
            fire = echo_armed && true_range >= 0 && true_range < f.false_echo_below_m;
          }
          if (fire) echo_from_s = t + f.false_echo_delay_s;
        }
        // The echo keeps the reading's noise and spikes; a reading without echo stays one.
        if (echo_from_s >= 0 && t >= echo_from_s && t < echo_from_s + f.false_echo_s &&
            true_range >= 0 && r.range_m > sc.rangefinder.min_m &&
            r.range_m < sc.rangefinder.max_m) {
          if (f.false_echo_from == "fixed") {
            r.range_m = std::clamp(f.false_echo_m + (r.range_m - true_range), sc.rangefinder.min_m,
                                   sc.rangefinder.max_m);
          } else if (r.range_m - f.false_echo_m > sc.rangefinder.min_m) {
            r.range_m -= f.false_echo_m;  // an object false_echo_m above the deck, under the beam
          }
        }
      }
      last_range = r.range_m;
      range_queue.emplace_back(t + sc.faults.latency_s, r);
    }
    if (cam_tick.due(i) && renderer) {
      const bool dropped = u01(fault_rng) < sc.faults.camera_drop_prob;
      bool occluded = false;
      for (const auto& w : sc.faults.occlusions_s) occluded = occluded || (t >= w[0] && t < w[1]);
      CameraFrame f;
      f.stamp_s = t;
      f.image = renderer->render(wMb * ctx.bMc, truth.deck.wMd);
      ++out.frames_rendered;
      const double h =
          (truth.deck.wMd.inverse() * truth.quad.position_w).z() - QuadGeometry::kGearDepth_m;
      if (writing && frames_to_save > 0 && next_save < save_heights.size() &&
          h < save_heights[next_save] &&
          (truth.quad.position_w.head<2>() - truth.deck.wMd.translation().head<2>()).norm() < 3.0) {
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%07.3fs_h%.2fm.png", t, h);
        writePng(opt.out_dir + name, f.image);
        --frames_to_save;
        while (next_save < save_heights.size() && h < save_heights[next_save]) ++next_save;
      }
      if (!dropped && !occluded) cam_queue.emplace_back(t + sc.faults.latency_s, std::move(f));
    }
    if (control.due(i)) {
      if (opt.on_truth) opt.on_truth(truth);
      in.t_s = t;
      in.images.clear();
      in.ranges.clear();
      while (!cam_queue.empty() && cam_queue.front().first <= t + 1e-9) {
        in.images.push_back(std::move(cam_queue.front().second));
        cam_queue.pop_front();
      }
      while (!range_queue.empty() && range_queue.front().first <= t + 1e-9) {
        in.ranges.push_back(range_queue.front().second);
        range_queue.pop_front();
      }
      in.announced_pad = last_gps;
      in.imu.swap(imu_pending);
      imu_pending.clear();
      in.thrust.swap(thrust_pending);
      thrust_pending.clear();
      out.frames_delivered += static_cast<int>(in.images.size());
      out.ranges_delivered += static_cast<int>(in.ranges.size());
      sp = pilot->step(in);
      state = pilot->stateName();
      if (out.landing_start_s < 0 && state != "initialization") out.landing_start_s = t;
      if (sp.motor_cut && cut_time < 0) {
        cut_time = t;
        out.cut_true_height_m =
            (truth.deck.wMd.inverse() * truth.quad.position_w).z() - QuadGeometry::kGearDepth_m;
      }
      if (csv.is_open()) {
        const Eigen::Matrix3d R = truth.quad.q_wb.toRotationMatrix();
        const double roll = std::atan2(R(2, 1), R(2, 2)) * 180 / M_PI;
        const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0)) * 180 / M_PI;
        const Eigen::Vector3d d = truth.deck.wMd.translation();
        csv << t << ',' << truth.quad.position_w.x() << ',' << truth.quad.position_w.y() << ','
            << truth.quad.position_w.z() << ',' << truth.quad.velocity_w.x() << ','
            << truth.quad.velocity_w.y() << ',' << truth.quad.velocity_w.z() << ',' << roll << ','
            << pitch << ',' << yawOf(truth.quad.q_wb) * 180 / M_PI << ','
            << truth.quad.position_w.z() - QuadGeometry::kGearDepth_m * R(2, 2) << ',' << d.x()
            << ',' << d.y() << ',' << d.z() << ',' << truth.deck.roll_rad * 180 / M_PI << ','
            << truth.deck.pitch_rad * 180 / M_PI << ',' << sp.position_w.x() << ','
            << sp.position_w.y() << ',' << sp.position_w.z() << ',' << in.state.position_w.x()
            << ',' << in.state.position_w.y() << ',' << in.state.position_w.z() << ',' << last_range
            << ',' << (last_gps ? last_gps->position_w.x() : NAN) << ','
            << (last_gps ? last_gps->position_w.y() : NAN) << ',' << state << ','
            << (world.autopilot().motorsCut() ? 1 : 0) << '\n';
      }
    }
    // The autopilot (PX4's stand-in) controls on its navigation estimate, as PX4 does on its EKF's
    // output: where that estimate is off, so is the vehicle.
    world.step(sp, navigation.estimate());
    out.states[state] += dt;  // time in the state the pilot reported last
    const ContactReport& c = world.contacts();
    if (c.first_problem_time_s >= 0 && world.time() > c.first_problem_time_s + 1.0) {
      end = "unsafe";
      ++i;
      break;
    }
    if (cut_time >= 0 && world.time() > cut_time + 3.0) {
      end = "motors_cut";
      ++i;
      break;
    }
  }
  out.sim_time_s = world.time();
  out.final_state = state;
  {
    const WorldTruth end_truth = world.truth();
    const Eigen::Vector3d pd =
        end_truth.deck.wMd.inverse() * end_truth.quad.position_w;  // body in the deck frame
    out.final_height_above_deck_m = pd.z() - QuadGeometry::kGearDepth_m;
    out.final_distance_from_pad_m = pd.head<2>().norm();
  }
  const ContactReport& c = world.contacts();
  out.touched_deck = c.touched_deck;
  out.contact_error_m = c.touchdown_error_m;
  out.contact_rel_vz_mps = c.touchdown_rel_vz_mps;
  out.contact_deck_tilt_deg = c.touchdown_deck_tilt_deg;
  if (c.touchdown_off_pad) out.problems.push_back("touched the deck off the pad");
  if (c.hard_contact) out.problems.push_back("a part other than the landing gear touched the deck");
  if (c.tipped) out.problems.push_back("tipped over on the deck");
  if (c.hit_sea) out.problems.push_back("fell into the sea");
  if (c.touched_deck && std::abs(c.touchdown_rel_vz_mps) > opt.limits.max_touchdown_speed_mps)
    out.problems.push_back("touchdown too fast");
  if (world.autopilot().motorsCut() && !c.on_deck_now && out.problems.empty())
    out.problems.push_back("motors cut while not on the deck");
  out.unsafe = !out.problems.empty();
  out.landed = !out.unsafe && world.autopilot().motorsCut() && c.on_deck_now;
  if (out.landed) {
    out.touchdown_error_m = c.touchdown_error_m;
    out.touchdown_rel_vz_mps = c.touchdown_rel_vz_mps;
    out.touchdown_deck_tilt_deg = c.touchdown_deck_tilt_deg;
    out.touchdown_time_s = c.touchdown_time_s;
    out.time_to_land_s = c.touchdown_time_s - std::max(0.0, out.landing_start_s);
  }
  out.end_reason = out.landed ? "landed" : out.unsafe ? "unsafe" : end;
  out.aborts = pilot->aborts();
  out.transitions = pilot->transitions();
  out.autopilot = pilot->autopilotReport();
  for (const std::string& n : outcomeStateNames()) out.states.emplace(n, 0.0);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (writing) {
    if (csv.is_open()) {
      csv.close();
      fs::rename(opt.out_dir + "/trajectory.csv.tmp", opt.out_dir + "/trajectory.csv");
    }
    // outcome.json last: its presence means the run is complete (campaign --resume).
    const std::string json = outcomeJson(out);
    if (opt.plots && trajectory) {
      writeFileAtomic(opt.out_dir + "/outcome.partial.json", json);
      const std::string cmd = "/usr/bin/python3 '" + scriptsDir() + "/plot_run.py' '" +
                              opt.out_dir + "' > '" + opt.out_dir + "/plots.log' 2>&1";
      if (std::system(cmd.c_str()) != 0)
        std::fprintf(stderr, "deckland_sim: plotting failed, see %s/plots.log\n",
                     opt.out_dir.c_str());
      fs::remove(opt.out_dir + "/outcome.partial.json");
    }
    if (opt.keep == Keep::failed && out.landed && !out.unsafe) removeRunFiles(opt.out_dir);
    writeFileAtomic(opt.out_dir + "/outcome.json", json);
  }
  return out;
}

}  // namespace deckland::sim
