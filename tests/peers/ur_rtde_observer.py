"""Watches the simulated arm's tool speed with PyPI ur-rtde (a client we did not write).

Usage: ur_rtde_observer.py HOST SECONDS
Prints `ready` once RTDEReceiveInterface (port 30004) is connected, then, after SECONDS, one
JSON list of [controller timestamp s, linear TCP speed m/s], one entry per data package seen.
"""
import json
import math
import sys
import time

import rtde_receive

host, seconds = sys.argv[1], float(sys.argv[2])
r = rtde_receive.RTDEReceiveInterface(host)
print("ready", flush=True)
samples = []
last = None
end = time.monotonic() + seconds
while time.monotonic() < end:
    t = r.getTimestamp()
    if t != last:
        v = r.getActualTCPSpeed()
        samples.append([t, math.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)])
        last = t
    time.sleep(0.0005)
r.disconnect()
print(json.dumps(samples), flush=True)
