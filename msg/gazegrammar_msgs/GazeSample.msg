# One eye-tracker sample on the scene image (header frame: the scene camera).
std_msgs/Header header
# The session clock's exact seconds (the header's stamp is this to the nanosecond).
float64 time_s
# Where the gaze falls, pixels from the image's top-left corner.
float64 x_px
float64 y_px
# The tracker's confidence, 0..1 (0 during a blink).
float64 confidence
