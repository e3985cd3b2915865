# How a plan step ended.
std_msgs/Header header
uint32 step_index
bool success
# Why it failed (empty on success).
string failure
