summary: Lift the hand.
steps:
  - arm.move_relative: { offset_m: [0, 0.1], speed_m_s: 0.1 }
requires: {}
changes: {}
