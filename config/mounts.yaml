# Where the sensors sit on base_link (FLU): static tf transforms published by the sensor_mounts node.
# xyz in metres, rpy = fixed-axis roll, pitch, yaw in radians (R = Rz(yaw) Ry(pitch) Rx(roll)).
# The downward camera's optical frame (REP-103: z forward, x right, y down in the image) looks
# along the body's -z with the top of the image towards the nose: rpy = [pi, 0, -pi/2].
# The rangefinder sits 0.10 m above the bottom of the landing gear (gear 0.12 m below base_link):
# it reads about 0.10 m, the paper's motor-cut threshold, when the gear touches the deck.
# These are the simulator's defaults (config/scenarios/*.yaml camera_sim / rangefinder.position_b).
mounts:
  - {frame: camera_optical, xyz: [0.0, 0.0, -0.06], rpy: [3.141592653589793, 0.0, -1.5707963267948966]}
  - {frame: rangefinder, xyz: [0.0, 0.0, -0.02], rpy: [0.0, 1.5707963267948966, 0.0]}  # x along the beam (down), as sensor_msgs/Range
