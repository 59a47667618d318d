# The pad lost on a vessel under way (the search that knows where to look): 2 m/s,
# turning at 2 deg/s (a circle of 57 m radius), and no image for 5 s from 41 s on, while the
# vehicle tracks the pad (on this mission it first sees the pad at 30-33 s; at 41 s it is
# descending in 39 of seeds 1-40, in compensation in one). The pad is lost and must be found again
# by ascending (6 s) and then inspection; in 5 s the vessel sails 10 m on. The time limit bounds
# the runs that never find it.
time_limit_s: 150
vessel:
  speed_mps: 2.0
  heading_deg: 30.0
  turn_rate_dps: 2.0
  pad_start: [0.0, 0.0]
  gps_noise_m: 1.0
  gps_rate_hz: 5.0
faults:
  occlusions_s: [[41.0, 46.0]]
pad: ../pad.yaml
camera: ../camera.yaml
mission: ../land.mission
