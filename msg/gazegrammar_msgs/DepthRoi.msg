# The depth around a gaze sample: a rectangle cut from the depth image.
std_msgs/Header header
# Column and row of the rectangle's top-left pixel in the full image.
uint32 x_offset
uint32 y_offset
# Metres per depth count.
float64 unit_m
# The rectangle, encoding 16UC1 (0 = no data).
sensor_msgs/Image image
