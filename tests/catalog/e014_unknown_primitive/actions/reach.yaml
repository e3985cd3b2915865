# reach(target): move the user's wrist to a point, from above.
# Reference of every field: README.md, section "The catalogue".
summary: Move the hand above the target, then down to it, in straight lines.
arguments:
  target: the point to reach, in the robot base frame (a grammar passes `gaze`)
parameters:
  approach_m:
    unit: m
    default: 0.10
    min: 0.0
    max: 0.30
    doc: Height above the target of the first waypoint, so the hand comes down onto it.
  lift_m:
    unit: m
    default: 0.0
    min: -0.05
    max: 0.30
    doc: Height above the target where the reach ends.
  speed_m_s:
    unit: m/s
    default: 0.25
    min: 0.01
    max: 0.50
    doc: Tool speed of the approach.
  descend_speed_m_s:
    unit: m/s
    default: 0.10
    min: 0.01
    max: 0.25
    doc: Tool speed of the final descent.
steps:
  - arm.move_linear: { target: target, lift_m: approach_m, speed_m_s: speed_m_s }
  - arm.move_lineer: { target: target, lift_m: lift_m, speed_m_s: descend_speed_m_s }
requires: {}
changes: {}
