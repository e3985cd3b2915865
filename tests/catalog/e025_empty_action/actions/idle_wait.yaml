summary: Does nothing at all.
steps: []
requires: {}
changes: {}
