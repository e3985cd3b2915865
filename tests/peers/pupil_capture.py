"""A stand-in for Pupil Capture's network API, written with pyzmq and msgpack.

Pupil Remote is a REP socket that answers `SUB_PORT` with the port of the publisher (an
XPUB, as Pupil's IPC backbone is) and `t` with the current Pupil time. Once a subscriber
has subscribed, the publisher sends the scripted messages below: documented gaze data and
malformed and truncated messages, each as Pupil sends them (topic frame, msgpack frame).
Binds 127.0.0.1 only, prints the Pupil Remote port, and exits on `quit` or after 20 s.
"""

import math
import sys
import time

import msgpack
import zmq


def gaze(topic, norm_pos, confidence, timestamp):
    """A gaze datum with the fields Pupil's 3D gaze mapper publishes."""
    return {
        "topic": topic,
        "norm_pos": list(norm_pos),
        "confidence": confidence,
        "timestamp": timestamp,
        "gaze_point_3d": [12.5, -30.0, 480.0],
        "eye_center_3d": [20.0, 15.0, -20.0],
        "gaze_normal_3d": [0.0, -0.1, 0.99],
        "base_data": [
            {
                "topic": "pupil.0.3d",
                "norm_pos": [0.5, 0.5],
                "confidence": confidence,
                "timestamp": timestamp,
                "diameter": 40.0,
            }
        ],
    }


def pack(datum, **options):
    return msgpack.packb(datum, use_bin_type=True, **options)


def script():
    """The messages to publish, in order (lists of frames)."""
    good = pack(gaze("gaze.3d.01.", (0.25, 0.75), 0.95, 1000.0))
    missing = gaze("gaze.3d.0.", (0.5, 0.5), 0.9, 1000.1)
    del missing["norm_pos"]
    wrong_type = gaze("gaze.3d.0.", (0.5, 0.5), 0.9, 1000.2)
    wrong_type["norm_pos"] = "middle"
    return [
        [b"gaze.3d.01.", good],
        # Not subscribed to: the publisher must filter it out.
        [b"pupil.0.3d", pack({"topic": "pupil.0.3d", "confidence": 1.0})],
        [b"gaze.2d.0.", b"\xc1\xc1\xc1"],
        [b"gaze.3d.01.", good[: len(good) // 2]],
        [b"gaze.3d.0.", pack(missing)],
        [b"gaze.3d.0.", pack(wrong_type)],
        [b"gaze.3d.1.", pack(gaze("gaze.3d.1.", (math.nan, 0.5), 0.9, 1000.3))],
        [b"gaze.3d.1.", pack(gaze("gaze.3d.1.", (0.5, 0.5), 1.7, 1000.4))],
        [b"gaze.single"],
        [b"gaze.3d.01.", good, b"extra frame"],
        [b"gaze.3d.01.", pack([0.25, 0.75, 0.9, 1000.5])],
        [b"gaze.2d.0.", pack(gaze("gaze.2d.0.", (0.75, 0.25), 0.5, 1000.6), use_single_float=True)],
        [b"gaze.3d.01.", pack(gaze("gaze.3d.01.", (1.0, 0.0), 1.0, 1000.7))],
    ]


def main():
    context = zmq.Context()
    remote = context.socket(zmq.REP)
    remote_port = remote.bind_to_random_port("tcp://127.0.0.1")
    backbone = context.socket(zmq.XPUB)
    pub_port = backbone.bind_to_random_port("tcp://127.0.0.1")
    print(remote_port, flush=True)

    poller = zmq.Poller()
    poller.register(remote, zmq.POLLIN)
    poller.register(backbone, zmq.POLLIN)
    deadline = time.monotonic() + 20.0
    running = True
    while running and time.monotonic() < deadline:
        for socket, _ in poller.poll(100):
            if socket is remote:
                command = remote.recv().decode()
                if command == "SUB_PORT":
                    remote.send_string(str(pub_port))
                elif command == "t":
                    remote.send_string(repr(1000.0))
                elif command == "quit":
                    remote.send_string("bye")
                    running = False
                else:
                    remote.send_string("Unknown command.")
            else:
                subscription = backbone.recv()
                if subscription == b"\x01gaze.":
                    for frames in script():
                        backbone.send_multipart(frames)
    remote.close(linger=0)
    backbone.close(linger=1000)
    context.term()
    return 0 if not running else 1


if __name__ == "__main__":
    sys.exit(main())
