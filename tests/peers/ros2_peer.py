"""The other side of the ROS 2 interop test, on Cyclone DDS (PyPI `cyclonedds`): publishes a
recorded session (gaze, depth image + camera info, head pose, detections, glove state) in
the ROS 2 wire types, and records what gazegrammar's node publishes back (3D gaze points,
observations, intents, engine events, robot states, glove commands) to a JSON file.

With --arm it also plays the arm driver node (gazegrammar's `devices.arm: topics`): it takes
the arm commands, moves its tool along them on its own clock (the stream's stamps, the clock
of its gaze samples) and publishes gazegrammar_msgs/ArmState before each step's gaze sample.

The ROS 2 types are written here from their .msg definitions, independently of the Rust
side. Run with CYCLONEDDS_URI pointing at tests/peers/ros2_loopback.xml.

    python ros2_peer.py STREAM.json RESULT.json [--rate 4] [--settle 1.0] [--arm]
"""

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass, field

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl import types as t
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration


def ros(pkg, name):
    return f"{pkg}::msg::dds_::{name}_"


@dataclass
class Time(IdlStruct, typename=ros("builtin_interfaces", "Time")):
    sec: t.int32
    nanosec: t.uint32


@dataclass
class Header(IdlStruct, typename=ros("std_msgs", "Header")):
    stamp: Time
    frame_id: str


@dataclass
class Empty(IdlStruct, typename=ros("std_msgs", "Empty")):
    structure_needs_at_least_one_field: t.uint8 = 0


@dataclass
class Bool(IdlStruct, typename=ros("std_msgs", "Bool")):
    data: bool


@dataclass
class String(IdlStruct, typename=ros("std_msgs", "String")):
    data: str


@dataclass
class Point(IdlStruct, typename=ros("geometry_msgs", "Point")):
    x: t.float64
    y: t.float64
    z: t.float64


@dataclass
class Quaternion(IdlStruct, typename=ros("geometry_msgs", "Quaternion")):
    x: t.float64
    y: t.float64
    z: t.float64
    w: t.float64


@dataclass
class Pose(IdlStruct, typename=ros("geometry_msgs", "Pose")):
    position: Point
    orientation: Quaternion


@dataclass
class PoseStamped(IdlStruct, typename=ros("geometry_msgs", "PoseStamped")):
    header: Header
    pose: Pose


@dataclass
class PointStamped(IdlStruct, typename=ros("geometry_msgs", "PointStamped")):
    header: Header
    point: Point


@dataclass
class PoseWithCovariance(IdlStruct, typename=ros("geometry_msgs", "PoseWithCovariance")):
    pose: Pose
    covariance: t.array[t.float64, 36]


@dataclass
class Image(IdlStruct, typename=ros("sensor_msgs", "Image")):
    header: Header
    height: t.uint32
    width: t.uint32
    encoding: str
    is_bigendian: t.uint8
    step: t.uint32
    data: t.sequence[t.uint8]


@dataclass
class RegionOfInterest(IdlStruct, typename=ros("sensor_msgs", "RegionOfInterest")):
    x_offset: t.uint32
    y_offset: t.uint32
    height: t.uint32
    width: t.uint32
    do_rectify: bool


@dataclass
class CameraInfo(IdlStruct, typename=ros("sensor_msgs", "CameraInfo")):
    header: Header
    height: t.uint32
    width: t.uint32
    distortion_model: str
    d: t.sequence[t.float64]
    k: t.array[t.float64, 9]
    r: t.array[t.float64, 9]
    p: t.array[t.float64, 12]
    binning_x: t.uint32
    binning_y: t.uint32
    roi: RegionOfInterest


@dataclass
class Point2D(IdlStruct, typename=ros("vision_msgs", "Point2D")):
    x: t.float64
    y: t.float64


@dataclass
class Pose2D(IdlStruct, typename=ros("vision_msgs", "Pose2D")):
    position: Point2D
    theta: t.float64


@dataclass
class BoundingBox2D(IdlStruct, typename=ros("vision_msgs", "BoundingBox2D")):
    center: Pose2D
    size_x: t.float64
    size_y: t.float64


@dataclass
class ObjectHypothesis(IdlStruct, typename=ros("vision_msgs", "ObjectHypothesis")):
    class_id: str
    score: t.float64


@dataclass
class ObjectHypothesisWithPose(
    IdlStruct, typename=ros("vision_msgs", "ObjectHypothesisWithPose")
):
    hypothesis: ObjectHypothesis
    pose: PoseWithCovariance


@dataclass
class Detection2D(IdlStruct, typename=ros("vision_msgs", "Detection2D")):
    header: Header
    results: t.sequence[ObjectHypothesisWithPose]
    bbox: BoundingBox2D
    id: str


@dataclass
class Detection2DArray(IdlStruct, typename=ros("vision_msgs", "Detection2DArray")):
    header: Header
    detections: t.sequence[Detection2D]


@dataclass
class GazeSample(IdlStruct, typename=ros("gazegrammar_msgs", "GazeSample")):
    header: Header
    time_s: t.float64
    x_px: t.float64
    y_px: t.float64
    confidence: t.float64


@dataclass
class GloveReading(IdlStruct, typename=ros("gazegrammar_msgs", "GloveReading")):
    header: Header
    time_s: t.float64
    tendon_tension_n: t.float64
    motor_voltage_v: t.float64
    fingertip_force_n: t.array[t.float64, 3]


@dataclass
class GloveState(IdlStruct, typename=ros("gazegrammar_msgs", "GloveState")):
    header: Header
    status: t.uint8
    reading: GloveReading


@dataclass
class EngineEvent(IdlStruct, typename=ros("gazegrammar_msgs", "EngineEvent")):
    header: Header
    kind: str
    state: str
    text: str
    detail: str


@dataclass
class RobotState(IdlStruct, typename=ros("gazegrammar_msgs", "RobotState")):
    header: Header
    time_s: t.float64
    tool: Pose
    arm_status: t.uint8
    arm_fault: str
    glove_status: t.uint8
    glove_fault: str
    glove: GloveReading
    machine_state: str
    machine_code: str


@dataclass
class Observation(IdlStruct, typename=ros("gazegrammar_msgs", "Observation")):
    header: Header
    has_object: bool
    track_id: t.uint64
    class_id: t.uint32
    class_name: str
    affordances: t.uint64
    region: t.uint8
    has_target: bool
    target: Point
    intent: bool
    dwell: t.float64


@dataclass
class ActionCommand(IdlStruct, typename=ros("gazegrammar_msgs", "ActionCommand")):
    header: Header
    step_index: t.uint32
    action: str
    primitive: t.uint8
    target: Pose
    speed: t.float64
    acceleration: t.float64
    force: t.float64
    duration_s: t.float64


@dataclass
class ArmState(IdlStruct, typename=ros("gazegrammar_msgs", "ArmState")):
    header: Header
    tool: Pose
    status: t.uint8
    fault: str
    step_index: t.uint32


MOVE_LINEAR, ARM_STOP = 0, 5
STEADY, MOVING, FAULT = 0, 1, 2
# This arm's own limits on the orientation change of a straight move, rad/s and rad/s^2.
TURN_SPEED, TURN_ACCEL = 1.0, 2.0


def slerp(q0, q1, u):
    dot = sum(a * b for a, b in zip(q0, q1))
    if dot < 0.0:
        q1, dot = [-c for c in q1], -dot
    if dot > 0.9995:
        q = [a + (b - a) * u for a, b in zip(q0, q1)]
    else:
        theta = math.acos(dot)
        w0 = math.sin((1.0 - u) * theta) / math.sin(theta)
        w1 = math.sin(u * theta) / math.sin(theta)
        q = [w0 * a + w1 * b for a, b in zip(q0, q1)]
    n = math.sqrt(sum(c * c for c in q))
    return [c / n for c in q]


class Arm:
    """A tool that follows straight moves with trapezoidal speed profiles, on stamp time."""

    def __init__(self, home):
        self.position = list(home["position"])
        self.xyzw = list(home["xyzw"])
        self.motion = None
        self.sequence = 0
        self.fault = ""

    def command(self, c, now):
        self.sequence = c.step_index
        self.settle(now)
        if c.primitive == ARM_STOP:
            self.motion = None  # stops where it is
            return
        if c.primitive != MOVE_LINEAR:
            self.fault = f"primitive {c.primitive} is not supported by the test arm"
            return
        p, q = c.target.position, c.target.orientation
        to_p, to_q = [p.x, p.y, p.z], [q.x, q.y, q.z, q.w]
        length = math.dist(self.position, to_p)
        dot = abs(sum(a * b for a, b in zip(self.xyzw, to_q)))
        angle = 2.0 * math.acos(min(1.0, dot))
        speed, accel = math.inf, math.inf
        if length > 0.0:
            speed, accel = min(speed, c.speed / length), min(accel, c.acceleration / length)
        if angle > 1e-12:
            speed, accel = min(speed, TURN_SPEED / angle), min(accel, TURN_ACCEL / angle)
        if math.isinf(speed):
            return
        if speed * speed / accel >= 1.0:
            ramp = math.sqrt(1.0 / accel)
            duration, speed = 2.0 * ramp, accel * ramp
        else:
            ramp = speed / accel
            duration = 2.0 * ramp + (1.0 - speed * ramp) / speed
        start = seconds(c.header)
        self.motion = (start, duration, ramp, speed, accel, self.position, self.xyzw, to_p, to_q)

    def settle(self, now):
        """Advances the tool to stamp `now`."""
        if self.motion is None:
            return
        start, duration, ramp, speed, accel, p0, q0, p1, q1 = self.motion
        t = min(max(now - start, 0.0), duration)
        if t < ramp:
            u = 0.5 * accel * t * t
        elif t <= duration - ramp:
            u = 0.5 * accel * ramp * ramp + speed * (t - ramp)
        else:
            left = duration - t
            u = 1.0 - 0.5 * accel * left * left
        if t >= duration:
            u = 1.0
        self.position = [a + (b - a) * u for a, b in zip(p0, p1)]
        self.xyzw = slerp(q0, q1, u) if u < 1.0 else list(q1)
        if t >= duration:
            self.motion = None

    def state(self, now):
        self.settle(now)
        x, y, z = self.position
        qx, qy, qz, qw = self.xyzw
        status = FAULT if self.fault else (MOVING if self.motion else STEADY)
        return ArmState(
            header=header(now, "base"),
            tool=Pose(position=Point(x=x, y=y, z=z), orientation=Quaternion(x=qx, y=qy, z=qz, w=qw)),
            status=status,
            fault=self.fault,
            step_index=self.sequence,
        )


def stamp(seconds):
    nanos = round(seconds * 1e9)
    return Time(sec=nanos // 1_000_000_000, nanosec=nanos % 1_000_000_000)


def header(seconds, frame):
    return Header(stamp=stamp(seconds), frame_id=frame)


def seconds(h):
    return h.stamp.sec + h.stamp.nanosec * 1e-9


IDENTITY = Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
ORIGIN = Pose(position=Point(x=0.0, y=0.0, z=0.0), orientation=IDENTITY)


def camera_info(camera, roi, t_s):
    fx, fy, ppx, ppy = camera["fx"], camera["fy"], camera["ppx"], camera["ppy"]
    return CameraInfo(
        header=header(t_s, "scene_camera"),
        height=camera["height"],
        width=camera["width"],
        distortion_model="plumb_bob",
        d=[0.0] * 5,
        k=[fx, 0.0, ppx, 0.0, fy, ppy, 0.0, 0.0, 1.0],
        r=[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        p=[fx, 0.0, ppx, 0.0, 0.0, fy, ppy, 0.0, 0.0, 0.0, 1.0, 0.0],
        binning_x=0,
        binning_y=0,
        roi=RegionOfInterest(
            x_offset=roi["left"],
            y_offset=roi["top"],
            height=roi["height"],
            width=roi["width"],
            do_rectify=False,
        ),
    )


def depth_image(roi, t_s):
    data = b"".join(int(d).to_bytes(2, "little") for d in roi["data"])
    return Image(
        header=header(t_s, "scene_camera"),
        height=roi["height"],
        width=roi["width"],
        encoding="16UC1",
        is_bigendian=0,
        step=roi["width"] * 2,
        data=list(data),
    )


def detections(frame, t_s):
    h = header(t_s, "scene_camera")
    return Detection2DArray(
        header=h,
        detections=[
            Detection2D(
                header=h,
                results=[
                    ObjectHypothesisWithPose(
                        hypothesis=ObjectHypothesis(class_id=d["label"], score=d["score"]),
                        pose=PoseWithCovariance(pose=ORIGIN, covariance=[0.0] * 36),
                    )
                ],
                bbox=BoundingBox2D(
                    center=Pose2D(
                        position=Point2D(
                            x=(d["x_min"] + d["x_max"]) / 2, y=(d["y_min"] + d["y_max"]) / 2
                        ),
                        theta=0.0,
                    ),
                    size_x=d["x_max"] - d["x_min"],
                    size_y=d["y_max"] - d["y_min"],
                ),
                id="",
            )
            for d in frame
        ],
    )


def head_pose(p, t_s):
    x, y, z = p["position"]
    qx, qy, qz, qw = p["xyzw"]
    return PoseStamped(
        header=header(t_s, "world"),
        pose=Pose(position=Point(x=x, y=y, z=z), orientation=Quaternion(x=qx, y=qy, z=qz, w=qw)),
    )


def glove_state(g, t_s):
    # Sent with the step at t_s; the reading is stamped when the glove sampled it.
    return GloveState(
        header=header(t_s, "tool"),
        status=g["status"],
        reading=GloveReading(
            header=header(g["time_s"], "tool"),
            time_s=g["time_s"],
            tendon_tension_n=g["tension"],
            motor_voltage_v=g["voltage"],
            fingertip_force_n=list(g["forces"]),
        ),
    )


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("stream")
    parser.add_argument("result")
    parser.add_argument("--rate", type=float, default=4.0, help="times real time")
    parser.add_argument("--settle", type=float, default=1.5, help="seconds to wait at the end")
    parser.add_argument("--discovery", type=float, default=20.0, help="seconds to find the node")
    parser.add_argument("--arm", action="store_true", help="also play the arm driver node")
    args = parser.parse_args()
    with open(args.stream) as f:
        stream = json.load(f)
    topics = stream["topics"]

    dp = DomainParticipant(0)
    reliable = Qos(
        Policy.Reliability.Reliable(duration(seconds=1)),
        Policy.History.KeepLast(1000),
    )

    def writer(name, kind):
        return DataWriter(dp, Topic(dp, "rt" + name, kind, qos=reliable), qos=reliable)

    def reader(name, kind):
        return DataReader(dp, Topic(dp, "rt" + name, kind, qos=reliable), qos=reliable)

    w = {
        "camera_info": writer(topics["camera_info"], CameraInfo),
        "depth": writer(topics["depth"], Image),
        "head_pose": writer(topics["head_pose"], PoseStamped),
        "detections": writer(topics["detections"], Detection2DArray),
        "glove_state": writer(topics["glove_state"], GloveState),
        "gaze": writer(topics["gaze"], GazeSample),
        "pause": writer(topics["pause"], Bool),
        "reload": writer(topics["reload"], String),
    }
    r = {
        "gaze_point": reader(topics["gaze_point"], PointStamped),
        "events": reader(topics["events"], EngineEvent),
        "state": reader(topics["state"], RobotState),
        "observation": reader(topics["observation"], Observation),
        "intent": reader(topics["intent"], Observation),
        "glove_command": reader(topics["glove_command"], ActionCommand),
    }
    arm = None
    if args.arm:
        arm = Arm(stream["arm_home"])
        w["arm_state"] = writer(topics["arm_state"], ArmState)
        arm_commands = reader(topics["arm_command"], ActionCommand)
    got = {k: [] for k in r}
    got["arm_command"] = []
    got["arm_state"] = []

    def arm_step(now):
        """Takes the arm commands that arrived and publishes the arm's state at `now`."""
        for c in arm_commands.take(N=1000):
            got["arm_command"].append(
                {"t": seconds(c.header), "step": c.step_index, "primitive": c.primitive,
                 "p": [c.target.position.x, c.target.position.y, c.target.position.z],
                 "speed": c.speed, "acceleration": c.acceleration}
            )
            arm.command(c, now)
        s = arm.state(now)
        if not got["arm_state"] or got["arm_state"][-1]["status"] != s.status:
            got["arm_state"].append({"t": now, "status": s.status, "step": s.step_index})
        w["arm_state"].write(s)

    def drain():
        for name, rd in r.items():
            for s in rd.take(N=1000):
                got[name].append(record(name, s))

    # Wait until the node's readers and writers are matched with ours.
    deadline = time.time() + args.discovery
    while time.time() < deadline:
        matched_w = all(len(x.get_matched_subscriptions()) > 0 for x in w.values())
        matched_r = all(len(x.get_matched_publications()) > 0 for x in r.values())
        if arm:
            matched_r = matched_r and len(arm_commands.get_matched_publications()) > 0
        if matched_w and matched_r:
            break
        time.sleep(0.05)
    else:
        print("ros2_peer: the node was not discovered", file=sys.stderr)
        sys.exit(3)
    time.sleep(0.3)

    camera = stream["camera"]
    t0 = stream["steps"][0]["t"]
    if arm:
        # The arm's state is known before the first gaze sample.
        arm_step(t0 - 0.05)
        time.sleep(0.2)
    start = time.time()
    for step in stream["steps"]:
        t_s = step["t"]
        due = start + (t_s - t0) / args.rate
        while time.time() < due:
            drain()
            time.sleep(min(0.002, max(0.0, due - time.time())))
        for control in step.get("controls", []):
            if "pause" in control:
                w["pause"].write(Bool(data=control["pause"]))
            if "reload" in control:
                w["reload"].write(String(data=control["reload"]))
        if "pose" in step:
            w["head_pose"].write(head_pose(step["pose"], t_s))
        if "detections" in step:
            w["detections"].write(detections(step["detections"], t_s))
        if "glove" in step:
            w["glove_state"].write(glove_state(step["glove"], t_s))
        if arm:
            arm_step(t_s)
        w["camera_info"].write(camera_info(camera, step["roi"], t_s))
        w["depth"].write(depth_image(step["roi"], t_s))
        g = step["gaze"]
        w["gaze"].write(
            GazeSample(header=header(t_s, "scene_camera"), time_s=t_s, x_px=g[0], y_px=g[1], confidence=g[2])
        )
    end = time.time() + args.settle
    while time.time() < end:
        drain()
        time.sleep(0.01)
    drain()
    with open(args.result, "w") as f:
        json.dump(got, f)
    print(
        "ros2_peer: " + ", ".join(f"{len(v)} {k}" for k, v in got.items()), file=sys.stderr
    )


def record(name, s):
    if name == "gaze_point":
        return {"t": seconds(s.header), "frame": s.header.frame_id, "p": [s.point.x, s.point.y, s.point.z]}
    if name == "events":
        return {"t": seconds(s.header), "kind": s.kind, "state": s.state, "text": s.text, "detail": s.detail}
    if name == "state":
        return {"t": seconds(s.header), "state": s.machine_state, "code": s.machine_code,
                "arm": s.arm_status, "glove": s.glove_status}
    if name in ("observation", "intent"):
        return {"t": seconds(s.header), "class": s.class_name, "intent": s.intent, "dwell": s.dwell}
    if name == "glove_command":
        return {"t": seconds(s.header), "primitive": s.primitive, "force": s.force}
    return {}


if __name__ == "__main__":
    main()
