# gazegrammar as a ROS 2 node: `gazegrammar ros2 --config config/ros2.yaml`.
# Paths are relative to this file. Topic names starting with `~/` are in the node's own
# namespace (`/gazegrammar/...`). QoS per topic: reliability (reliable | best_effort),
# durability (volatile | transient_local), depth (keep-last history).

node: {name: gazegrammar, namespace: /}

dds:
  domain_id: 0
  # DDS uses only interfaces with these addresses (discovery, multicast, advertised
  # locators). Loopback only by default; on a lab network add that interface's address.
  networks: [127.0.0.1]

grammar:
  grammar: ../grammars/assist.grammar
  objects: ../objects.yaml
  actions: ../actions

topics:
  gaze: {name: /gaze, reliability: best_effort, depth: 5}
  depth: {name: /camera/depth/image_rect_raw, reliability: best_effort, depth: 5}
  camera_info: {name: /camera/depth/camera_info, reliability: best_effort, depth: 5}
  head_pose: {name: /head/pose, reliability: best_effort, depth: 5}
  detections: {name: /detections}
  glove_state: {name: /glove/state}
  reset: {name: ~/reset}
  pause: {name: ~/pause}
  reload: {name: ~/reload}
  emergency_stop: {name: ~/emergency_stop}
  gaze_point: {name: ~/gaze_point}
  observation: {name: ~/observation}
  intent: {name: ~/intent}
  state: {name: ~/state, durability: transient_local, depth: 1}
  events: {name: ~/events, depth: 100}
  markers: {name: ~/markers}
  tf: {name: /tf}
  glove_command: {name: /glove/command}
  arm_state: {name: /arm/state}
  arm_command: {name: /arm/command}

frames: {base: base, world: world, head: head}

# The fixed transforms of the set-up (here: the simulated set-up of `gazegrammar demo`).
rig:
  camera_to_head: {translation_m: [0.0, -0.035, 0.015], rotation_xyzw: [0, 0, 0, 1]}
  world_to_base:
    translation_m: [-0.4, 1.2, -0.75]
    rotation_xyzw: [0, 0, -0.7071067811865476, 0.7071067811865476]

# The k×k depth window and valid range. Each gaze sample takes the depth image stamped
# nearest at or before it, at most tolerance_ms earlier; one whose depth may still come (DDS
# can deliver a depth image after the gaze sample) waits up to wait_ms of stamp time, then
# goes with the best that arrived or is refused (no gaze point) with a notice.
depth: {window_px: 5, min_m: 0.1, max_m: 5.0, tolerance_ms: 50, wait_ms: 100}

# No new plans while the newest input is older than this at a gaze sample, milliseconds
# (glove and arm: only when driven through topics). An arm state older than `arm` during a
# motion is a lost arm: the plan stops.
staleness_ms: {head_pose: 100, detections: 500, glove: 250, arm: 100}

grasp_calibration:
  closed_tension_n: 2.0
  closed_voltage_v: 0.8
  holding_force_n: 1.0
  hysteresis: 0.2

engine:
  workspace: {min_m: [0.2, -0.6, 0.05], max_m: [1.0, 0.6, 0.8]}
  keep_outs:
    - {name: "user's body", min_m: [0.3, 0.45, -0.5], max_m: [0.9, 1.2, 1.5]}
  max_speed_m_s: 0.5
  max_acceleration_m_s2: 2.0
  max_angular_speed_rad_s: 1.5
  max_angular_acceleration_rad_s2: 4.0
  grasp_offset_m: [0.0, 0.0, -0.12]
  linear_acceleration_m_s2: 1.0
  angular_acceleration_rad_s2: 2.0
  step_timeout_margin_s: 2.0
  position_tolerance_m: 0.001
  angle_tolerance_rad: 0.001
  # The elbow and the wrist cuff stay above this plane (5 cm below the table top, so the
  # wrist can tilt a cup over a bowl's rim), as UR's own safety planes restrict tool and elbow.
  planes:
    - {name: table, point_m: [0.0, 0.0, -0.05], normal: [0.0, 0.0, 1.0], restricts: tool_and_elbow}
  # Kept beyond every limit; wider than UR's own tolerances (40 mm, 50 mm/s).
  margins: {position_m: 0.05, speed_m_s: 0.06}
  # The user's body, a moving keep-out for every link of the arm. MEASURE IT FOR EACH USER:
  # these are the simulated seated user's. The head is placed by the tracked head pose (the
  # glasses' camera frame: x right, y down, z forward); without a head pose newer than
  # head_pose_max_age_s the arm does not move. Torso and shoulder are in the robot base frame.
  body:
    head_centre_m: [0.0, -0.005, -0.075]
    head_radius_m: 0.12
    face_m: [0.0, 0.045, 0.0]
    neck_radius_m: 0.06
    torso_m: [[0.58, 0.74, -0.30], [0.58, 0.74, 0.22]]
    torso_radius_m: 0.16
    # ISO/TS 15066 in spirit: at most 0.1 m/s within 0.25 m of the face.
    face_zone_radius_m: 0.25
    face_zone_speed_m_s: 0.1
    # The strapped arm: the arm never bends the user's elbow or wrist past these ranges.
    shoulder_m: [0.40, 0.70, 0.20]
    upper_arm_m: 0.30
    forearm_m: 0.27
    elbow_flexion_rad: [0.0, 2.5]
    lean_m: 0.5
    forearm_axis: [1.0, 0.0, 0.0]
    forearm_rotation_rad: [-1.0, 2.45]
    head_pose_max_age_s: 0.1

# arm: sim    the in-process UR10 twin;
#      ur     the built-in UR10 driver (RTDE, URScript, dashboard) on the controller of the
#             `ur` section below;
#      topics an arm driver node: every step that passed the safety layer goes out on
#             topics.arm_command (gazegrammar_msgs/ActionCommand, step_index = the command's
#             sequence number), its gazegrammar_msgs/ArmState comes back on topics.arm_state;
#             reach is checked on the UR10 kinematic twin from the last reported pose.
# glove: sim | topics (commands on topics.glove_command, state from topics.glove_state).
devices: {arm: sim, glove: topics}

# The UR controller for `arm: ur` (ports default to 30004 RTDE, 30002 secondary, 29999
# dashboard; frequency_hz 125 for a CB3, 500 for an e-Series).
# ur:
#   host: 192.168.1.10
#   frequency_hz: 125
#   io_timeout_ms: 500
#   tcp_offset: [0, 0, 0, 0, 0, 0]
#   power_up: false
