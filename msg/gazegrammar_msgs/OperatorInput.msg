# An input from the controller or the operator: a fault it detected, the emergency stop, a reset.
uint8 FAULT=0
uint8 EMERGENCY_STOP=1
uint8 RESET=2

std_msgs/Header header
# The session clock's exact seconds (the header's stamp is this to the nanosecond).
float64 time_s
uint8 kind
# What happened, for a fault.
string reason
