# One engine event.
std_msgs/Header header
# The event's kind, e.g. TransitionChosen, StepStarted, IntentIgnored.
string kind
# The machine's state after the event.
string state
# The event in a grammar author's words.
string text
# The event's every field.
string detail
