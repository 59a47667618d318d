# The paper's simulated landing (config/scenarios/paper.yaml: same sea, vessel, sensors and
# mission) with the autopilot's navigation estimate at the realistic values of an EKF fed by GPS:
# the gps model's white noise (5 cm, 5 cm/s) and wandering bias (0.5 m, 30 s), a 50 ms delay,
# half a GPS glitch per minute (a 1 m jump absorbed over 3 s, rejected over 5 s), 0.3 m of
# barometric height drift (100 s) and a per-run attitude bias of 0.5 deg (roll, pitch) and 2 deg
# (yaw). The autopilot controls on this estimate; the pilot receives it.
seed: 1
time_limit_s: 240
sea:
  wind_speed_mps: 7.0
  band_radps: [0.4, 1.3]
  heave_peak_to_peak_m: 0.5
  roll_amplitude_deg: 3.0
  pitch_amplitude_deg: 3.0
vessel:
  speed_mps: 0.0
  heading_deg: 0.0
  pad_start: [0.0, 0.0]
  deck_height_m: 0.5
pad: ../config/pad.yaml
camera: ../config/camera.yaml
camera_rate_hz: 30
rangefinder: {rate_hz: 30, noise_m: 0.01, min_m: 0.02, max_m: 4.0, spike_prob: 0.0, dropout_prob: 0.0}
state_estimate:
  model: gps
  delay_s: 0.05
  glitch_rate_per_min: 0.5
  glitch_m: 1.0
  glitch_absorb_s: 3.0
  glitch_recover_s: 5.0
  baro_drift_m: 0.3
  baro_tau_s: 100.0
  attitude_bias_deg: 0.5
  yaw_bias_deg: 2.0
quad:
  start: [-6.0, 4.0, 0.0]
mission: ../config/land.mission
