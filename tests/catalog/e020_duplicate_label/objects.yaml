bits:
  G: graspable
  P: pourable
empty_hand: "01"
classes:
  cup:
    bits: [G, P]
    labels: [cup]
    shape: { cylinder: { radius_m: 0.04, height_m: 0.10 } }
    mass_kg: 0.30
  table:
    bits: [P]
    labels: [dining table, cup]
    shape: { box: { size_m: [1.2, 0.8, 0.75] } }
    mass_kg: 25.0
