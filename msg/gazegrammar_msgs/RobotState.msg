# The devices after a control-loop tick.
uint8 ARM_STEADY=0
uint8 ARM_MOVING=1
uint8 ARM_FAULT=2
uint8 GLOVE_STILL=0
uint8 GLOVE_MOVING=1
uint8 GLOVE_FAULT=2

std_msgs/Header header
# The session clock's exact seconds (the header's stamp is this to the nanosecond).
float64 time_s
# The tool centre point, robot base frame.
geometry_msgs/Pose tool
uint8 arm_status
# The arm's fault when arm_status is ARM_FAULT.
string arm_fault
uint8 glove_status
# The glove's fault when glove_status is GLOVE_FAULT.
string glove_fault
# The glove's reading at the tick's poll.
gazegrammar_msgs/GloveReading glove
# The machine's state and its code.
string machine_state
string machine_code
