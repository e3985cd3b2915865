# hand_over(target): give the held object to another person. The hand moves slowly to a pose
# just above the gazed hand, waits for the person to take hold, opens and moves back up.
summary: Move the held object to a hand-over pose above the gazed hand, open the glove, retreat.
arguments:
  target: the other person's hand, in the robot base frame (a grammar passes `gaze`)
parameters:
  above_m:
    unit: m
    default: 0.06
    min: 0.02
    max: 0.20
    doc: Height of the hand-over pose above the gazed point.
  speed_m_s:
    unit: m/s
    default: 0.08
    min: 0.01
    max: 0.20
    doc: Tool speed towards the other person; slow, so they can follow it.
  take_s:
    unit: s
    default: 1.5
    min: 0.5
    max: 5.0
    doc: Time the other person has to take hold before the glove opens.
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
steps:
  - arm.move_linear: { target: target, lift_m: above_m, speed_m_s: speed_m_s }
  - wait: { duration_s: take_s }
  - glove.open
  - wait: { duration_s: settle_s }
  - arm.move_relative: { offset_m: [0, 0, retreat_m], speed_m_s: speed_m_s }
requires:
  grip: closed
  holds: something
changes:
  grip: open
  holds: nothing
