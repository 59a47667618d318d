// deckland/PadDetectorNodelet: pad_detector in a nodelet manager, next to a camera driver nodelet,
// so that images reach the detector as shared pointers (zero copy). Same class, topics and
// parameters as the pad_detector node (deckland_ros/pad_detector.h).
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>

#include <memory>

#include "deckland_ros/pad_detector.h"

namespace deckland_ros {

class PadDetectorNodelet : public nodelet::Nodelet {
 private:
  // Callbacks run on the nodelet's single-threaded queue (getNodeHandle), one at a time, as in the
  // node. A bad parameter throws: the manager logs "Failed to initialize nodelet" with the reason.
  void onInit() override {
    try {
      detector_ = std::make_unique<PadDetector>(getNodeHandle(), getPrivateNodeHandle(), getName());
    } catch (const std::exception& e) {
      NODELET_FATAL("pad_detector: %s", e.what());
      throw;
    }
  }

  std::unique_ptr<PadDetector> detector_;
};

}  // namespace deckland_ros

PLUGINLIB_EXPORT_CLASS(deckland_ros::PadDetectorNodelet, nodelet::Nodelet)
