summary: Wait.
parameters:
  pause_s: { unit: s, default: 1.0, min: 0.0, max: 5.0, doc: How long., unit_deg: 3 }
steps:
  - wait: { duration_s: pause_s }
requires: {}
changes: {}
