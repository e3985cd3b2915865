# release: open the hand where it is, without moving the arm (the paper's recovery from a
# grasp failure, which happens without the user's intent, so it must not move the arm).
summary: Open the glove without moving the arm.
parameters:
  settle_s:
    unit: s
    default: 0.5
    min: 0.0
    max: 3.0
    doc: Time for the hand to open.
steps:
  - glove.open
  - wait: { duration_s: settle_s }
requires:
  grip: closed
changes:
  grip: open
  holds: nothing
