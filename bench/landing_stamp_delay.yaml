# config/landing.yaml for bench/navigation_gps.yaml: its estimates are stamped on arrival, 50 ms
# late (state_estimate.delay_s there); every other key at its default.
state_estimate:
  stamp_delay_s: 0.05
