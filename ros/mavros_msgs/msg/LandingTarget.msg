# A landing target (MAVLink LANDING_TARGET): the input of MAVROS's landing_target plugin on its
# `raw` topic (parameter listen_lt); its default input is a geometry_msgs/PoseStamped on `pose`.

std_msgs/Header header

# MAV_FRAME values.
uint8 GLOBAL = 0
uint8 LOCAL_NED = 2
uint8 MISSION = 3
uint8 GLOBAL_RELATIVE_ALT = 4
uint8 LOCAL_ENU = 5
uint8 GLOBAL_INT = 6
uint8 GLOBAL_RELATIVE_ALT_INT = 7
uint8 LOCAL_OFFSET_NED = 8
uint8 BODY_NED = 9
uint8 BODY_OFFSET_NED = 10
uint8 GLOBAL_TERRAIN_ALT = 11
uint8 GLOBAL_TERRAIN_ALT_INT = 12

# LANDING_TARGET_TYPE values.
uint8 LIGHT_BEACON = 0
uint8 RADIO_BEACON = 1
uint8 VISION_FIDUCIAL = 2
uint8 VISION_OTHER = 3

uint8 target_num
uint8 frame
float32[2] angle   # rad, x and y of the target in the camera image
float32 distance   # m
float32[2] size    # rad, the target's angular size in x and y
geometry_msgs/Pose pose
uint8 type
