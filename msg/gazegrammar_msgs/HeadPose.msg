# One motion-capture report of the head exactly as received (the replay's input;
# geometry_msgs/PoseStamped carries the same pose for other tools).
std_msgs/Header header
# The session clock's exact seconds (the header's stamp is this to the nanosecond).
float64 time_s
# The head's rigid body in the world, metres; orientation as reported.
geometry_msgs/Pose pose
# False when the tracker lost the body in this frame.
bool tracked
