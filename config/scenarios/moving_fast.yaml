# The vessel under way at 2 m/s (pad motion): the pad moves in the map frame and its
# announced position (the vessel's GPS, metre-level noise at 5 Hz) is a live input.
vessel:
  speed_mps: 2.0
  heading_deg: 30.0
  pad_start: [0.0, 0.0]
  gps_noise_m: 1.0
  gps_rate_hz: 5.0
pad: ../pad.yaml
camera: ../camera.yaml
mission: ../land.mission
