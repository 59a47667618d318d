# The paper's real landing pad: the simulated pad of pad.yaml plus four more tags (Sec. III-B,
# "we add four more tags ... to increase the robustness and the accuracy"). The four added tags
# (0.12 m) sit between the large ones, on the edges' midpoints, and are seen from 0.3 m to ~2.4 m.
family: tag36h11
size: [0.70, 0.70]
tags:
  - {id: 0, size: 0.20, position: [ 0.21,  0.21, 0.0]}
  - {id: 1, size: 0.20, position: [-0.21,  0.21, 0.0]}
  - {id: 2, size: 0.20, position: [-0.21, -0.21, 0.0]}
  - {id: 3, size: 0.20, position: [ 0.21, -0.21, 0.0]}
  - {id: 4, size: 0.10, position: [ 0.00,  0.00, 0.0]}
  - {id: 5, size: 0.12, position: [ 0.21,  0.00, 0.0]}
  - {id: 6, size: 0.12, position: [ 0.00,  0.21, 0.0]}
  - {id: 7, size: 0.12, position: [-0.21,  0.00, 0.0]}
  - {id: 8, size: 0.12, position: [ 0.00, -0.21, 0.0]}
