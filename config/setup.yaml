# A session's set-up: everything a session is built from besides the grammar, `objects.yaml`
# and `actions/`. This one is the simulated rig of `gazegrammar demo` (a recording stores the
# same document as `setup.yaml`); a controller reads it with `Setup::read` and builds its
# session with `Setup::session` (see `examples/embed.rs`). Frames: `base` is the robot's base
# (x away from the robot, z up), `world` the motion capture's, `head` the tracked glasses'
# rigid body, `camera` the scene (depth-aligned) camera: x right, y down, z forward. Lengths
# in metres, angles in radians, times in seconds; rotations are unit quaternions [x, y, z, w]
# (checked, not normalised). Numbers read back to the same bits they were written with.

version: 1           # the document's version; a reader refuses others
source: sim          # what ran the session: sim (the simulator) or ros2 (the node)

rig:
  # The scene camera: an Intel RealSense D435 at 1280 x 720, pixels.
  camera:
    width: 1280
    height: 720
    fx: 645.0        # focal lengths
    fy: 645.0
    ppx: 637.5       # principal point
    ppy: 359.5
    distortion: {model: none}   # or brown_conrady / inverse_brown_conrady with
                                # coefficients [k1, k2, p1, p2, k3], kannala_brandt4 [k1..k4]
  method: pinhole    # deprojection: pinhole (the camera model) or paper_fov (the paper's)
  # Where the camera sits on the tracked head.
  camera_to_head: {translation_m: [0.0, -0.035, 0.015], rotation_xyzw: [0.0, 0.0, 0.0, 1.0]}
  # The motion-capture world in the robot base.
  world_to_base:
    translation_m: [-0.40000000000000024, 1.1999999999999997, -0.75]
    rotation_xyzw: [-0.0, -0.0, -0.7071067811865475, 0.7071067811865476]

# The depth at a gaze pixel: the robust depth of a window_px x window_px window (odd) around
# it, of depths within min_m..max_m.
depth: {window_px: 5, min_m: 0.1, max_m: 5.0}

# The head track: a gaze sample may be at most max_age_s newer than the newest head pose;
# gaps up to max_gap_s are interpolated across; a quaternion's norm may be off by
# unit_tolerance; capacity poses are kept. A running plan stops when a tick finds no head
# pose within stop_plans_after_s of it (leave it out and plans go on).
head_pose:
  {max_age_s: 0.05, max_gap_s: 0.05, unit_tolerance: 0.001, capacity: 480, stop_plans_after_s: 0.05}

# Context and intent (README, "Context and intent").
observer:
  context:
    min_detection_confidence: 0.5   # detector boxes below this are left out
    margin_px: 8.0                  # a box is grown by this much before the gaze is tested
    overlap: smallest               # the gaze in overlapping boxes picks the smallest
    regions:                        # bands across a box's width; the intent region
      left_end: 0.3333333333333333
      right_start: 0.6666666666666666
      intent: right
    max_skew_s: 0.1                 # a detector frame may be this much older than the gaze
    tracker: {iou_threshold: 0.3, memory_s: 0.1}   # box tracking across frames
  intent:
    dwell: {samples: 15}            # gaze samples on the intent region that make an intent
    min_confidence: 0.6             # eye-tracker confidence below this is a gap
    max_gap_s: 0.2                  # a longer gap restarts the dwell
    refractory_s: 0.5               # no new intent this soon after one
    fixation: null                  # an optional fixation filter

# The glove's grasp state: closed above closed_tension_n of tendon tension or closed_voltage_v
# of motor voltage, holding above holding_force_n at a fingertip; each threshold is raised by
# `hysteresis` (a fraction) to enter a state and lowered to leave it.
grasp_calibration: {closed_tension_n: 2.0, closed_voltage_v: 0.8, holding_force_n: 1.0, hysteresis: 0.2}

# The engine's configuration (`EngineConfig::default()`): every arm command stays inside
# these limits (README, "Safety").
engine:
  workspace: {min_m: [0.2, -0.6, 0.05], max_m: [1.0, 0.6, 0.8]}   # the tool stays inside
  keep_outs:                                                      # the tool stays out
  - {name: user's body, min_m: [0.3, 0.45, -0.5], max_m: [0.9, 1.2, 1.5]}
  planes:        # the tool and the elbow stay on the normal's side (5 cm below the table top)
  - {name: table, point_m: [0.0, 0.0, -0.05], normal: [0.0, 0.0, 1.0], restricts: tool_and_elbow}
  max_speed_m_s: 0.5                    # tool speed limit
  max_acceleration_m_s2: 2.0
  max_angular_speed_rad_s: 1.5
  max_angular_acceleration_rad_s2: 4.0
  grasp_offset_m: [0.0, 0.0, -0.12]     # the user's palm minus the TCP (per-user calibration)
  linear_acceleration_m_s2: 1.0         # of planned moves
  angular_acceleration_rad_s2: 2.0      # of planned turns
  step_timeout_margin_s: 2.0            # a step fails this long after its nominal duration
  position_tolerance_m: 0.001           # a move is done within this of its target
  angle_tolerance_rad: 0.001            # and its orientation within this
  margins: {position_m: 0.05, speed_m_s: 0.06}   # kept beyond every limit
  rotation:
    max_tilt_rad: 2.4                   # the tool's tilt from pointing down
    max_wrist_rotation_rad: 3.141592653589793
    tool_reach_m: 0.2                   # the tool's extent beyond the TCP
    holding_xyzw: null                  # the holding orientation (null: the tool's at start)
  # The seated user's body in the head frame (head, face) and the base frame (torso, arm).
  body:
    head_centre_m: [0.0, -0.005, -0.075]
    head_radius_m: 0.12
    face_m: [0.0, 0.045, 0.0]
    neck_radius_m: 0.06
    torso_m: [[0.58, 0.74, -0.3], [0.58, 0.74, 0.22]]   # the torso capsule's axis
    torso_radius_m: 0.16
    face_zone_radius_m: 0.25            # within this of the face the tool is slowed
    face_zone_speed_m_s: 0.1            # to this speed
    shoulder_m: [0.39999999999999997, 0.7, 0.2]         # the strapped arm
    upper_arm_m: 0.3
    forearm_m: 0.27
    elbow_flexion_rad: [0.0, 2.5]
    lean_m: 0.5
    forearm_axis: [1.0, 0.0, 0.0]
    forearm_rotation_rad: [-1.0, 2.45]
    head_pose_max_age_s: 0.1            # no plan near the user on an older head pose

# The arm and where its tool starts (base frame); the joints when known.
arm:
  kind: sim          # sim (the UR10 twin), ur10 (over RTDE) or topics (ROS 2)
  initial_tool:
    translation_m: [0.5999869171930262, -0.00001923375183639054, 0.35000980971153034]
    rotation_xyzw: [-0.9999999999831348, -5.509807655124099e-6, -1.7666929298610378e-6, -5.01901409425951e-7]
  initial_joints: [2.8648, -1.6167, 2.1612, -2.1153, -1.5707963267948966, -1.8476]

glove: sim           # sim, topics (ROS 2) or wire (the glove driver's protocol)
