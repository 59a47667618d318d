# Height of the rangefinder above the deck and its rate, from deckland's range Kalman filter
# (the paper's eq. (2)). header.stamp is the time of the estimate.
Header header
float64 height_m                 # relative height, m (positive: quad above deck)
float64 vertical_velocity_mps    # d(height)/dt, m/s (negative while closing in)
float64 height_variance_m2
float64 velocity_variance_m2ps2
bool valid                       # false until the filter has converged or after a reset
bool stale                       # true when no good range arrived within the timeout
