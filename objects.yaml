# The objects the robot knows: affordance bits and object classes.
# Reference of every field: README.md, section "The catalogue".
#
# Bits are named properties of objects. Their order here is the order of the paper's codes:
# a state's code is the grip bit (open 0, closed 1) followed by one character per bit.
bits:
  G: graspable — the glove can close the user's hand around it
  P: pourable — it can be poured, or (on a non-graspable object) things can be put on it

# How "the hand holds nothing" is written in state codes, one 0/1 per bit above.
# The paper uses GP = 01, so the idle state (grip open, nothing held) is 001.
empty_hand: "01"

# Object classes. Each: the bits it has (bits not listed are clear), the detector labels that
# map to it (COCO names where COCO has the object), its shape in metres and its mass in kg.
# Grammars use the class names only in guards (`when class bottle`).
classes:
  cup:        # GP = 11: a small container
    bits: [G, P]
    labels: [cup]
    shape: { cylinder: { radius_m: 0.040, height_m: 0.100 } }
    mass_kg: 0.30
  bottle:     # GP = 11
    bits: [G, P]
    labels: [bottle]
    shape: { cylinder: { radius_m: 0.035, height_m: 0.250 } }
    mass_kg: 0.50
  wine_glass: # GP = 11
    bits: [G, P]
    labels: [wine glass]
    shape: { cylinder: { radius_m: 0.040, height_m: 0.180 } }
    mass_kg: 0.20
  bowl:       # GP = 00: a large container
    bits: []
    labels: [bowl]
    shape: { cylinder: { radius_m: 0.090, height_m: 0.070 } }
    mass_kg: 0.40
  plate:      # GP = 00: somewhere to put fruit (not a COCO class; a custom detector label)
    bits: []
    labels: [plate]
    shape: { cylinder: { radius_m: 0.120, height_m: 0.020 } }
    mass_kg: 0.50
  apple:      # GP = 10
    bits: [G]
    labels: [apple]
    shape: { sphere: { radius_m: 0.040 } }
    mass_kg: 0.18
  orange:     # GP = 10
    bits: [G]
    labels: [orange]
    shape: { sphere: { radius_m: 0.040 } }
    mass_kg: 0.20
  banana:     # GP = 10
    bits: [G]
    labels: [banana]
    shape: { box: { size_m: [0.18, 0.04, 0.04] } }
    mass_kg: 0.12
  table:      # GP = 01: the paper's convention for the dining table
    bits: [P]
    labels: [dining table]
    shape: { box: { size_m: [1.20, 0.80, 0.75] } }
    mass_kg: 25.0
  hand:       # GP = 01 like the table: another person's open hand, a place to hand things to
    bits: [P]
    labels: [hand]
    shape: { box: { size_m: [0.18, 0.09, 0.04] } }
    mass_kg: 0.45
