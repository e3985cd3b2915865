# The hand's grasp as classified from the glove's reading.
uint8 OPEN=0
uint8 CLOSED_HOLDING=1
uint8 CLOSED_EMPTY=2

std_msgs/Header header
uint8 state
