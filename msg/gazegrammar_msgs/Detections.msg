# All boxes of one camera frame, exactly as the detector reported them (the replay's input;
# vision_msgs/Detection2DArray carries the same boxes as centre and size, for other tools).
std_msgs/Header header
# The session clock's exact seconds (the header's stamp is this to the nanosecond).
float64 time_s
gazegrammar_msgs/Detection[] detections
