# Intel RealSense D435 depth (and infrared) stream at 1280x720, in RealSense intrinsics
# fields (as `rs-enumerate-devices -c` prints them). Nominal values; use your unit's own.
width: 1280
height: 720
fx: 645.0
fy: 645.0
ppx: 637.5
ppy: 359.5
model: brown_conrady      # none | brown_conrady | inverse_brown_conrady | kannala_brandt4
coeffs: [0, 0, 0, 0, 0]   # [k1, k2, p1, p2, k3]; kannala_brandt4: [k1, k2, k3, k4]
# The datasheet's field of view, for `--method paper-fov` (the paper took its angles from
# the camera's specification). Without it, the field of view follows from fx and fy.
fov_deg: [87, 58]
