<!-- Nodelets of package deckland (exported in package.xml). -->
<library path="lib/libdeckland_nodelets">
  <class name="deckland/PadDetectorNodelet" type="deckland_ros::PadDetectorNodelet"
         base_class_type="nodelet::Nodelet">
    <description>
      pad_detector as a nodelet: AprilTag pad pose from the camera image (zero-copy in a manager
      with the camera driver). Same topics and parameters as the pad_detector node.
    </description>
  </class>
</library>
