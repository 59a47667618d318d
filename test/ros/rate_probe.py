#!/usr/bin/env python3
"""Counts the closed loop's messages and writes their rates (Hz of their header stamps, sim time) as JSON
at shutdown."""
import json
import sys

import rospy
from deckland.msg import LandingStatus, PadDetection, RelativeHeight
from geometry_msgs.msg import PoseStamped, PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Image, Range

TOPICS = {"image": Image, "range": Range, "odometry": Odometry, "pad_detection": PadDetection,
          "pad_pose": PoseWithCovarianceStamped, "relative_height": RelativeHeight,
          "setpoint": PoseStamped, "state": LandingStatus, "ground_truth/base_link": PoseStamped,
          "ground_truth/pad": PoseStamped}


def main():
    rospy.init_node("rate_probe")
    out = rospy.get_param("~out")
    stamps = {name: [] for name in TOPICS}
    for name, kind in TOPICS.items():
        # header stamps (sim time): the probe's own clock may still read 0 at the first message
        rospy.Subscriber(name, kind, lambda m, n=name: stamps[n].append(m.header.stamp.to_sec()), queue_size=100)

    def write():
        rates = {}
        for name, ts in stamps.items():
            span = ts[-1] - ts[0] if len(ts) > 1 else 0.0
            rates[name] = (len(ts) - 1) / span if span > 0 else 0.0
        with open(out, "w") as f:
            json.dump({"rates_hz": rates, "counts": {n: len(t) for n, t in stamps.items()}}, f)

    rospy.on_shutdown(write)
    rospy.spin()


if __name__ == "__main__":
    sys.exit(main())
