# A glove node's state: what it is doing and its sensors (published by the glove's driver
# node when gazegrammar drives the glove through ROS topics).
uint8 STILL=0
uint8 MOVING=1
uint8 FAULT_ACTUATOR=2
uint8 FAULT_CONNECTION_LOST=3

std_msgs/Header header
uint8 status
gazegrammar_msgs/GloveReading reading
