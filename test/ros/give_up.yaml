# The paper's scenario, ended 40 s after the landing would have: the landing that gives up
# (test/ros/landing_give_up.yaml) has time to hold after its give-up action.
seed: 1
time_limit_s: 70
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
pad: ../../config/pad.yaml
camera: ../../config/camera.yaml
camera_rate_hz: 30
rangefinder: {rate_hz: 30, noise_m: 0.01, min_m: 0.02, max_m: 4.0, spike_prob: 0.0, dropout_prob: 0.0}
quad:
  start: [-6.0, 4.0, 0.0]
mission: ../../config/land.mission
