"""The other side of the ROS 2 interop test, on Cyclone DDS (PyPI `cyclonedds`): publishes a
recorded session (gaze, depth image + camera info, head pose, detections, glove state) in
the ROS 2 wire types, and records what gazegrammar's node publishes back (3D gaze points,
observations, intents, engine events, robot states, glove commands) to a JSON file.

The ROS 2 types are written here from their .msg definitions, independently of the Rust
side. Run with CYCLONEDDS_URI pointing at tests/peers/ros2_loopback.xml.

    python ros2_peer.py STREAM.json RESULT.json [--rate 4] [--settle 1.0]
"""

import argparse
import json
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
    got = {k: [] for k in r}

    def drain():
        for name, rd in r.items():
            for s in rd.take(N=1000):
                got[name].append(record(name, s))

    # Wait until the node's readers and writers are matched with ours.
    deadline = time.time() + args.discovery
    while time.time() < deadline:
        matched_w = all(len(x.get_matched_subscriptions()) > 0 for x in w.values())
        matched_r = all(len(x.get_matched_publications()) > 0 for x in r.values())
        if matched_w and matched_r:
            break
        time.sleep(0.05)
    else:
        print("ros2_peer: the node was not discovered", file=sys.stderr)
        sys.exit(3)
    time.sleep(0.3)

    camera = stream["camera"]
    start = time.time()
    t0 = stream["steps"][0]["t"]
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
