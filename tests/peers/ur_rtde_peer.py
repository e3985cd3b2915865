"""Reads the simulated controller with PyPI ur-rtde (a client we did not write).

Usage: ur_rtde_peer.py HOST DASHBOARD_PORT
Prints one JSON object: what RTDEReceiveInterface (port 30004) and DashboardClient report.
"""
import json
import sys

import dashboard_client
import rtde_receive

host, dashboard_port = sys.argv[1], int(sys.argv[2])
r = rtde_receive.RTDEReceiveInterface(host)
out = {
    "connected": r.isConnected(),
    "actual_TCP_pose": r.getActualTCPPose(),
    "actual_q": r.getActualQ(),
    "robot_mode": r.getRobotMode(),
    "safety_mode": r.getSafetyMode(),
    "runtime_state": r.getRuntimeState(),
    "protective_stopped": r.isProtectiveStopped(),
}
r.disconnect()
d = dashboard_client.DashboardClient(host, dashboard_port)
d.connect()
out["dashboard"] = {
    "robotmode": d.robotmode(),
    "safetymode": d.safetymode(),
    "programState": d.programState(),
    "running": d.running(),
    "polyscopeVersion": d.polyscopeVersion(),
    "model": d.getRobotModel(),
}
if len(sys.argv) > 3 and sys.argv[3] == "unlock":
    d.unlockProtectiveStop()
    d.closeSafetyPopup()
    out["dashboard"]["after_unlock"] = d.safetymode()
d.disconnect()
print(json.dumps(out))
