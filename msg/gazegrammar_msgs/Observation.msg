# What the engine sees for one gaze sample.
uint8 REGION_LEFT=0
uint8 REGION_MIDDLE=1
uint8 REGION_RIGHT=2

std_msgs/Header header
# Whether an object is under the gaze; the fields up to target describe it.
bool has_object
uint64 track_id
uint32 class_id
string class_name
# Its affordance bits (bit i = the i-th bit of objects.yaml).
uint64 affordances
uint8 region
# Where to reach, robot base frame, metres (when has_target).
bool has_target
geometry_msgs/Point target
# True on the one sample where a dwell on the intent region completes.
bool intent
# Progress of the current dwell toward an intent, 0..1.
float64 dwell
