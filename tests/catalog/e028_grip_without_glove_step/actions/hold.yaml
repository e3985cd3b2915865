summary: Claims to close the hand but never moves the glove.
steps:
  - wait: { duration_s: 1.0 }
requires:
  grip: open
changes:
  grip: closed
  holds: gazed
