# config/landing.yaml's defaults but one attempt of at most 3 s and no second chance: on the
# paper's scenario the landing gives up (test/ros/sim_mavros.sh give_up).
landing:
  max_aborts: 1
  max_attempt_s: 3.0
