# The vessel under way at 2 m/s and turning at 3 deg/s (a circle of 38 m radius, a full turn in
# 2 min; pad motion): the pad's heading, yaw and velocity turn, its GPS follows.
vessel:
  speed_mps: 2.0
  heading_deg: 30.0
  turn_rate_dps: 3.0
  pad_start: [0.0, 0.0]
  gps_noise_m: 1.0
  gps_rate_hz: 5.0
pad: ../pad.yaml
camera: ../camera.yaml
mission: ../land.mission
