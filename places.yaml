# Places a grammar can name besides `gaze`: `reach(place mouth)`.
# Reference of every field: README.md, section "The catalogue", `places.yaml`.
places:
  # The user's mouth (the face zone's centre), on the tracked head (the glasses' frame: x
  # right, y down, z forward).
  # The arm comes to it from the user's right and in front, and stops 25 cm short: nearer, the
  # UR10's wrist links (above the user's hand) would come within the safety margin of the head.
  mouth:
    frame: head
    position_m: [0.0, 0.045, 0.0]
    approach: { direction: [-0.54, 0.05, -0.84], distance_m: 0.25 }
  # A mat on the table in front of the user, in the robot base frame.
  mat:
    frame: base
    position_m: [0.55, -0.10, 0.02]
