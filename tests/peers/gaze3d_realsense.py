"""Peer for tests/gaze3d_realsense.rs: librealsense's rs2_deproject_pixel_to_point and
rs2_project_point_to_pixel through PyPI pyrealsense2.

Reads one JSON object from stdin: {"model": name, "cases": [...]} where each case is
{"width", "height", "fx", "fy", "ppx", "ppy", "coeffs": [5], "pixel": [u, v], "depth": d,
"point": [x, y, z]}; writes {"deprojected": [[x, y, z], ...], "projected": [[u, v], ...],
"roundtrip": [[u, v], ...]} where roundtrip projects the deprojected point back.
"""
import json
import sys

import pyrealsense2 as rs

MODELS = {
    "none": rs.distortion.none,
    "brown_conrady": rs.distortion.brown_conrady,
    "inverse_brown_conrady": rs.distortion.inverse_brown_conrady,
    "kannala_brandt4": rs.distortion.kannala_brandt4,
}

request = json.load(sys.stdin)
model = MODELS[request["model"]]
deprojected, projected, roundtrip = [], [], []
for case in request["cases"]:
    intr = rs.intrinsics()
    intr.width, intr.height = case["width"], case["height"]
    intr.fx, intr.fy, intr.ppx, intr.ppy = case["fx"], case["fy"], case["ppx"], case["ppy"]
    intr.model = model
    intr.coeffs = case["coeffs"]
    point = rs.rs2_deproject_pixel_to_point(intr, case["pixel"], case["depth"])
    deprojected.append(point)
    roundtrip.append(rs.rs2_project_point_to_pixel(intr, point))
    projected.append(rs.rs2_project_point_to_pixel(intr, case["point"]))
json.dump({"deprojected": deprojected, "projected": projected, "roundtrip": roundtrip}, sys.stdout)
