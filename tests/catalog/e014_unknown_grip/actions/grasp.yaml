# grasp: close the user's hand on the object it is at (after `reach`).
summary: Close the glove around the gazed object and let the grip settle.
parameters:
  force:
    unit: "1"
    default: 0.6
    min: 0.1
    max: 1.0
    doc: Glove force level, from 0 (no force) to 1 (full force).
  settle_s:
    unit: s
    default: 0.5
    min: 0.0
    max: 3.0
    doc: Time for the grip to settle before the object is lifted.
  lift_m:
    unit: m
    default: 0.05
    min: 0.0
    max: 0.20
    doc: How far to lift the object off the surface once held.
  lift_speed_m_s:
    unit: m/s
    default: 0.05
    min: 0.01
    max: 0.25
    doc: Tool speed of the lift.
steps:
  - glove.close: { force: force }
  - wait: { duration_s: settle_s }
  - arm.move_relative: { offset_m: [0, 0, lift_m], speed_m_s: lift_speed_m_s }
requires:
  grip: open
  holds: nothing
changes:
  grip: shut
  holds: gazed
