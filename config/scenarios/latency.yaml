# The paper's simulated landing (paper.yaml, same sea, vessel, sensors and mission) with every
# camera frame and rangefinder reading delivered 150 ms after its capture: the latency the library
# compensates (docs/results.md, "Latency compensation"). Every key not given takes its default.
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
faults:
  latency_s: 0.15
pad: ../pad.yaml
camera: ../camera.yaml
camera_rate_hz: 30
rangefinder: {rate_hz: 30, noise_m: 0.01, min_m: 0.02, max_m: 4.0, spike_prob: 0.0, dropout_prob: 0.0}
quad:
  start: [-6.0, 4.0, 0.0]
mission: ../land.mission
