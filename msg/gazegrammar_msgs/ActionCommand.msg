# A plan step issued to the arm or the glove.
uint8 PRIMITIVE_MOVE_LINEAR=0
uint8 PRIMITIVE_ROTATE_TOOL=1
uint8 PRIMITIVE_GLOVE_CLOSE=2
uint8 PRIMITIVE_GLOVE_OPEN=3
uint8 PRIMITIVE_WAIT=4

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
