# Sensor faults and weather: rangefinder spikes and dropouts (5 % of the readings, and no echo at
# all for 1 s during the final descent), camera frame drops and a 2 s occlusion during the
# compensation phase (which runs from about 20.3 s to 22.7 s on the paper's sea and mission), 50 ms
# latency of camera and rangefinder data, wind and gusts; the GPS-like state estimate.
rangefinder: {rate_hz: 30, noise_m: 0.02, min_m: 0.02, max_m: 4.0, spike_prob: 0.05, dropout_prob: 0.05}
state_estimate:
  model: gps
faults:
  camera_drop_prob: 0.1
  occlusions_s: [[20.5, 22.5]]
  range_dropouts_s: [[23.0, 24.0]]
  latency_s: 0.05
  gust_mps: 1.0
  wind_mps: [1.0, 0.5]
pad: ../pad.yaml
camera: ../camera.yaml
mission: ../land.mission
