# The package's own messages (included before catkin_package(), as catkin requires).
add_message_files(DIRECTORY msg FILES RelativeHeight.msg LandingStatus.msg PadDetection.msg)
generate_messages(DEPENDENCIES std_msgs)
