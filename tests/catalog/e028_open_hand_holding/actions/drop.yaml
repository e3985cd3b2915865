# drop: let go of the held object where the hand is (after `reach`), then move the hand up.
summary: Open the glove to let go of the held object, then lift the empty hand away.
parameters:
  settle_s:
    unit: s
    default: 0.5
    min: 0.0
    max: 3.0
    doc: Time for the hand to open before it moves away.
  retreat_m:
    unit: m
    default: 0.10
    min: 0.0
    max: 0.30
    doc: How far the empty hand moves up afterwards.
  speed_m_s:
    unit: m/s
    default: 0.10
    min: 0.01
    max: 0.25
    doc: Tool speed of the retreat.
steps:
  - glove.open
  - wait: { duration_s: settle_s }
  - arm.move_relative: { offset_m: [0, 0, retreat_m], speed_m_s: speed_m_s }
requires:
  grip: open
  holds: something
changes:
  grip: open
  holds: nothing
