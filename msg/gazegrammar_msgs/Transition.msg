# A grammar transition the engine took.
uint8 KIND_CHOSEN=0
uint8 KIND_RECOVERY=1

std_msgs/Header header
uint8 kind
uint32 transition_id
string from_state
string to_state
# The paper's state codes, e.g. 001.
string from_code
string to_code
# What fired it: intent, grasp_lost, action_failed or entry.
string trigger
# Its actions, in order.
string[] actions
# Where the grammar declares it, file:line:column.
string source
