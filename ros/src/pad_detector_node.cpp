// pad_detector: AprilTag pad perception as a node (the class is deckland_ros::PadDetector, shared
// with the nodelet deckland/PadDetectorNodelet; topics in deckland_ros/pad_detector.h).
#include <ros/ros.h>

#include <iostream>

#include "deckland_ros/pad_detector.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "pad_detector");
  try {
    deckland_ros::PadDetector node(ros::NodeHandle(), ros::NodeHandle("~"),
                                   ros::this_node::getName());
    ros::spin();
  } catch (const std::exception& e) {
    // A node that cannot start says why on stderr (rosconsole may not be up yet) and exits 1.
    std::cerr << "pad_detector: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
