# An arm driver node's state, when gazegrammar drives the arm through ROS topics: published
# at the driver's rate (at least every staleness_ms.arm), stamped on the same clock as the
# gaze samples.
uint8 STEADY=0
uint8 MOVING=1
uint8 FAULT=2

std_msgs/Header header
# The tool centre point, robot base frame.
geometry_msgs/Pose tool
uint8 status
# Why, when status is FAULT: protective_stop, emergency_stop, joint_limit, joint_speed_limit,
# singularity, connection_lost or any other text (a controller fault).
string fault
# The sequence number (ActionCommand.step_index) of the newest command the driver has taken,
# 0 before any: MOVING while it executes, STEADY once it finished (or was stopped).
uint32 step_index
