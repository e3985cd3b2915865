# A plan step issued to the arm or the glove. On the arm command topic (the arm driven through
# ROS topics) step_index is the command's sequence number from 1, which the driver node's
# gazegrammar_msgs/ArmState echoes; a rotation's target is its end pose (the tool turns about
# the fixed axis that takes it there); ARM_STOP decelerates any motion to a stop; GLOVE_HOLD
# stops the fingers where they are.
uint8 PRIMITIVE_MOVE_LINEAR=0
uint8 PRIMITIVE_ROTATE_TOOL=1
uint8 PRIMITIVE_GLOVE_CLOSE=2
uint8 PRIMITIVE_GLOVE_OPEN=3
uint8 PRIMITIVE_WAIT=4
uint8 PRIMITIVE_ARM_STOP=5
uint8 PRIMITIVE_GLOVE_HOLD=6

std_msgs/Header header
uint32 step_index
# The action it belongs to.
string action
uint8 primitive
# The tool pose at the end of an arm step, base frame.
geometry_msgs/Pose target
# Speed and acceleration limits: m/s and m/s^2 for moves, rad/s and rad/s^2 for rotations.
float64 speed
float64 acceleration
# Glove force level 0..1.
float64 force
# Wait duration, seconds.
float64 duration_s
