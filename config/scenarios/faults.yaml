# Sensor faults and weather: rangefinder spikes and dropouts, camera frame drops and a 2 s
# occlusion, 50 ms latency of camera and rangefinder data, wind gusts; the GPS-like state estimate.
rangefinder: {rate_hz: 30, noise_m: 0.02, min_m: 0.02, max_m: 4.0, spike_prob: 0.05, dropout_prob: 0.05}
state_estimate:
  model: gps
faults:
  camera_drop_prob: 0.1
  occlusions_s: [[40.0, 42.0]]
  latency_s: 0.05
  gust_mps: 1.0
  wind_mps: [1.0, 0.5]
pad: ../pad.yaml
camera: ../camera.yaml
mission: ../land.mission
