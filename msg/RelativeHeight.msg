# Height of the rangefinder above the deck and its rate, from deckland's range Kalman filter
# (the paper's eq. (2)). header.stamp is the time of the estimate.
Header header
float64 height_m                 # relative height, m (positive: quad above deck)
float64 vertical_velocity_mps    # d(height)/dt, m/s (negative while closing in)
float64 height_variance_m2
float64 velocity_variance_m2ps2
bool valid                       # false until the filter has converged or after a reset
bool stale                       # true when no good range arrived within the timeout
# The filtered height at the last accepted reading, not predicted forward to header.stamp, m;
# NaN when not given. The motor cut needs it under the cut height too (docs/guidance.md).
float64 reading_height_m
# The time whose relative velocity vertical_velocity_mps is: the last reading's capture stamp
# (plain filter) or header.stamp (latency compensation). Zero when not given: header.stamp.
time velocity_stamp
