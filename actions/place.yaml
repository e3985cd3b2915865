# place: put the held object down gently where the hand is (after `reach`, which should end a
# little above the spot, e.g. `reach(gaze, lift_m = 0.03)`): lower it slowly, let go, lift away.
summary: Lower the held object slowly onto the spot below, open the glove, lift the hand away.
parameters:
  descent_m:
    unit: m
    default: -0.03
    min: -0.10
    max: 0.0
    doc: Vertical offset of the slow final descent (negative is down).
  descent_speed_m_s:
    unit: m/s
    default: 0.02
    min: 0.005
    max: 0.10
    doc: Tool speed of the final descent; slow, so the object lands upright.
  settle_s:
    unit: s
    default: 0.8
    min: 0.0
    max: 3.0
    doc: Time for the hand to open before it moves away.
  retreat_m:
    unit: m
    default: 0.10
    min: 0.0
    max: 0.30
    doc: How far the empty hand moves up afterwards.
  retreat_speed_m_s:
    unit: m/s
    default: 0.10
    min: 0.01
    max: 0.25
    doc: Tool speed of the retreat.
steps:
  - arm.move_relative: { offset_m: [0, 0, descent_m], speed_m_s: descent_speed_m_s }
  - glove.open
  - wait: { duration_s: settle_s }
  - arm.move_relative: { offset_m: [0, 0, retreat_m], speed_m_s: retreat_speed_m_s }
requires:
  grip: closed
  holds: something
changes:
  grip: open
  holds: nothing
