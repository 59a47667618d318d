# The paper's simulated landing (Sec. III): a Pierson-Moskowitz sea for a 7 m/s wind kept to
# 0.4-1.3 rad/s, 0.5 m of heave peak to peak, the 70 cm x 70 cm pad, the vessel at rest.
# Every key not given takes its default (docs/simulation.md).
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
pad: ../pad.yaml
camera: ../camera.yaml
camera_rate_hz: 30
rangefinder: {rate_hz: 30, noise_m: 0.01, min_m: 0.02, max_m: 4.0, spike_prob: 0.0, dropout_prob: 0.0}
quad:
  start: [-6.0, 4.0, 0.0]
mission: ../land.mission
